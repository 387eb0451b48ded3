#pragma once
// Observation of a pre-mapped, geo-referenced landmark from a keyframe: the absolute 2D-3D
// correction of GPS-denied navigation (Murali, Chiu et al. ICRA 2017, s III-E; Chiu et al.
// 2016). The landmark's world position comes from the map and is NOT a state: the factor
// touches the keyframe pose only, and each matched observation is one measurement (the paper
// fuses every map-landmark observation separately instead of one resection pose per frame).
//
// Parameter block: pose (7, manifolds.h layout, world_from_body). With the undistorted
// normalized observation (x, y) (PinholeRadtan::Unproject of the matched pixel) and the map
// position p (world ENU [m]):
//   p_in_cam = cam_from_body * R_wb^T (p - t_wb)
//   e = [fx (X/Z - x), fy (Y/Z - y)]                (undistorted pixels)
//   r = W e,   W^T W = S^-1,   S = sigma_px^2 I + J_l Sigma_l J_l^T
// where Sigma_l is the landmark's 3x3 map covariance [m^2] and J_l = d e / d p (2x3) at the
// linearization pose given to Create (the IMU prediction of the keyframe): the map's own
// uncertainty, projected into the image, widens the measurement noise. W is fixed per factor
// (computed once), so the cost stays a least-squares term. A point with
// Z <= PinholeRadtan::kMinDepth makes Evaluate return false (Ceres rejects the step).
// Residual Jacobians by automatic differentiation; the analytic projection Jacobians below
// are used for whitening and for the matcher's search windows, and are checked against
// central differences in test/nav/estimation/map_landmark_factor_test.cpp.

#include <optional>

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/core/camera.h"
#include "nav/core/geometry.h"

namespace semnav {

/// Undistorted pinhole projection of a world point from a body pose, with Jacobians.
struct MapLandmarkProjection {
  Eigen::Vector2d undistorted_px = Eigen::Vector2d::Zero();  // (fx X/Z, fy Y/Z) [px], no c
  Eigen::Vector3d p_in_cam = Eigen::Vector3d::Zero();         // [m]
  // d undistorted_px / d p_in_world (2x3) [px/m].
  Eigen::Matrix<double, 2, 3> d_px_d_landmark = Eigen::Matrix<double, 2, 3>::Zero();
  // d undistorted_px / d [dp (world, m), dtheta (body, rad)] for the right perturbation
  // (t + dp, R Exp(dtheta)) of world_from_body (2x6) [px/m, px/rad].
  Eigen::Matrix<double, 2, 6> d_px_d_pose = Eigen::Matrix<double, 2, 6>::Zero();
};

/// Projects p_in_world [m] through world_from_body and body_from_cam with focal lengths fx,
/// fy [px] (no principal point, no distortion: the factor's undistorted pixel units). nullopt
/// when the point is at or behind PinholeRadtan::kMinDepth.
inline std::optional<MapLandmarkProjection> ProjectMapLandmark(const Rigid3d& world_from_body,
                                                               const Rigid3d& body_from_cam,
                                                               double fx_px, double fy_px,
                                                               const Eigen::Vector3d& p_in_world) {
  const Eigen::Matrix3d R_wb = world_from_body.rotation.toRotationMatrix();
  const Rigid3d cam_from_body = body_from_cam.Inverse();
  const Eigen::Matrix3d R_cb = cam_from_body.rotation.toRotationMatrix();
  const Eigen::Vector3d p_in_body = R_wb.transpose() * (p_in_world - world_from_body.translation);
  MapLandmarkProjection out;
  out.p_in_cam = R_cb * p_in_body + cam_from_body.translation;
  const double z = out.p_in_cam.z();
  if (!(z > PinholeRadtan::kMinDepth)) return std::nullopt;
  out.undistorted_px = Eigen::Vector2d(fx_px * out.p_in_cam.x() / z, fy_px * out.p_in_cam.y() / z);
  Eigen::Matrix<double, 2, 3> d_px_d_cam;
  d_px_d_cam << fx_px / z, 0.0, -fx_px * out.p_in_cam.x() / (z * z),  //
      0.0, fy_px / z, -fy_px * out.p_in_cam.y() / (z * z);
  const Eigen::Matrix3d d_cam_d_world = R_cb * R_wb.transpose();
  out.d_px_d_landmark = d_px_d_cam * d_cam_d_world;
  // p_in_body(R Exp(theta)) = Exp(-theta) p_in_body ~= p_in_body + [p_in_body]x theta.
  out.d_px_d_pose.leftCols<3>() = -out.d_px_d_landmark;
  out.d_px_d_pose.rightCols<3>() = d_px_d_cam * R_cb * Hat(p_in_body);
  return out;
}

/// Covariance [px^2] of the undistorted-pixel error e of a map-landmark observation: pixel
/// noise sigma_px^2 I plus the landmark covariance [m^2] through d_px_d_landmark.
inline Eigen::Matrix2d MapObservationCovariance(const MapLandmarkProjection& projection,
                                                const Eigen::Matrix3d& landmark_cov_m2,
                                                double sigma_px) {
  Eigen::Matrix2d S = sigma_px * sigma_px * Eigen::Matrix2d::Identity() +
                      projection.d_px_d_landmark * landmark_cov_m2 *
                          projection.d_px_d_landmark.transpose();
  return 0.5 * (S + S.transpose());
}

class MapLandmarkFactor {
 public:
  /// `sqrt_information` is W (2x2) with W^T W = S^-1 (see the file comment).
  MapLandmarkFactor(const Eigen::Vector2d& normalized_xy, const Eigen::Vector3d& landmark_in_world_m,
                    const Eigen::Matrix2d& sqrt_information, const Rigid3d& body_from_cam,
                    double fx_px, double fy_px)
      : observed_(normalized_xy),
        landmark_(landmark_in_world_m),
        sqrt_information_(sqrt_information),
        cam_from_body_(body_from_cam.Inverse()),
        fx_(fx_px),
        fy_(fy_px) {}

