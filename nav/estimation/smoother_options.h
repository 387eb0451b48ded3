#pragma once
// Options of the sliding-window visual-inertial smoother (configs/estimation/*.yaml).

#include <span>

#include <Eigen/Core>

#include "nav/core/config.h"
#include "nav/estimation/imu_preintegration.h"

namespace semnav {

/// Robust loss on reprojection residuals (Ceres HuberLoss / CauchyLoss, or none).
enum class RobustLoss { kNone, kHuber, kCauchy };
std::span<const EnumName<RobustLoss>> EnumNames(RobustLoss);

/// What happens to the oldest keyframe when the window is full.
///  kSchur: marginalized into a linearized prior (Schur complement, docs/preintegration.md s7).
///  kFixOldest: dropped, and the new oldest keyframe's states are held constant (the naive
///  baseline, kept for comparisons).
enum class MarginalizationMode { kSchur, kFixOldest };
std::span<const EnumName<MarginalizationMode>> EnumNames(MarginalizationMode);

/// Standard deviations of the prior on the configured initial state.
struct InitialPriorOptions {
  double position_sigma_m = 0.01;          // [m] per axis
  double rotation_sigma_rad = 0.01;        // [rad] per axis (body-frame tangent)
  double velocity_sigma_m_s = 0.1;         // [m/s] per axis
  double gyro_bias_sigma_rad_s = 0.01;     // [rad/s] per axis
  double accel_bias_sigma_m_s2 = 0.1;      // [m/s^2] per axis

  template <typename Io>
  void Map(Io& io) {
    io("position_sigma_m", position_sigma_m, Bounds::Positive());
    io("rotation_sigma_rad", rotation_sigma_rad, Bounds::Positive());
    io("velocity_sigma_m_s", velocity_sigma_m_s, Bounds::Positive());
    io("gyro_bias_sigma_rad_s", gyro_bias_sigma_rad_s, Bounds::Positive());
    io("accel_bias_sigma_m_s2", accel_bias_sigma_m_s2, Bounds::Positive());
  }
};

/// The wheel-odometer velocity factor at each keyframe (wheel_speed_factor.h): forward speed
/// and the non-holonomic constraint. Off by default: the paper's system is IMU + camera.
struct WheelSpeedOptions {
  bool enabled = false;
  // Forward: odometer noise plus its uncalibrated scale factor at driving speed [m/s].
  double forward_sigma_m_s = 0.05;
  // Sideways and vertical body-origin velocity a car does not have, up to suspension motion
  // and tyre slip [m/s].
  double lateral_sigma_m_s = 0.05;
  double vertical_sigma_m_s = 0.1;
  // Samples around the keyframe time farther than this are a dropout: no factor [s].
  double max_time_offset_s = 0.05;

  template <typename Io>
  void Map(Io& io) {
    io("enabled", enabled);
    io("forward_sigma_m_s", forward_sigma_m_s, Bounds::Positive());
    io("lateral_sigma_m_s", lateral_sigma_m_s, Bounds::Positive());
    io("vertical_sigma_m_s", vertical_sigma_m_s, Bounds::Positive());
    io("max_time_offset_s", max_time_offset_s, Bounds::Closed(0.0, 1.0));
  }
  Eigen::Vector3d Sigmas() const { return {forward_sigma_m_s, lateral_sigma_m_s, vertical_sigma_m_s}; }
};

struct SmootherOptions {
  int window_size = 10;              // keyframes kept in the optimization [-], >= 2
  int max_iterations = 10;           // Levenberg-Marquardt iterations per step [-]
  int num_threads = 1;               // Ceres threads [-]; 1 is bit-reproducible (Ceres'
                                     // threaded Schur elimination may reorder sums)
  MarginalizationMode marginalization = MarginalizationMode::kSchur;
  ImuNoiseOptions imu;
  double max_imu_gap_s = 0.05;       // a hold longer than this is flagged as a gap [s]
  // Bias change since preintegration above which an interval is re-integrated instead of
  // first-order corrected.
  double repropagate_gyro_bias_rad_s = 0.005;   // [rad/s]
  double repropagate_accel_bias_m_s2 = 0.05;    // [m/s^2]
  double pixel_sigma_px = 1.0;       // reprojection noise [px]
  RobustLoss robust_loss = RobustLoss::kHuber;
  double robust_loss_scale = 2.0;    // loss scale in whitened units (sigmas) [-]
  double min_parallax_deg = 1.0;     // triangulation: minimum ray angle [deg]
  double min_depth_m = 0.5;          // triangulation and optimization: minimum depth [m]
  double max_depth_m = 200.0;        // triangulation: maximum depth [m]
  double max_triangulation_error_px = 3.0;  // triangulation: max reprojection error [px]
  double outlier_threshold_px = 6.0;  // after a solve: observations above this are removed [px]
  double gps_max_time_offset_s = 0.005;  // GPS fix vs keyframe time [s]
  Eigen::Vector3d gps_lever_arm_in_body_m = Eigen::Vector3d::Zero();  // antenna [m], body
  InitialPriorOptions initial_prior;
  WheelSpeedOptions wheel_speed;
  // Schur marginalization keeps the information that the marginalized keyframe's
  // observations add to each landmark seen elsewhere in the window (the landmark eliminated
  // by nullspace projection, docs/preintegration.md s7); false drops those observations.
  bool marginalize_landmarks = true;
  // Compute the newest pose's marginal covariance after each solve (ceres::Covariance).
  bool compute_latest_covariance = false;

  template <typename Io>
  void Map(Io& io) {
    io("window_size", window_size, Bounds::AtLeast(2));
    io("max_iterations", max_iterations, Bounds::AtLeast(1));
    io("num_threads", num_threads, Bounds::AtLeast(1));
    io("marginalization", marginalization);
    io("imu", imu);
    io("max_imu_gap_s", max_imu_gap_s, Bounds::Positive());
    io("repropagate_gyro_bias_rad_s", repropagate_gyro_bias_rad_s, Bounds::Positive());
    io("repropagate_accel_bias_m_s2", repropagate_accel_bias_m_s2, Bounds::Positive());
    io("pixel_sigma_px", pixel_sigma_px, Bounds::Positive());
    io("robust_loss", robust_loss);
    io("robust_loss_scale", robust_loss_scale, Bounds::Positive());
    io("min_parallax_deg", min_parallax_deg, Bounds::Closed(0.0, 90.0));
    io("min_depth_m", min_depth_m, Bounds::Positive());
    io("max_depth_m", max_depth_m, Bounds::Positive());
    io("max_triangulation_error_px", max_triangulation_error_px, Bounds::Positive());
    io("outlier_threshold_px", outlier_threshold_px, Bounds::Positive());
    io("gps_max_time_offset_s", gps_max_time_offset_s, Bounds::NonNegative());
    io("gps_lever_arm_in_body_m", gps_lever_arm_in_body_m);
    io("initial_prior", initial_prior);
    io("wheel_speed", wheel_speed);
    io("marginalize_landmarks", marginalize_landmarks);
    io("compute_latest_covariance", compute_latest_covariance);
  }

  /// Cross-field rules (min_depth_m < max_depth_m); throws InputError naming the fields.
  void Validate() const;
};

}  // namespace semnav
