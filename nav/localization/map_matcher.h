#pragma once
// 2D-3D matching of a keyframe's ORB features against the map landmarks in view (Murali,
// Chiu et al. ICRA 2017, s III-E: "the pre-built database is used by the landmark matching
// module to match features ... on new perceived video frames"), with the semantic gate on
// both sides of every match.
//
// For each candidate landmark (MapSource::InView at the IMU-predicted pose):
//  1. gate on the map side: the gate's verdict on the landmark's label counts must accept
//     (policy off: always);
//  2. predicted pixel and its covariance S = sigma_px^2 I + J_l Sigma_l J_l^T + J_x Sigma_x J_x^T
//     (map_landmark_factor.h; Sigma_x the predicted pose covariance, block-diagonal from the
//     configured sigmas), search radius r = clamp(k sqrt(lambda_max(S)), min, max) [px];
//  3. features inside the radius whose ORB level is within max_level_difference of a stored
//     observation's octave: the Hamming distance is the minimum over the landmark's stored
//     descriptors; best <= max_hamming_distance and best < lowe_ratio * second best;
//  4. chi-square check of the predicted reprojection error: e^T S^-1 e <= chi2_threshold;
//  5. gate on the observation side: the matched keypoint is one more imaged feature of the
//     map landmark, so its labels (the label history of the tracked feature at the keypoint,
//     a tracker observation within track_association_px, or without a track the label at the
//     keypoint) are added to the landmark's label counts and the gate must accept the sum:
//     "the mode of the labels from all tracked 2D imaged features of the same 3D landmark"
//     (s III-D). A current history that outweighs the map's counts with an invalid class (a
//     parked car now in front of a facade) rejects the match; a young track's few noisy
//     labels do not;
//  6. one landmark per feature (lowest distance wins, then lowest landmark id), at most
//     max_matches matches, lowest distance first.
// Deterministic (no randomness; ties broken by id and feature index).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nav/core/camera.h"
#include "nav/core/geometry.h"
#include "nav/localization/localization_options.h"
#include "nav/localization/map_source.h"
#include "nav/semantic/gate.h"
#include "nav/tracking/orb_extractor.h"

namespace semnav {

/// One feature of the current keyframe offered to the matcher.
struct MatchFeature {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // distorted image coordinates [px]
  int level = 0;                                    // ORB pyramid level [-]
  OrbDescriptor descriptor{};
  SemanticClass label = SemanticClass::kVoid;  // predicted label at the pixel
  bool has_track = false;                      // associated with a tracked feature
  LabelHistogram track_labels;                 // that track's label history
};

/// One accepted 2D-3D match.
struct MapMatch {
  std::int64_t landmark_id = -1;
  int feature_index = -1;  // into the feature list
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();            // [px]
  Eigen::Vector3d p_in_world = Eigen::Vector3d::Zero();       // [m]
  Eigen::Matrix3d cov_m2 = Eigen::Matrix3d::Zero();           // [m^2]
  SemanticClass landmark_class = SemanticClass::kVoid;
  int distance = 0;          // Hamming [bits]
  double chi2 = 0.0;         // predicted reprojection error, Mahalanobis squared [-]
  // False when the smoother removed the observation after a solve (its whitened residual at
  // the solved pose over matching.outlier_chi2); set by MapLocalizer::Result.
  bool kept = true;
};

/// Counts of one matching pass (each candidate lands in exactly one bucket).
struct MapMatchStats {
  int candidates = 0;               // landmarks in view
  int rejected_landmark_class = 0;  // gate on the map side
  int behind_camera = 0;            // could not be projected at the predicted pose
  int no_feature_in_window = 0;
  int descriptor_failed = 0;        // best distance too large, or the ratio test failed
  int chi2_failed = 0;
  int rejected_observation_class = 0;  // gate on the observation side
  int duplicate_feature = 0;        // lost the feature to a better landmark, or over the cap
  int matched = 0;
  double mean_search_radius_px = 0.0;  // over projected candidates [px]
};

/// What a matching pass returns.
struct MapMatchResult {
  std::vector<MapMatch> matches;
  MapMatchStats stats;
};

/// Runs the matcher (see the file comment). `world_from_body` is the predicted pose,
/// `position_sigma_m` / `rotation_sigma_rad` its 1-sigma uncertainty per axis.
MapMatchResult MatchMapLandmarks(const std::vector<MapCandidate>& candidates,
                                 const std::vector<MatchFeature>& features,
                                 const Rigid3d& world_from_body, const Rigid3d& body_from_cam,
                                 const PinholeRadtan& camera, double position_sigma_m,
                                 double rotation_sigma_rad, const SemanticGate& gate,
                                 const MapMatchingOptions& options);

}  // namespace semnav