  /// W = L^-1 for S = L L^T: the whitening of the file comment at the pose world_from_body_lin.
  /// Falls back to 1 / sigma_px when the landmark is behind that pose or S is not positive
  /// definite (a non-finite covariance), so the factor is always well defined.
  static Eigen::Matrix2d SqrtInformation(const Rigid3d& world_from_body_lin,
                                         const Rigid3d& body_from_cam, double fx_px, double fy_px,
                                         const Eigen::Vector3d& landmark_in_world_m,
                                         const Eigen::Matrix3d& landmark_cov_m2, double sigma_px) {
    const Eigen::Matrix2d fallback = Eigen::Matrix2d::Identity() / sigma_px;
    const auto projection =
        ProjectMapLandmark(world_from_body_lin, body_from_cam, fx_px, fy_px, landmark_in_world_m);
    if (!projection || !landmark_cov_m2.allFinite()) return fallback;
    const Eigen::LLT<Eigen::Matrix2d> llt(
        MapObservationCovariance(*projection, landmark_cov_m2, sigma_px));
    if (llt.info() != Eigen::Success) return fallback;
    return llt.matrixL().solve(Eigen::Matrix2d::Identity());
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& normalized_xy,
                                     const Eigen::Vector3d& landmark_in_world_m,
                                     const Eigen::Matrix2d& sqrt_information,
                                     const Rigid3d& body_from_cam, double fx_px, double fy_px) {
    return new ceres::AutoDiffCostFunction<MapLandmarkFactor, 2, 7>(new MapLandmarkFactor(
        normalized_xy, landmark_in_world_m, sqrt_information, body_from_cam, fx_px, fy_px));
  }

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Vec2 = Eigen::Matrix<T, 2, 1>;
    const Eigen::Map<const Vec3> t_wb(pose);
    const Eigen::Map<const Eigen::Quaternion<T>> q_wb(pose + 3);
    const Vec3 p_in_body = q_wb.conjugate() * (landmark_.cast<T>() - t_wb);
    const Vec3 p_in_cam = cam_from_body_.rotation.cast<T>() * p_in_body +
                          cam_from_body_.translation.cast<T>();
    if (p_in_cam.z() <= T(PinholeRadtan::kMinDepth)) return false;
    const Vec2 e(T(fx_) * (p_in_cam.x() / p_in_cam.z() - T(observed_.x())),
                 T(fy_) * (p_in_cam.y() / p_in_cam.z() - T(observed_.y())));
    Eigen::Map<Vec2> out(residual);
    out = sqrt_information_.cast<T>() * e;
    return true;
  }

 private:
  Eigen::Vector2d observed_;
  Eigen::Vector3d landmark_;
  Eigen::Matrix2d sqrt_information_;
  Rigid3d cam_from_body_;
  double fx_, fy_;
};

}  // namespace semnav
