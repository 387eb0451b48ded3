#pragma once
// Camera resection against a landmark map, the experiment of Murali et al. 2017 s IV-B
// (Table I): a test frame's ORB features are matched to the stored observations of the one
// map keyframe nearest to the frame's true pose, the camera pose world_from_cam is solved
// from the 2D-3D matches by PnP inside RANSAC, and its position is compared with the truth.
// "Without selection" uses every match; "with selection" keeps only matches whose map
// landmark class (and, when the frame has labels, whose predicted label at the keypoint) is a
// valid class of the mapping gate (configs/gates/mapping.yaml).
//
// The core (MatchDescriptors, SolveResection, ResectFrame) takes keypoints, descriptors and
// labels, not images, so it is testable without rendering; ExtractResectionFeatures is the
// thin image -> ORB wrapper.
//
// Frames and units (ARCHITECTURE.md s3): world ENU metres, OpenCV camera axes, poses
// world_from_cam; pixels are distorted image coordinates of the camera (PinholeRadtan, pixel
// centres at integers), undistorted exactly with PinholeRadtan::Unproject before the PnP.
// Deterministic: RANSAC runs on OpenCV's generator, reseeded with ResectionOptions::
// ransac_seed before every solve (cv::theRNG() is thread-local), so a frame's result is a
// pure function of its inputs whatever the thread that solves it.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "eval/metrics/trajectory_metrics.h"
#include "nav/core/camera.h"
#include "nav/core/config.h"
#include "nav/core/geometry.h"
#include "nav/core/image.h"
#include "nav/core/semantic_class.h"
#include "nav/mapping/landmark_map.h"
#include "nav/tracking/orb_extractor.h"

namespace semnav::eval {

/// Parameters of the resection experiment. Defaults: matching as ORB-SLAM2's relocalisation
/// (Mur-Artal & Tardos 2017: Lowe ratio, Hamming threshold) and a PnP-RANSAC as OpenCV's.
struct ResectionOptions {
  double max_keyframe_distance_m = 10.0;  // true camera to map keyframe centre, > 0 [m]
  double max_view_angle_deg = 45.0;       // between the optical axes, in (0, 180] [deg]
  int max_hamming_distance = 64;          // best match must be at most this, 0..256 [bits]
  double ratio = 0.8;                     // best < ratio * second best (Lowe), in (0, 1] [-]
  bool mutual_best = true;                // the landmark's best feature must be the feature too
  int min_matches = 6;                    // fewer (selected) matches: kTooFewMatches [-]
  int min_inliers = 6;                    // fewer RANSAC inliers: kTooFewInliers [-]
  int ransac_iterations = 1000;           // RANSAC iteration cap [-]
  double ransac_confidence = 0.999;       // RANSAC confidence, in (0, 1) [-]
  double ransac_threshold_px = 4.0;       // reprojection inlier threshold, undistorted [px]
  std::uint64_t ransac_seed = 2017;  // state of cv::theRNG() before every solve [-]

  template <typename Io>
  void Map(Io& io) {
    io("max_keyframe_distance_m", max_keyframe_distance_m, Bounds::Positive());
    io("max_view_angle_deg", max_view_angle_deg, Bounds{0.0, 180.0, true, false});
    io("max_hamming_distance", max_hamming_distance, Bounds::Closed(0, 256));
    io("ratio", ratio, Bounds{0.0, 1.0, true, false});
    io("mutual_best", mutual_best);
    io("min_matches", min_matches, Bounds::Closed(4, 1000000));
    io("min_inliers", min_inliers, Bounds::Closed(4, 1000000));
    io("ransac_iterations", ransac_iterations, Bounds::Closed(1, 1000000));
    io("ransac_confidence", ransac_confidence, Bounds{0.0, 1.0, true, true});
    io("ransac_threshold_px", ransac_threshold_px, Bounds::Positive());
    io("ransac_seed", ransac_seed);
  }

