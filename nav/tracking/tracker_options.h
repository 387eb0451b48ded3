#pragma once
// Options of the feature tracker (nav/tracking/feature_tracker.h), one struct per YAML node.
// An optional preset lives in configs/tracking/default.yaml.

#include <cstdint>

#include "nav/core/config.h"
#include "nav/tracking/orb_extractor.h"

namespace semnav {

/// Pyramidal Lucas-Kanade (Bouguet 2000, cv::calcOpticalFlowPyrLK) with a forward-backward
/// consistency check (Kalal et al., ICPR 2010). The 15 px window is OpenVINS's; with 10
/// iterations instead of OpenCV's 21 px / 30 the flow costs a third less CPU time per frame
/// on the ci drive, with ATE and drift no worse (`semnav bench`, `semnav eval`, issue 6).
struct KltOptions {
  int window_px = 15;                     // square search window side [px]
  int pyramid_levels = 3;                 // levels above the base image [-]
  int max_iterations = 10;                // per level [-]
  double epsilon_px = 0.01;               // stop when the update is below this [px]
  double max_forward_backward_px = 0.5;   // |backward(forward(p)) - p| above this: lost [px]

  template <typename Io>
  void Map(Io& io) {
    io("window_px", window_px, Bounds::Closed(5, 101));
    io("pyramid_levels", pyramid_levels, Bounds::Closed(0, 8));
    io("max_iterations", max_iterations, Bounds::Closed(1, 1000));
    io("epsilon_px", epsilon_px, Bounds::Positive());
    io("max_forward_backward_px", max_forward_backward_px, Bounds::Positive());
  }
};

/// Epipolar outlier rejection between consecutive frames: RANSAC on the essential matrix
/// (Nister's five-point solver, cv::findEssentialMat) on undistorted normalized coordinates,
/// or, when a rotation prior is given, a two-point RANSAC for the translation direction.
struct RejectionOptions {
  bool enabled = true;
  double threshold_px = 1.0;    // Sampson / epipolar distance threshold, in pixels of the
                                // mean focal length [px]
  double confidence = 0.999;    // RANSAC confidence (five-point) [-]
  int min_points = 15;          // fewer tracked points: no rejection this frame [-]
  int max_iterations = 1000;    // RANSAC iterations (five-point: upper bound) [-]
  std::uint64_t seed = 0;       // seed of the two-point RANSAC's keyed stream [-]

  template <typename Io>
  void Map(Io& io) {
    io("enabled", enabled);
    io("threshold_px", threshold_px, Bounds::Positive());
    io("confidence", confidence, Bounds{0.0, 1.0, true, true});
    io("min_points", min_points, Bounds::Closed(8, 1000000));
    io("max_iterations", max_iterations, Bounds::Closed(1, 1000000));
    io("seed", seed);
  }
};

/// When a frame becomes a keyframe: the first frame, after tracking was lost, or when any
/// rule fires.
struct KeyframeOptions {
  double min_parallax_px = 20.0;        // median displacement since the last keyframe [px]
  double min_tracked_fraction = 0.6;    // fewer of its tracks alive than this fraction [-]
  double max_interval_s = 1.0;          // time since the last keyframe [s]

  template <typename Io>
  void Map(Io& io) {
    io("min_parallax_px", min_parallax_px, Bounds::Positive());
    io("min_tracked_fraction", min_tracked_fraction, Bounds::Unit());
    io("max_interval_s", max_interval_s, Bounds::Positive());
  }
};

/// When new tracks are sought (step 5 of FeatureTracker::Process); what is detected is the
/// orb node's (the paper's ORB-SLAM2 configuration). Detection runs on the first frame after
/// a start or reset, on keyframes when at_keyframes, and whenever fewer than
/// min_live_fraction * max_tracks tracks continue from the previous frame; other frames only
/// track. As in VINS-Mono and OpenVINS, which detect only to refill a depleted track set, and
/// ORB-SLAM2, which creates map points at keyframes: the smoother sees tracks only at
/// keyframes, so a track born there is observed at once. The keyframe rule
/// keyframe.min_tracked_fraction bounds the loss between keyframes, so with the defaults the
/// live-fraction rule acts only where the keyframe itself had few tracks (poor texture).
/// min_live_fraction = 1 detects on every frame with fewer than max_tracks tracks.
struct DetectionOptions {
  double min_live_fraction = 0.5;  // of max_tracks continued: fewer, detect this frame [-]
  bool at_keyframes = true;        // detect at every keyframe

  template <typename Io>
  void Map(Io& io) {
    io("min_live_fraction", min_live_fraction, Bounds::Unit());
    io("at_keyframes", at_keyframes);
  }
};

/// Everything the tracker is configured by.
struct TrackerOptions {
  OrbExtractorOptions orb;         // detection of new tracks (paper defaults)
  DetectionOptions detection;      // when new tracks are sought
  int max_tracks = 1000;           // active tracks kept; new ones fill up to this [-]
  double min_distance_px = 6.0;    // new tracks keep this far from existing ones [px]
  int border_px = 8;               // tracks closer to the image edge are out of view [px]
  int max_track_length = 200;      // observations after which a track is ended [-]
  int min_features = 50;           // fewer observations: status kTooFewFeatures [-]
  int min_tracked_features = 20;   // fewer tracks continued: status kTrackLost [-]
  KltOptions klt;
  RejectionOptions rejection;
  KeyframeOptions keyframe;

  template <typename Io>
  void Map(Io& io) {
    io("orb", orb);
    io("detection", detection);
    io("max_tracks", max_tracks, Bounds::Closed(1, 100000));
    io("min_distance_px", min_distance_px, Bounds::Closed(0.0, 1000.0));
    io("border_px", border_px, Bounds::Closed(0, 1000));
    io("max_track_length", max_track_length, Bounds::Closed(2, 1000000));
    io("min_features", min_features, Bounds::Closed(0, 100000));
    io("min_tracked_features", min_tracked_features, Bounds::Closed(0, 100000));
    io("klt", klt);
    io("rejection", rejection);
    io("keyframe", keyframe);
  }

  /// Cross-field rules (orb.Validate()). Throws InputError naming the field.
  void Validate() const;
};

}  // namespace semnav
