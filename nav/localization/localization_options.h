#pragma once
// Options of GPS-denied navigation against a pre-built landmark map (nav/localization,
// Murali, Chiu et al. ICRA 2017, s III-E): the odometry pipeline it runs on (tracker, track
// gate, smoother), the semantic gate of map matches (the `navigation` class set of
// configs/gates/navigation.yaml), and the 2D-3D matcher. Preset:
// configs/localization/default.yaml.
//
//   odometry: {...}   # OdometryOptions (configs/odometry/default.yaml keys)
//   gate: {...}       # GateOptions of map matches (configs/gates/navigation.yaml keys)
//   matching: {...}   # MapMatchingOptions

#include <filesystem>
#include <vector>

#include "nav/core/config.h"
#include "nav/odometry/odometry_options.h"
#include "nav/semantic/gate_options.h"
#include "nav/tracking/orb_extractor.h"

namespace semnav {

/// How the current keyframe's features are matched to map landmarks in view.
struct MapMatchingOptions {
  // ORB features of the keyframe image matched against the map's descriptors (the paper's
  // ORB-SLAM2 settings, s IV-A).
  OrbExtractorOptions orb;
  double min_depth_m = 1.0;    // landmarks nearer along the optical axis are skipped [m]
  double max_depth_m = 80.0;   // ... and farther [m]
  // Predicted pose uncertainty (1 sigma per axis): position [m] and rotation [rad] right
  // after a keyframe with map matches, growing linearly while none match, up to the caps.
  double position_sigma_m = 0.5;
  double rotation_sigma_rad = 0.01;
  double position_sigma_growth_m_s = 0.3;       // [m/s]
  double rotation_sigma_growth_rad_s = 0.003;   // [rad/s]
  double max_position_sigma_m = 5.0;            // [m]
  double max_rotation_sigma_rad = 0.05;         // [rad]
  double pixel_sigma_px = 2.0;  // feature location noise of a cross-session match [px]
  // Search window radius around a landmark's predicted pixel: k times the largest sigma of
  // its projected covariance, clamped [px].
  double search_sigma_k = 3.0;             // [-]
  double min_search_radius_px = 6.0;       // [px]
  double max_search_radius_px = 80.0;      // [px]
  int max_hamming_distance = 64;           // best descriptor distance at most this [bits]
  double lowe_ratio = 0.8;                 // best < ratio * second best (distinct features) [-]
  int max_level_difference = 2;            // |ORB level - map observation octave| [-]
  // Chi-square bound of the predicted reprojection error (2 dof; 9.21 = 99 %) [-].
  double chi2_threshold = 9.21;
  // After the smoother's solve a match whose whitened squared residual exceeds this is
  // removed (2 dof; 13.82 = 99.9 %) [-].
  double outlier_chi2 = 13.82;
  int max_matches = 150;                   // per keyframe, lowest distance first [-]
  // A feature within this distance of a tracked observation takes that track's label
  // history for the gate; otherwise the label at its pixel [px].
  double track_association_px = 2.0;
  // Keyframe runs without map matches at least this long are reported as stretches [s].
  double min_no_match_stretch_s = 1.0;

  template <typename Io>
  void Map(Io& io) {
    io("orb", orb);
    io("min_depth_m", min_depth_m, Bounds::Positive());
    io("max_depth_m", max_depth_m, Bounds::Positive());
    io("position_sigma_m", position_sigma_m, Bounds::Positive());
    io("rotation_sigma_rad", rotation_sigma_rad, Bounds::Positive());
    io("position_sigma_growth_m_s", position_sigma_growth_m_s, Bounds::NonNegative());
    io("rotation_sigma_growth_rad_s", rotation_sigma_growth_rad_s, Bounds::NonNegative());
    io("max_position_sigma_m", max_position_sigma_m, Bounds::Positive());
    io("max_rotation_sigma_rad", max_rotation_sigma_rad, Bounds::Positive());
    io("pixel_sigma_px", pixel_sigma_px, Bounds::Positive());
    io("search_sigma_k", search_sigma_k, Bounds::Positive());
    io("min_search_radius_px", min_search_radius_px, Bounds::Positive());
    io("max_search_radius_px", max_search_radius_px, Bounds::Positive());
    io("max_hamming_distance", max_hamming_distance, Bounds::Closed(0, 256));
    io("lowe_ratio", lowe_ratio, Bounds{0.0, 1.0, true, false});
    io("max_level_difference", max_level_difference, Bounds::Closed(0, 16));
    io("chi2_threshold", chi2_threshold, Bounds::Positive());
    io("outlier_chi2", outlier_chi2, Bounds::Positive());
    io("max_matches", max_matches, Bounds::Closed(1, 100000));
    io("track_association_px", track_association_px, Bounds::NonNegative());
    io("min_no_match_stretch_s", min_no_match_stretch_s, Bounds::NonNegative());
  }

  /// Cross-field rules (depth and radius ranges, sigma caps, orb). Throws InputError naming
  /// the fields.
  void Validate() const;
};

/// The odometry GPS-denied navigation runs on by default: OdometryOptions{} with 30
/// Levenberg-Marquardt iterations per keyframe instead of 10: with ~100 map factors per
/// keyframe about half the keyframes stopped at a cap of 10 (docs/experiments.md).
OdometryOptions LocalizationOdometryDefaults();

/// Everything GPS-denied navigation is configured by (see the file comment).
struct LocalizationOptions {
  OdometryOptions odometry = LocalizationOdometryDefaults();
  GateOptions gate = PaperGateOptions(GatePerspective::kNavigation);  // configs/gates/navigation.yaml
  MapMatchingOptions matching;

  template <typename Io>
  void Map(Io& io) {
    io("odometry", odometry);
    io("gate", gate);
    io("matching", matching);
  }

  /// Validates the sub-options. Throws InputError naming the node.
  void Validate() const;
};

/// Reads localization options from a document; class names of both gates are checked with
/// file and line first (ReadGateOptions). Throws InputError.
LocalizationOptions ReadLocalizationOptions(const ConfigDocument& doc);

/// Loads a YAML file (configs/localization/default.yaml), applies overrides, reads it.
LocalizationOptions LoadLocalizationOptions(const std::filesystem::path& path,
                                            const std::vector<ConfigOverride>& overrides = {});

}  // namespace semnav
