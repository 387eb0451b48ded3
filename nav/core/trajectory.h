#pragma once
// Stamped pose sequences and their text formats, shared by `nav` (which writes estimated
// trajectories) and `eval` (which reads them beside the truth).
//
// Formats:
// - TUM: "t tx ty tz qx qy qz qw" per line, t in seconds, quaternion w LAST.
// - EuRoC ground truth (state_groundtruth_estimate0/data.csv): 17 columns, t [ns], p xyz,
//   q wxyz (w FIRST), v xyz, bg xyz, ba xyz.
// - KITTI: 12 numbers per line, the 3x4 row-major pose relative to the first pose.
// - Pose covariances (pose_covariance.csv of a nav run): t [ns] and the 36 entries of a 6x6
//   row-major covariance in the pose's tangent space [dp in world (m), dtheta on the body's
//   right (rad)] (nav/estimation/manifolds.h).
// Every parser rejects malformed rows with "file:line: ..." (nav/core/csv.h) and requires
// strictly increasing timestamps.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "nav/core/geometry.h"

namespace semnav {

/// A pose at a time: world_from_body (or world_from_cam where a function says so).
struct StampedPose {
  std::int64_t t_ns = 0;
  Rigid3d world_from_body;
};

/// Full navigation state of the EuRoC ground-truth format.
struct StampedState {
  std::int64_t t_ns = 0;
  Rigid3d world_from_body;
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
};

using Trajectory = std::vector<StampedPose>;

std::string FormatTum(const Trajectory& trajectory);
Trajectory ParseTum(std::string_view text, std::string_view source);

/// EuRoC ground-truth text (header + 17 columns per state), numbers in the shortest form that
/// reads back to the same double, quaternions with w >= 0.
std::string FormatEurocStates(const std::vector<StampedState>& states);
std::vector<StampedState> ParseEurocStates(std::string_view text, std::string_view source);

/// A pose covariance at a time, in the tangent space of the format comment above.
struct StampedPoseCovariance {
  std::int64_t t_ns = 0;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/// pose_covariance.csv text (header + 37 columns per row), numbers read back exactly.
std::string FormatPoseCovariances(const std::vector<StampedPoseCovariance>& covariances);
/// Parses it; rejects non-finite or asymmetric matrices and non-increasing stamps.
std::vector<StampedPoseCovariance> ParsePoseCovariances(std::string_view text,
                                                        std::string_view source);

/// KITTI lines of the poses relative to the first: (P_0^-1 P_i) as 3x4 row-major.
std::string FormatKitti(const Trajectory& trajectory);

/// The pose at t_ns by interpolation (Interpolate) between the bracketing samples of a
/// time-sorted trajectory; nullopt outside [first, last].
std::optional<Rigid3d> PoseAt(const Trajectory& trajectory, std::int64_t t_ns);

/// Poses of a state sequence.
Trajectory PosesOf(const std::vector<StampedState>& states);

}  // namespace semnav
