#pragma once
// What the feature tracker returns for one camera frame (a value, no references into the
// tracker), in the Ceres Solver::Summary style: a status, a message and the key numbers.

#include <compare>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "nav/core/semantic_class.h"
#include "nav/semantic/label_histogram.h"
#include "nav/tracking/orb_extractor.h"

namespace semnav {

/// Identity of one feature track (one physical point followed across frames). Ids are
/// assigned 0, 1, 2, ... in birth order and never reused within a tracker.
struct TrackId {
  std::int64_t value = -1;
  auto operator<=>(const TrackId&) const = default;
};

/// One feature seen in the current frame.
struct FeatureObservation {
  TrackId track_id;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // distorted image coordinates [px]
  // Undistorted normalized image coordinates (X/Z, Y/Z) in the camera frame, from
  // PinholeRadtan::Unproject [-].
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero();
  // Predicted label at the (rounded) pixel of CameraFrame::labels; kVoid when the frame has
  // no labels or the pixel is void.
  SemanticClass label = SemanticClass::kVoid;
  LabelHistogram label_counts;  // labels of all observations of the track so far, this included
  int track_length = 1;         // observations of the track so far, this included [-]
  bool is_new = true;           // born in this frame
  OrbDescriptor descriptor{};   // descriptor at the track's birth (detection) [-]
};

/// Why a track ended.
enum class TrackEndReason : std::uint8_t {
  kOutOfView,       // left the image (or its border) or could not be undistorted
  kFlowFailed,      // optical flow did not converge or failed the forward-backward check
  kRejected,        // failed the epipolar (RANSAC / rotation-prior) consistency check
  kMaxLength,       // reached max_track_length observations
};

/// "out_of_view", "flow_failed", "rejected", "max_length".
std::string_view Name(TrackEndReason r);

/// A track that ended in this frame (its last observation was in an earlier frame).
struct EndedTrack {
  TrackId track_id;
  TrackEndReason reason = TrackEndReason::kOutOfView;
  int track_length = 0;         // observations it had [-]
  LabelHistogram label_counts;  // final label counts (what the gate decides from)
};

enum class TrackingStatus : std::uint8_t {
  kOk,
  kTooFewFeatures,  // fewer than min_features observations in this frame
  kTrackLost,       // fewer than min_tracked_features tracks survived from the previous frame
};

/// "ok", "too_few_features", "track_lost".
std::string_view Name(TrackingStatus s);

/// Time per stage [ms]: wall clock, and process CPU time (std::clock: all threads of the
/// process, so parallel OpenCV work counts in full and other processes' load does not);
/// measured, not deterministic (excluded from comparisons).
struct TrackingTimings {
  double detect_ms = 0.0;  // ORB extraction and new-track selection (0-ish when skipped)
  double track_ms = 0.0;   // optical-flow pyramid, forward and backward flow
  double reject_ms = 0.0;  // undistortion and epipolar outlier rejection
  double total_ms = 0.0;
  double detect_cpu_ms = 0.0;
  double track_cpu_ms = 0.0;
  double reject_cpu_ms = 0.0;
  double total_cpu_ms = 0.0;
};

/// The tracker's output for one frame.
struct TrackingResult {
  TrackingStatus status = TrackingStatus::kOk;
  std::string message;  // human-readable summary of the frame (or of what went wrong)
  std::int64_t t_ns = 0;
  std::int64_t frame_index = 0;  // 0 for the first frame given to the tracker [-]
  std::vector<FeatureObservation> observations;  // continued tracks first, then new ones
  std::vector<EndedTrack> ended;                 // tracks that ended at this frame
  int num_tracked = 0;         // tracks continued from the previous frame [-]
  int num_new = 0;             // tracks born in this frame [-]
  int num_lost = 0;            // == ended.size() [-]
  int num_flow_failed = 0;     // ended by optical flow / forward-backward check [-]
  int num_rejected = 0;        // ended by the epipolar check [-]
  int num_detected = 0;        // ORB features extracted (0 when detection was skipped) [-]
  bool detection_ran = false;  // new tracks were sought (TrackerOptions::detection rules)
  bool is_keyframe = false;
  double median_parallax_px = 0.0;  // median displacement since the last keyframe [px]
  double tracked_fraction = 1.0;    // of the last keyframe's tracks still alive [-]
  TrackingTimings timings;
};

}  // namespace semnav
