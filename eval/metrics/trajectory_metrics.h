#pragma once
// Trajectory accuracy metrics as the paper and the usual tools define them (NOTES.md
// "Metrics"):
// - ATE/APE: translation error per estimated pose against the truth interpolated at its
//   stamp, optionally after Umeyama alignment (evo's APE); geo-referenced runs are scored
//   without alignment. Statistics include the 90th percentile, which evo lacks.
// - KITTI odometry drift: segments of 100, 200, ..., 800 m of ground-truth path length
//   starting every 10 poses; E = (P_first^-1 P_last)^-1 (G_first^-1 G_last); translational
//   error |t(E)| / length, rotational angle(E) / length; all segments pooled and averaged;
//   reported in percent and deg/m. No alignment.
// - The ATE vectors in the true body frame: along-track, cross-track and vertical error.
// - RPE over a fixed number of poses, final location error, path length.

#include <cstdint>
#include <vector>

#include "nav/core/trajectory.h"

namespace semnav::eval {

/// Summary statistics of non-negative errors. Percentiles interpolate linearly between
/// order statistics (numpy's default). All zero when empty (count says so).
struct ErrorStats {
  int count = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, p90 = 0.0, max = 0.0, std = 0.0;
};

ErrorStats ComputeStats(std::vector<double> errors);

/// Percentile q in [0, 100] of values (linear interpolation); 0 for an empty list.
double Percentile(std::vector<double> values, double q);

/// Least-squares similarity/rigid alignment (Umeyama 1991, IEEE PAMI 13(4)) of `source`
/// points onto `target`: target ~= s R source + t. With `with_scale` false, s = 1.
struct Alignment {
  Rigid3d target_from_source;
  double scale = 1.0;
};
Alignment UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, bool with_scale);

enum class AlignMode { kNone, kSe3 };

/// Per-pose translation errors of an estimate against the truth. Estimated poses outside the
/// truth's time span are skipped (and counted in `unmatched`).
struct AbsoluteError {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::vector<double> errors_m;      // per matched pose, in estimate order
  // The same errors as vectors (estimate minus truth) in the true body frame: x forward
  // (along-track), y left (cross-track), z up [m].
  std::vector<Eigen::Vector3d> errors_in_body_m;
  std::vector<double> distance_m;    // ground-truth path length at each matched pose
  std::vector<std::int64_t> t_ns;    // stamps of matched poses
  Alignment alignment;               // applied to the estimate (identity for kNone)
  int unmatched = 0;
};
AbsoluteError ComputeAbsoluteError(const Trajectory& estimate, const Trajectory& truth,
                                   AlignMode mode);

/// Per body axis (forward, left, up) the RMS and the mean of AbsoluteError::errors_in_body_m
/// [m]; zero when there are none.
struct AxisErrors {
  Eigen::Vector3d rmse = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
};
AxisErrors ComputeAxisErrors(const std::vector<Eigen::Vector3d>& errors_in_body_m);

/// KITTI-style drift (see above).
struct DriftResult {
  double translation_pct = 0.0;     // mean over segments of |t(E)| / length * 100
  double rotation_deg_per_m = 0.0;  // mean over segments of angle(E) / length
  int segments = 0;                 // 0 when the path is shorter than the shortest length
};
DriftResult ComputeKittiDrift(const Trajectory& estimate, const Trajectory& truth,
                              const std::vector<double>& lengths_m = {100, 200, 300, 400, 500,
                                                                      600, 700, 800},
                              int step_poses = 10);

/// Distance between the last estimated position and the truth at its stamp [m]; -1 when
/// the last pose has no truth.
double FinalLocationError(const Trajectory& estimate, const Trajectory& truth);

/// Length of a trajectory's polyline [m].
double PathLength(const Trajectory& trajectory);

}  // namespace semnav::eval
