#pragma once
// The feature-tracking frontend: ORB detection (orb_extractor.h), frame-to-frame pyramidal
// KLT with a forward-backward check, epipolar outlier rejection, track lifecycle, keyframe
// selection, and the per-track semantic label histogram the gate decides from (Murali et al.
// 2017, s III-B/C).
//
// Per frame (FeatureTracker::Process):
//  1. tracks that reached max_track_length end (kMaxLength);
//  2. the others are tracked from the previous frame with KLT; with a rotation prior the
//     flow starts at the rotation-predicted pixel; tracks whose flow fails or whose backward
//     flow does not return within max_forward_backward_px end (kFlowFailed); tracks within
//     border_px of the edge end (kOutOfView);
//  3. surviving pixels are undistorted (PinholeRadtan::Unproject) and checked for epipolar
//     consistency with the previous frame (rotation-prior two-point RANSAC when the IMU
//     rotation is given, else essential-matrix RANSAC); outliers end (kRejected);
//  4. keyframe: first frame, tracking lost, median parallax since the last keyframe >=
//     min_parallax_px, fraction of its tracks alive < min_tracked_fraction, or
//     max_interval_s elapsed (decided from the continued tracks, before detection);
//  5. when fewer than max_tracks remain and a detection rule fires (first frame, a keyframe,
//     fewer than detection.min_live_fraction * max_tracks continued; DetectionOptions), ORB
//     features at least min_distance_px from every live track start new tracks, strongest
//     FAST response first (only those are oriented and described);
//  6. every observation takes the label at its rounded pixel from CameraFrame::labels into
//     the track's histogram.
// Deterministic: same frames and options give identical results (timings aside): OpenCV's
// RANSAC has a fixed internal seed, the rotation-prior RANSAC draws from a keyed stream
// (seed, frame index), KLT is per point.

#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "nav/core/camera.h"
#include "nav/core/measurements.h"
#include "nav/tracking/tracker_options.h"
#include "nav/tracking/tracking_result.h"

namespace semnav {

class FeatureTracker {
 public:
  /// Validates the options (InputError naming the field).
  FeatureTracker(const PinholeRadtan& camera, const TrackerOptions& options);
  ~FeatureTracker();
  FeatureTracker(FeatureTracker&&) noexcept;
  FeatureTracker& operator=(FeatureTracker&&) noexcept;

  /// Tracks one frame. `cur_cam_from_prev_cam` is the rotation of the camera frame from the
  /// previous frame to this one (e.g. integrated gyro rates rotated by body_from_cam), used as
  /// a flow prior and for the epipolar check; nullopt when unknown.
  /// Throws InputError when the image is empty or its size differs from the camera's, when
  /// the label image's size differs from the image's, or when t_ns does not increase.
  TrackingResult Process(const CameraFrame& frame,
                         const std::optional<Eigen::Quaterniond>& cur_cam_from_prev_cam =
                             std::nullopt);

  /// Ends every track (without reporting them) and forgets the previous frame; ids keep
  /// increasing.
  void Reset();

  /// Live tracks after the last Process.
  int num_active_tracks() const;

  const TrackerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semnav
