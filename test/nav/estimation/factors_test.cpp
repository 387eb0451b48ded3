// Jacobian checks of every cost function of nav/estimation against central differences in the
// tangent space, plus residual sanity at the true states.

#include <memory>

// ceres::GradientChecker is not used: its ProbeResults carry Eigen matrices allocated inside
// Debian's libceres and freed here, which ASan flags as an Eigen aligned-allocation mismatch.
#include <ceres/cost_function.h>

#include "nav/estimation/gps_factor.h"
#include "nav/estimation/imu_factor.h"
#include "nav/estimation/manifolds.h"
#include "nav/estimation/prior_factor.h"
#include "nav/estimation/reprojection_factor.h"
#include "nav/estimation/wheel_speed_factor.h"
#include "test/nav/estimation/factor_test_util.h"
#include "test/support/matchers.h"

// After Ceres: glog defines CHECK too, and Catch's must win.
#include <catch2/catch.hpp>

namespace semnav {
namespace {

using test::Params;

// Central differences with h = 1e-6 on whitened residuals of magnitude ~1e3 leave about 1e-7
// relative error; autodiff and analytic Jacobians must agree to that.
constexpr double kJacobianTol = 1e-6;

PreintegratedImu SomePreintegration(RandomSequence& r, const Eigen::Vector3d& bg,
                                    const Eigen::Vector3d& ba) {
  ImuNoiseOptions noise;
  PreintegratedImu pim(noise, bg, ba);
  const Eigen::Vector3d w0(r.Uniform(-0.5, 0.5), r.Uniform(-0.5, 0.5), r.Uniform(-0.5, 0.5));
  const Eigen::Vector3d a0(r.Uniform(-2, 2), r.Uniform(-2, 2), 9.8 + r.Uniform(-1, 1));
  for (int k = 0; k < 50; ++k) {
    const double t = 0.01 * k;
    pim.Integrate(w0 + Eigen::Vector3d(0.2 * std::sin(3 * t), 0.0, 0.1 * t),
                  a0 + Eigen::Vector3d(std::cos(2 * t), 0.5 * t, 0.0), 0.01);
  }
  return pim;
}

NavState RandomState(RandomSequence& r) {
  NavState s;
  s.world_from_body = test::RandomPose(r);
  s.v_in_world_m_s = Eigen::Vector3d(r.Uniform(-10, 10), r.Uniform(-10, 10), r.Uniform(-1, 1));
  s.gyro_bias_rad_s = Eigen::Vector3d(r.Uniform(-0.01, 0.01), r.Uniform(-0.01, 0.01), r.Uniform(-0.01, 0.01));
  s.accel_bias_m_s2 = Eigen::Vector3d(r.Uniform(-0.1, 0.1), r.Uniform(-0.1, 0.1), r.Uniform(-0.1, 0.1));
  return s;
}

Params StateBlocks(const NavState& s) {
  return {PoseBlockFromRigid(s.world_from_body), s.v_in_world_m_s, s.gyro_bias_rad_s,
          s.accel_bias_m_s2};
}

TEST_CASE("ImuFactor: residual vanishes at the states Predict gives", "[factors]") {
  RandomStream stream(5, "test/factors/imu_zero");
  const Eigen::Vector3d g(0, 0, -9.805);
  for (int i = 0; i < 20; ++i) {
    RandomSequence r = stream.At(i);
    const NavState si = RandomState(r);
    const PreintegratedImu pim = SomePreintegration(r, si.gyro_bias_rad_s, si.accel_bias_m_s2);
    const NavState sj = pim.Predict(si, g);
    const std::unique_ptr<ceres::CostFunction> cost(ImuFactor::Create(pim, g));
    Params x = StateBlocks(si);
    for (auto& b : StateBlocks(sj)) x.push_back(b);
    CHECK(test::EvaluateResidual(*cost, x).norm() < 1e-6);
  }
}

TEST_CASE("ImuFactor: Jacobians match central differences in the tangent space", "[factors]") {
  RandomStream stream(5, "test/factors/imu_jacobian");
  const Eigen::Vector3d g(0, 0, -9.805);
  const PoseManifold pose_manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&pose_manifold, nullptr, nullptr, nullptr,
                                                         &pose_manifold, nullptr, nullptr, nullptr};
  for (int i = 0; i < 10; ++i) {
    RandomSequence r = stream.At(i);
    const NavState si = RandomState(r);
    // Linearization biases differ from the state's so the bias-correction terms are exercised,
    // and the end state is off the prediction so every residual block is non-zero.
    const PreintegratedImu pim = SomePreintegration(
        r, si.gyro_bias_rad_s + Eigen::Vector3d(0.003, -0.002, 0.001),
        si.accel_bias_m_s2 + Eigen::Vector3d(0.02, 0.01, -0.03));
    NavState sj = pim.Predict(si, g);
    sj.world_from_body.rotation = sj.world_from_body.rotation * ExpSO3(Eigen::Vector3d(0.02, -0.01, 0.03));
    sj.world_from_body.translation += Eigen::Vector3d(0.1, -0.2, 0.05);
    sj.v_in_world_m_s += Eigen::Vector3d(0.05, 0.02, -0.01);
    sj.gyro_bias_rad_s += Eigen::Vector3d(1e-3, 0, -1e-3);
    sj.accel_bias_m_s2 += Eigen::Vector3d(0, 1e-2, 1e-2);
    const std::unique_ptr<ceres::CostFunction> cost(ImuFactor::Create(pim, g));
    Params x = StateBlocks(si);
    for (auto& b : StateBlocks(sj)) x.push_back(b);
    CHECK(test::WorstBlockError<15>(*cost, x, manifolds) < kJacobianTol);

  }
}

TEST_CASE("ReprojectionFactor: residual is the pixel error and Jacobians match", "[factors]") {
  RandomStream stream(5, "test/factors/reprojection");
  const PoseManifold pose_manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&pose_manifold, nullptr};
  // Camera looking along body x (OpenCV axes: z forward = body x, x right = -body y).
  Eigen::Matrix3d R_bc;
  R_bc << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Rigid3d body_from_cam(Eigen::Quaterniond(R_bc), Eigen::Vector3d(1.2, 0.1, 1.4));
  for (int i = 0; i < 50; ++i) {
    RandomSequence r = stream.At(i);
    const Rigid3d world_from_body = test::RandomPose(r);
    const Eigen::Vector3d p_in_cam(r.Uniform(-3, 3), r.Uniform(-2, 2), r.Uniform(4, 30));
    const Eigen::Vector3d p_in_world = world_from_body * (body_from_cam * p_in_cam);
    const Eigen::Vector2d offset(r.Uniform(-0.01, 0.01), r.Uniform(-0.01, 0.01));
    const Eigen::Vector2d observed = p_in_cam.head<2>() / p_in_cam.z() + offset;
    const double fx = 500, fy = 480, sigma = 0.7;
    const std::unique_ptr<ceres::CostFunction> cost(
        ReprojectionFactor::Create(observed, body_from_cam, fx, fy, sigma));
    const Params x = {PoseBlockFromRigid(world_from_body), p_in_world};
    const Eigen::VectorXd res = test::EvaluateResidual(*cost, x);
    CHECK(std::abs(res(0) + fx * offset.x() / sigma) < 1e-8);
    CHECK(std::abs(res(1) + fy * offset.y() / sigma) < 1e-8);
    CHECK(test::WorstBlockError<2>(*cost, x, manifolds) < kJacobianTol);
  }
}