  /// Checks every field against the bounds above (InputError naming the field and value).
  void Validate() const;
};

/// One feature of a test frame.
struct ResectionFeature {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // distorted image coordinates [px]
  MapDescriptor descriptor{};                       // 256-bit ORB descriptor
  SemanticClass label = SemanticClass::kVoid;       // predicted label at the pixel (kVoid: none)
};

/// One map landmark as seen by the chosen keyframe: its stored observation's descriptor and
/// the landmark's position and class.
struct ResectionCandidate {
  MapLandmarkId landmark_id;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();  // ENU [m]
  SemanticClass semantic_class = SemanticClass::kVoid;          // the map's class (label mode)
  MapDescriptor descriptor{};  // of the keyframe's observation
};

/// A putative 2D-3D correspondence: feature index, candidate index, Hamming distance.
struct DescriptorMatch {
  int feature = -1;
  int candidate = -1;
  int distance = 0;  // [bits]
  bool operator==(const DescriptorMatch&) const = default;
};

/// Brute-force Hamming matching of every feature to the candidates: the nearest candidate
/// is kept when its distance is <= max_hamming_distance, below ratio x the second nearest
/// (when there is a second), and, with mutual_best, when the feature is also the candidate's
/// nearest feature (ties go to the lower index). Sorted by feature index; each candidate is
/// used at most once. Empty inputs give no matches.
std::vector<DescriptorMatch> MatchDescriptors(const std::vector<ResectionFeature>& features,
                                              const std::vector<ResectionCandidate>& candidates,
                                              const ResectionOptions& options);

/// valid[LabelIndex(c)]: the classes semantic selection keeps (GateOptions::ValidMask()).
using ClassMask = std::array<bool, kNumSemanticClasses>;

/// Whether semantic selection keeps a match: the landmark's map class is valid, and the
/// feature's predicted label is valid or kVoid (a Void label carries no class evidence, as
/// in the gate's label counts). A kVoid map class (no labels) is not valid.
bool SelectedBySemantics(const ResectionFeature& feature, const ResectionCandidate& candidate,
                         const ClassMask& valid);

/// Outcome of one PnP solve.
enum class ResectionStatus : std::uint8_t {
  kSolved,          // pose from >= min_inliers inliers
  kTooFewMatches,   // fewer than min_matches usable matches
  kRansacFailed,    // solvePnPRansac found no model, or the result is not finite
  kTooFewInliers,   // a model, but fewer than min_inliers inliers
};
std::span<const EnumName<ResectionStatus>> EnumNames(ResectionStatus);

/// Result of SolveResection (a status, never an exception for a failed solve).
struct ResectionResult {
  ResectionStatus status = ResectionStatus::kTooFewMatches;
  std::string message;
  int num_matches = 0;   // matches given to RANSAC (after undistortion) [-]
  int num_inliers = 0;   // inliers of the final pose [-]
  Rigid3d world_from_cam;  // valid when status == kSolved
  double rms_reprojection_px = 0.0;  // over the inliers, undistorted [px]

  bool solved() const { return status == ResectionStatus::kSolved; }
};

/// Solves world_from_cam from the given matches: pixels are undistorted with
/// camera.Unproject (matches whose pixel does not undistort are dropped), then
/// cv::solvePnPRansac (EPnP minimal solver on 5 points, ransac_iterations, ransac_threshold_px
/// in the undistorted image, ransac_confidence; cv::theRNG() reseeded with ransac_seed) and a
/// Levenberg-Marquardt refinement on the inliers (cv::solvePnPRefineLM), after which the
/// inliers are re-counted at the threshold. Out-of-range indices in `matches` are an
/// InternalError.
ResectionResult SolveResection(const std::vector<ResectionFeature>& features,
                               const std::vector<ResectionCandidate>& candidates,
                               const std::vector<DescriptorMatch>& matches,
                               const PinholeRadtan& camera, const ResectionOptions& options);

/// Both variants of one test frame.
struct FrameResection {
  std::vector<DescriptorMatch> matches;   // all matches (without selection)
  int num_selected_matches = 0;           // matches kept by semantic selection [-]
  ResectionResult without_selection;
  ResectionResult with_selection;
};

/// MatchDescriptors once, then SolveResection on all matches and on the matches kept by
/// SelectedBySemantics.
FrameResection ResectFrame(const std::vector<ResectionFeature>& features,
                           const std::vector<ResectionCandidate>& candidates,
                           const PinholeRadtan& camera, const ClassMask& valid,
                           const ResectionOptions& options);

/// ORB features of an image (the thin image wrapper): the extractor's features with the
/// predicted label at the nearest pixel of `labels` (label image: 0..11, other values Void);
/// `labels` may be null (every label kVoid) or must have the image's size (InternalError).
std::vector<ResectionFeature> ExtractResectionFeatures(const OrbExtractor& extractor,
                                                       const Image8& image, const Image8* labels);

/// The map keyframe for a test camera pose: among keyframes whose centre is within
/// max_keyframe_distance_m of the camera centre and whose optical axis (camera +z) is
/// within max_view_angle_deg of the camera's, the nearest one (ties: the lower index).
/// Index into `keyframes`, or nullopt when none qualifies.
std::optional<std::size_t> NearestKeyframe(const std::vector<MapKeyframe>& keyframes,
                                           const Rigid3d& world_from_cam,
                                           const ResectionOptions& options);

/// 3D error of a solved pose: |estimated camera centre - true camera centre| [m].
double ResectionError(const Rigid3d& estimated_world_from_cam, const Rigid3d& true_world_from_cam);

/// Figures of one variant over the frames of a drive (the paper's Table I row is
/// error_m.mean / error_m.std).
struct ResectionSummary {
  int tried = 0;   // frames with a keyframe nearby [-]
  int solved = 0;  // [-]
  int failed = 0;  // tried - solved [-]
  std::array<int, 4> failures_by_status{};  // indexed by ResectionStatus (kSolved stays 0)
  ErrorStats error_m;            // over solved frames [m]
  double mean_inliers = 0.0;     // over solved frames [-]
  double mean_matches = 0.0;     // over tried frames [-]
};

/// Summary of one variant from its per-frame results and true poses (equal sizes, in frame
/// order; InternalError otherwise). Only solved frames enter the error statistics.
ResectionSummary SummarizeResection(const std::vector<ResectionResult>& results,
                                    const std::vector<Rigid3d>& true_world_from_cam);

}  // namespace semnav::eval
