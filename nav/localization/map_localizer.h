#pragma once
// GPS-denied navigation against a pre-built landmark map: the paper's third perspective
// (Murali, Chiu et al. ICRA 2017, s III-E and IV-C; the system of Chiu et al. 2016).
//
// Runs the visual-inertial odometry (nav/odometry: tracker -> track gate -> sliding-window
// smoother) and, at every keyframe, through the odometry's keyframe hook and before the
// smoother step:
//   1. queries the map for landmarks in view at the IMU-predicted pose (MapSource::InView);
//   2. extracts ORB features of the keyframe image (the paper's ORB settings) and attaches
//      to each the label history of the tracked feature at its keypoint, if any;
//   3. matches them (map_matcher.h: search windows sized by the predicted pose uncertainty,
//      Hamming distance + Lowe ratio, chi-square check against the prediction, the semantic
//      gate of the `navigation` class set on the landmark's class and on the observation's
//      label history; gate policy off uses every match);
//   4. adds each surviving 2D-3D match to the keyframe as one map-landmark observation
//      (factor on the pose only, whitened by the pixel sigma and the landmark covariance;
//      smoother.h).
// Where no landmark matches, the estimate keeps propagating on IMU and tracks; such
// stretches are reported. GPS fixes are ignored (GPS-denied): the initial state comes from
// the caller (InitialStateFrom). The predicted pose uncertainty that sizes the search
// windows is modelled, not estimated: the configured sigmas right after a keyframe with
// matches, growing linearly with the time without (MapMatchingOptions).
// Deterministic for the same events, map and options (timings aside).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/measurements.h"
#include "nav/localization/localization_options.h"
#include "nav/localization/map_matcher.h"
#include "nav/localization/map_source.h"
#include "nav/odometry/visual_inertial_odometry.h"

namespace semnav {

/// What the matcher did at one keyframe.
struct KeyframeMatchRecord {
  std::int64_t t_ns = 0;
  std::int64_t frame_index = 0;
  int num_features = 0;              // ORB features extracted [-]
  MapMatchStats stats;
  double position_sigma_m = 0.0;     // modelled predicted-pose sigma used [m]
  double rotation_sigma_rad = 0.0;   // [rad]
  double matching_ms = 0.0;          // query + extraction + matching, wall clock [ms]
  std::vector<MapMatch> matches;     // the accepted matches, as given to the smoother
};

/// A run of consecutive keyframes without map matches: from the last keyframe with matches
/// before it (or the first keyframe) to the next one with matches (or the last keyframe).
struct NoMatchStretch {
  std::int64_t start_t_ns = 0;
  std::int64_t end_t_ns = 0;
  double duration_s = 0.0;
  int keyframes = 0;          // keyframes without matches in it [-]
  bool until_end = false;     // still open at the last keyframe
};

/// Everything a localization run produced.
struct LocalizationResult {
  OdometryResult odometry;                   // frames, gate log of tracks, counters
  std::vector<KeyframeMatchRecord> keyframes;  // one per hooked keyframe, in order
  // Stretches at least matching.min_no_match_stretch_s long.
  std::vector<NoMatchStretch> no_match_stretches;
  std::int64_t total_matches = 0;
  int keyframes_with_matches = 0;
  double longest_no_match_s = 0.0;  // over all stretches, short ones included [s]
};

class MapLocalizer {
 public:
  /// Validates the options (InputError). `map` must not be null.
  MapLocalizer(const LocalizationOptions& options, const CameraRig& rig,
               const Eigen::Vector3d& gravity_in_world_m_s2, const NavState& initial,
               std::unique_ptr<MapSource> map);
  ~MapLocalizer();
  MapLocalizer(const MapLocalizer&) = delete;
  MapLocalizer& operator=(const MapLocalizer&) = delete;

  /// Feeds one event (VisualInertialOdometry::AddEvent semantics; GPS is ignored). Throws
  /// InputError for a camera image of the wrong size, or for a map read error.
  std::optional<OdometryFrame> AddEvent(const SensorEvent& event);

  /// The result so far.
  LocalizationResult Result() const;

  const LocalizationOptions& options() const;
  const MapSource& map() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One accepted map match of a run, as <run>/map_match_log.csv holds it (for the evaluator,
/// which projects the landmark into the true camera at t_ns). The log leaves out the match's
/// feature_index and cov_m2, which stay at their defaults.
struct LoggedMapMatch {
  std::int64_t t_ns = 0;  // the keyframe's stamp
  MapMatch match;
};

/// "#t_ns,landmark_id,class,u_px,v_px,x_m,y_m,z_m,hamming,chi2,kept" and one row per match
/// of every keyframe, in order (class by name; numbers round-trip; kept 1 or 0).
std::string FormatMapMatchLog(const std::vector<KeyframeMatchRecord>& keyframes);

/// Parses FormatMapMatchLog's text; InputError "source:line: ..." on a bad header, row,
/// class name or non-finite number.
std::vector<LoggedMapMatch> ParseMapMatchLog(std::string_view text, const std::string& source);

/// Runs over a whole event list (sorted with SortEvents first).
LocalizationResult RunLocalization(const LocalizationOptions& options, const CameraRig& rig,
                                   const Eigen::Vector3d& gravity_in_world_m_s2,
                                   const NavState& initial, std::unique_ptr<MapSource> map,
                                   std::vector<SensorEvent> events);

}  // namespace semnav