TEST_CASE("ReprojectionFactor: a point behind the camera fails evaluation", "[factors]") {
  const std::unique_ptr<ceres::CostFunction> cost(
      ReprojectionFactor::Create(Eigen::Vector2d::Zero(), Rigid3d(), 500, 500, 1.0));
  // Identity body_from_cam: camera z = body z = world z; the point is below.
  const Params x = {PoseBlockFromRigid(Rigid3d()), Eigen::Vector3d(0, 0, -5)};
  CHECK(test::EvaluateResidual(*cost, x).hasNaN());
}

TEST_CASE("GpsPositionFactor: lever arm and covariance enter as documented", "[factors]") {
  RandomStream stream(5, "test/factors/gps");
  const PoseManifold pose_manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&pose_manifold};
  for (int i = 0; i < 50; ++i) {
    RandomSequence r = stream.At(i);
    const Rigid3d world_from_body = test::RandomPose(r);
    const Eigen::Vector3d lever(r.Uniform(-1, 1), r.Uniform(-1, 1), r.Uniform(0, 2));
    const Eigen::Vector3d antenna = world_from_body * lever;
    Eigen::Matrix3d A;
    A << 0.3, 0.1, 0.0, 0.0, 0.2, 0.05, 0.0, 0.0, 0.5;
    const Eigen::Matrix3d cov = A * A.transpose();
    const Eigen::Vector3d error(r.Uniform(-1, 1), r.Uniform(-1, 1), r.Uniform(-1, 1));
    const std::unique_ptr<ceres::CostFunction> cost(
        GpsPositionFactor::Create(antenna - error, cov, lever));
    const Params x = {PoseBlockFromRigid(world_from_body)};
    const Eigen::VectorXd res = test::EvaluateResidual(*cost, x);
    // |r|^2 is the Mahalanobis distance of the antenna error.
    CHECK(std::abs(res.squaredNorm() - error.dot(cov.inverse() * error)) < 1e-9);
    CHECK(test::WorstBlockError<3>(*cost, x, manifolds) < kJacobianTol);
  }
}

