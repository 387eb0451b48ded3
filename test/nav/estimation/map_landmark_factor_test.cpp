// Map-landmark observations (GPS-denied navigation): the factor's residual and Jacobians
// against central differences in the tangent space, the projection Jacobians that size the
// matcher's windows, the whitening by the landmark covariance, and the smoother with map
// observations: pulled back to the truth, outliers removed by the chi-square check, the
// factors folded into the prior when their keyframe is marginalized.

#include "nav/estimation/map_landmark_factor.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <vector>

#include <Eigen/Dense>

#include <catch2/catch.hpp>

#include "nav/core/random.h"
#include "nav/core/time.h"
#include "nav/estimation/manifolds.h"
#include "nav/estimation/smoother.h"
#include "test/nav/estimation/factor_test_util.h"
#include "test/support/jacobian.h"
#include "test/support/matchers.h"

namespace semnav {
namespace {

constexpr double kJacobianTolerance = 1e-6;

Rigid3d BodyFromCam() {
  Eigen::Matrix3d R_bc;  // cam z = body x, cam x = -body y, cam y = -body z
  R_bc << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Rigid3d(Eigen::Quaterniond(R_bc), Eigen::Vector3d(1.0, 0.1, 0.3));
}

// A pose and a landmark 5-30 m in front of its camera.
void RandomScene(RandomSequence& r, Rigid3d& world_from_body, Eigen::Vector3d& landmark) {
  world_from_body = test::RandomPose(r);
  const Rigid3d world_from_cam = world_from_body * BodyFromCam();
  const Eigen::Vector3d p_in_cam(r.Uniform(-4, 4), r.Uniform(-3, 3), r.Uniform(5, 30));
  landmark = world_from_cam * p_in_cam;
}

TEST_CASE("MapLandmarkFactor: residual is the whitened pixel error and Jacobians match",
          "[factors][map]") {
  const RandomStream stream(11, "test/map_factor");
  const PoseManifold pose_manifold;
  for (int trial = 0; trial < 20; ++trial) {
    RandomSequence r = stream.At(trial);
    Rigid3d world_from_body;
    Eigen::Vector3d landmark;
    RandomScene(r, world_from_body, landmark);
    const Eigen::Vector2d xy_obs(r.Uniform(-0.3, 0.3), r.Uniform(-0.2, 0.2));
    Eigen::Matrix2d W;
    W << r.Uniform(0.5, 2.0), 0.0, r.Uniform(-0.3, 0.3), r.Uniform(0.5, 2.0);
    const std::unique_ptr<ceres::CostFunction> cost(
        MapLandmarkFactor::Create(xy_obs, landmark, W, BodyFromCam(), 500.0, 480.0));
    const test::Params x = {PoseBlockFromRigid(world_from_body)};
    const Eigen::VectorXd residual = test::EvaluateResidual(*cost, x);
    const Eigen::Vector3d p_cam = (world_from_body * BodyFromCam()).Inverse() * landmark;
    const Eigen::Vector2d e(500.0 * (p_cam.x() / p_cam.z() - xy_obs.x()),
                            480.0 * (p_cam.y() / p_cam.z() - xy_obs.y()));
    CHECK((residual - W * e).norm() < 1e-9 * (1.0 + e.norm()));
    CHECK(test::WorstBlockError<2>(*cost, x, {&pose_manifold}) < kJacobianTolerance);
  }
}

TEST_CASE("MapLandmarkFactor: a landmark behind the camera fails evaluation", "[factors][map]") {
  const Rigid3d world_from_body;
  const Eigen::Vector3d behind = (world_from_body * BodyFromCam()) * Eigen::Vector3d(0, 0, -5);
  const std::unique_ptr<ceres::CostFunction> cost(MapLandmarkFactor::Create(
      Eigen::Vector2d::Zero(), behind, Eigen::Matrix2d::Identity(), BodyFromCam(), 500, 500));
  CHECK(std::isnan(test::EvaluateResidual(*cost, {PoseBlockFromRigid(world_from_body)})[0]));
  CHECK_FALSE(ProjectMapLandmark(world_from_body, BodyFromCam(), 500, 500, behind).has_value());
}

TEST_CASE("ProjectMapLandmark: analytic Jacobians match central differences",
          "[factors][map]") {
  const RandomStream stream(12, "test/map_projection");
  for (int trial = 0; trial < 20; ++trial) {
    RandomSequence r = stream.At(trial);
    Rigid3d world_from_body;
    Eigen::Vector3d landmark;
    RandomScene(r, world_from_body, landmark);
    const auto p = ProjectMapLandmark(world_from_body, BodyFromCam(), 520.0, 510.0, landmark);
    REQUIRE(p.has_value());
    using V2 = Eigen::Matrix<double, 2, 1>;
    using V3 = Eigen::Matrix<double, 3, 1>;
    using V6 = Eigen::Matrix<double, 6, 1>;
    const auto d_landmark = test::NumericalJacobian<2, 3>(
        [&](const V3& l) -> V2 {
          return ProjectMapLandmark(world_from_body, BodyFromCam(), 520.0, 510.0, l)->undistorted_px;
        },
        landmark);
    const auto d_pose = test::NumericalJacobian<2, 6, Rigid3d>(
        [&](const Rigid3d& pose) -> V2 {
          return ProjectMapLandmark(pose, BodyFromCam(), 520.0, 510.0, landmark)->undistorted_px;
        },
        world_from_body,
        [](const Rigid3d& pose, const V6& d) {
          return Rigid3d((pose.rotation * ExpSO3(d.tail<3>())).normalized(),
                         pose.translation + d.head<3>());
        });
    CHECK(test::JacobianError(p->d_px_d_landmark, d_landmark) < kJacobianTolerance);
    CHECK(test::JacobianError(p->d_px_d_pose, d_pose) < kJacobianTolerance);
  }
}

TEST_CASE("MapLandmarkFactor: whitening combines pixel noise and the projected landmark covariance",
          "[factors][map]") {
  const Rigid3d world_from_body;
  const Rigid3d world_from_cam = world_from_body * BodyFromCam();
  const Eigen::Vector3d landmark = world_from_cam * Eigen::Vector3d(2.0, -1.0, 15.0);
  const double sigma = 1.5;
  // Exact landmark: plain 1/sigma.
  const Eigen::Matrix2d W0 = MapLandmarkFactor::SqrtInformation(
      world_from_body, BodyFromCam(), 500, 500, landmark, Eigen::Matrix3d::Zero(), sigma);
  CHECK((W0 - Eigen::Matrix2d::Identity() / sigma).norm() < 1e-12);
  // An uncertain landmark: W^T W = (sigma^2 I + J Sigma J^T)^-1.
  Eigen::Matrix3d cov;
  cov << 0.09, 0.01, 0.0, 0.01, 0.04, 0.005, 0.0, 0.005, 0.25;
  const Eigen::Matrix2d W = MapLandmarkFactor::SqrtInformation(world_from_body, BodyFromCam(),
                                                               500, 500, landmark, cov, sigma);
  const auto p = ProjectMapLandmark(world_from_body, BodyFromCam(), 500, 500, landmark);
  const Eigen::Matrix2d S = sigma * sigma * Eigen::Matrix2d::Identity() +
                            p->d_px_d_landmark * cov * p->d_px_d_landmark.transpose();
  CHECK((W.transpose() * W - S.inverse()).norm() < 1e-9 * S.inverse().norm());
  // More landmark uncertainty means less information, never more.
  CHECK((W0.transpose() * W0 - W.transpose() * W).eigenvalues().real().minCoeff() > -1e-12);
  // Uncertainty along the viewing ray does not blur the pixel at all.
  const Eigen::Vector3d ray = (landmark - world_from_cam.translation).normalized();
  const Eigen::Matrix3d along_ray = 4.0 * ray * ray.transpose();
  const Eigen::Matrix2d W_ray = MapLandmarkFactor::SqrtInformation(
      world_from_body, BodyFromCam(), 500, 500, landmark, along_ray, sigma);
  CHECK((W_ray.transpose() * W_ray - W0.transpose() * W0).norm() < 1e-9);
  // A non-finite covariance falls back to the pixel sigma.
  Eigen::Matrix3d bad = cov;
  bad(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK((MapLandmarkFactor::SqrtInformation(world_from_body, BodyFromCam(), 500, 500, landmark,
                                            bad, sigma) -
         W0)
            .norm() < 1e-12);
}

// ---- smoother with map observations ------------------------------------------------------

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr double kSpeed = 10.0;       // [m/s] along world x
constexpr double kHeight = 1.5;       // [m]
constexpr double kPixelSigma = 0.5;   // [px]
constexpr double kKeyframeHz = 5.0;

NavState TruthAt(double t) {
  NavState s;
  s.t_ns = NsFromSeconds(t);
  s.world_from_body.translation = Eigen::Vector3d(kSpeed * t, 0.0, kHeight);
  s.v_in_world_m_s = Eigen::Vector3d(kSpeed, 0.0, 0.0);
  return s;
}

struct MapDrive {
  CameraRig rig;
  std::vector<KeyframeInput> keyframes;
  std::vector<NavState> truth;  // at the keyframes, first = initial
  std::set<MapObservationRef> outliers;  // the random-pixel observations
};

// A straight drive with an ideal IMU and map landmarks along both sides; every observation
// in view is a map observation with 0.5 px noise; `outlier_every`-th one is a random pixel.
MapDrive MakeMapDrive(double duration_s, bool with_map, int outlier_every) {
  MapDrive d;
  d.rig.camera = PinholeRadtan::FromHorizontalFov(640, 480, 70.0);
  d.rig.body_from_cam = BodyFromCam();
  const RandomStream root(5, "test/map_smoother");
  std::vector<Eigen::Vector3d> landmarks;
  for (int i = 0; i < 300; ++i) {
    RandomSequence r = root.Child("landmarks").At(i);
    const double side = r.Uniform() < 0.5 ? -1.0 : 1.0;
    landmarks.emplace_back(r.Uniform(0.0, kSpeed * duration_s + 60.0), side * r.Uniform(6.0, 20.0),
                           r.Uniform(0.0, 8.0));
  }
  const Eigen::Matrix3d landmark_cov = 0.02 * 0.02 * Eigen::Matrix3d::Identity();
  d.truth.push_back(TruthAt(0.0));
  const int n = static_cast<int>(std::lround(duration_s * kKeyframeHz));
  const std::int64_t imu_period = PeriodNs(100.0);
  std::int64_t imu_t = 0;
  int counter = 0;
  for (int k = 1; k <= n; ++k) {
    KeyframeInput in;
    in.t_ns = k * PeriodNs(kKeyframeHz);
    for (; imu_t <= in.t_ns; imu_t += imu_period) {
      in.imu.push_back(ImuSample{imu_t, Eigen::Vector3d::Zero(), -kGravity});
    }
    const NavState truth = TruthAt(SecondsFromNs(in.t_ns));
    d.truth.push_back(truth);
    if (with_map) {
      const Rigid3d cam_from_world = (truth.world_from_body * d.rig.body_from_cam).Inverse();
      for (std::size_t i = 0; i < landmarks.size(); ++i) {
        const Eigen::Vector3d p = cam_from_world * landmarks[i];
        if (p.z() < 2.0 || p.z() > 50.0) continue;
        const std::optional<Eigen::Vector2d> px = d.rig.camera.Project(p);
        if (!px) continue;
        RandomSequence r = root.Child("pixels").At(static_cast<std::uint64_t>(k), i);
        MapLandmarkObservation o;
        o.map_id = static_cast<std::int64_t>(i);
        o.landmark_in_world_m = landmarks[i];
        o.landmark_cov_m2 = landmark_cov;
        if (outlier_every > 0 && ++counter % outlier_every == 0) {
          o.pixel = Eigen::Vector2d(r.Uniform(0, 639), r.Uniform(0, 479));
          d.outliers.insert({in.t_ns, o.map_id});
        } else {
          o.pixel = *px + kPixelSigma * Eigen::Vector2d(r.Normal(), r.Normal());
        }
        in.map_observations.push_back(o);
      }
    }
    d.keyframes.push_back(std::move(in));
  }
  return d;
}

struct MapRun {
  double max_error_m = 0.0;
  double final_error_m = 0.0;
  int map_used_newest = 0, marginalized = 0, imu_only = 0;
  std::vector<MapObservationRef> rejected;
};

MapRun RunMapDrive(const MapDrive& d, int window_size) {
  SmootherOptions o;
  o.window_size = window_size;
  o.pixel_sigma_px = kPixelSigma;
  SlidingWindowSmoother smoother(o, d.rig, kGravity);
  NavState initial = d.truth.front();
  // A wrong initial velocity: IMU-only integration drifts 0.4 m/s x t.
  initial.v_in_world_m_s += Eigen::Vector3d(0.0, 0.4, 0.0);
  smoother.Initialize(initial);
  MapRun out;
  for (std::size_t k = 0; k < d.keyframes.size(); ++k) {
    const SmootherStepSummary s = smoother.AddKeyframe(d.keyframes[k]);
    CHECK(s.status != SmootherStatus::kSolverFailed);
    out.map_used_newest += s.num_map_observations_new;
    out.rejected.insert(out.rejected.end(), s.rejected_map_observations.begin(),
                        s.rejected_map_observations.end());
    out.marginalized += s.num_map_observations_marginalized;
    out.imu_only += s.status == SmootherStatus::kImuOnly;
    const double e = (smoother.LatestState().world_from_body.translation -
                      d.truth[k + 1].world_from_body.translation)
                         .norm();
    if (k >= 2) out.max_error_m = std::max(out.max_error_m, e);
    out.final_error_m = e;
  }
  return out;
}

// Named tolerances: 0.5 px noise on ~50 landmarks 2-50 m away with 2 cm map error; the
// first keyframes still carry the initial velocity error.
constexpr double kMapMaxErrorM = 0.1;
constexpr double kImuOnlyMinFinalErrorM = 1.0;  // 0.4 m/s for 6 s, minus the prior's pull

TEST_CASE("SlidingWindowSmoother: map-landmark observations hold the pose to the map",
          "[smoother][map]") {
  const double duration = 6.0;
  const MapRun with_map = RunMapDrive(MakeMapDrive(duration, true, 0), 4);
  const MapRun inertial = RunMapDrive(MakeMapDrive(duration, false, 0), 4);
  std::printf("map smoother %.0f s: final error imu-only %.3f m, with map %.3f m (max %.3f m)\n",
              duration, inertial.final_error_m, with_map.final_error_m, with_map.max_error_m);
  CHECK(inertial.final_error_m > kImuOnlyMinFinalErrorM);
  CHECK(inertial.imu_only == static_cast<int>(std::lround(duration * kKeyframeHz)));
  CHECK(with_map.imu_only == 0);
  CHECK(with_map.max_error_m < kMapMaxErrorM);
  CHECK(with_map.map_used_newest > 0);
  // Window 4: every keyframe but the last three was marginalized with its map factors.
  CHECK(with_map.marginalized > 0);
  // Inliers fail the 99.9 % chi-square bound at about that rate; allow five times it.
  CHECK(static_cast<int>(with_map.rejected.size()) <= with_map.map_used_newest / 200);
}

TEST_CASE("SlidingWindowSmoother: map-landmark outliers are removed by the chi-square check",
          "[smoother][map]") {
  const MapDrive d = MakeMapDrive(4.0, true, 10);
  const int injected = static_cast<int>(d.outliers.size());
  REQUIRE(injected > 20);
  const MapRun run = RunMapDrive(d, 4);
  // Each removal names its keyframe and map landmark: the removed ones are the injected ones.
  int removed_outliers = 0;
  for (const MapObservationRef& ref : run.rejected) removed_outliers += d.outliers.contains(ref);
  const int removed_inliers = static_cast<int>(run.rejected.size()) - removed_outliers;
  std::printf("map outliers: %d injected, %d of them removed, %d inliers removed, max error %.3f m\n",
              injected, removed_outliers, removed_inliers, run.max_error_m);
  // A random pixel is almost never within 3.7 sigma (0.5 px) of the truth.
  CHECK(removed_outliers >= injected * 9 / 10);
  // Inliers fail the 99.9 % bound about once in a thousand: allow five times that.
  CHECK(removed_inliers <= run.map_used_newest / 200);
  CHECK(run.max_error_m < kMapMaxErrorM);
}

}  // namespace
}  // namespace semnav