TEST_CASE("WheelSpeedFactor: body-frame velocity against (speed, 0, 0), whitened per axis",
          "[factors]") {
  RandomStream stream(5, "test/factors/wheel");
  const PoseManifold pose_manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&pose_manifold, nullptr};
  const Eigen::Vector3d sigmas(0.05, 0.1, 0.2);
  for (int i = 0; i < 50; ++i) {
    RandomSequence r = stream.At(i);
    const Rigid3d world_from_body = test::RandomPose(r);
    const Eigen::Vector3d v_body(r.Uniform(-15, 15), r.Uniform(-1, 1), r.Uniform(-1, 1));
    const Eigen::Vector3d v_world = world_from_body.rotation * v_body;
    const double speed = r.Uniform(-15, 15);
    const std::unique_ptr<ceres::CostFunction> cost(WheelSpeedFactor::Create(speed, sigmas));
    Eigen::Matrix<double, 7, 1> pose = PoseBlockFromRigid(world_from_body);
    const Params x = {pose, v_world};
    const Eigen::VectorXd res = test::EvaluateResidual(*cost, x);
    CHECK(std::abs(res(0) - (v_body.x() - speed) / sigmas.x()) < 1e-9);
    CHECK(std::abs(res(1) - v_body.y() / sigmas.y()) < 1e-9);
    CHECK(std::abs(res(2) - v_body.z() / sigmas.z()) < 1e-9);
    CHECK(test::WorstBlockError<3>(*cost, x, manifolds) < kJacobianTol);
  }
}

TEST_CASE("WheelSpeedAt: the newest sample at or before t, within the offset", "[factors]") {
  const std::vector<WheelSpeedSample> s = {{100, 1.0}, {120, 2.0}, {140, 3.0}};
  CHECK_FALSE(WheelSpeedAt(s, 99, 50));
  CHECK(WheelSpeedAt(s, 100, 50) == 1.0);
  CHECK(WheelSpeedAt(s, 119, 50) == 1.0);
  CHECK(WheelSpeedAt(s, 120, 0) == 2.0);
  CHECK(WheelSpeedAt(s, 190, 50) == 3.0);
  CHECK_FALSE(WheelSpeedAt(s, 191, 50));
  CHECK_FALSE(WheelSpeedAt({}, 100, 50));
}

TEST_CASE("LinearizedPrior: residual r0 at the linearization point, Jacobians match away from it",
          "[factors]") {
  RandomStream stream(5, "test/factors/prior");
  const PoseManifold pose_manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&pose_manifold, nullptr, nullptr, nullptr};
  for (int i = 0; i < 20; ++i) {
    RandomSequence r = stream.At(i);
    const NavState lin = RandomState(r);
    Eigen::MatrixXd J(15, 15);
    for (int a = 0; a < 15; ++a) {
      for (int b = 0; b < 15; ++b) J(a, b) = r.Normal();
    }
    Eigen::VectorXd r0(15);
    for (int a = 0; a < 15; ++a) r0(a) = r.Normal();
    const LinearizedPrior prior({BlockKind::kPose, BlockKind::kVector3, BlockKind::kVector3,
                                 BlockKind::kVector3},
                                StateBlocks(lin), J, r0);
    CHECK((test::EvaluateResidual(prior, StateBlocks(lin)) - r0).norm() < 1e-12);
    NavState x = lin;
    x.world_from_body.rotation = x.world_from_body.rotation * ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.4));
    x.world_from_body.translation += Eigen::Vector3d(1, 2, 3);
    x.v_in_world_m_s += Eigen::Vector3d(0.5, 0, 0);
    CHECK(test::WorstBlockError<15>(prior, StateBlocks(x), manifolds) < kJacobianTol);
  }
}

}  // namespace
}  // namespace semnav
