#pragma once
// Sliding-window visual-inertial smoother over keyframe states (pose, velocity, gyro and
// accel biases) with Ceres: preintegrated IMU factors between consecutive keyframes,
// reprojection factors of world-frame 3D landmarks (robust loss), optional GPS antenna
// position factors and wheel-odometer velocity factors (wheel_speed_factor.h), observations
// of pre-mapped landmarks on the pose only (GPS-denied navigation, map_landmark_factor.h:
// robust loss, chi-square outlier removal), and a linearized prior from marginalizing the
// oldest keyframe: its prior, IMU, GPS, wheel and map-landmark factors and the information
// its observations add to landmarks that stay in the window (docs/preintegration.md s7). This is the estimation back end of the paper's factor graph
// (Murali, Chiu et al. ICRA 2017, s III-B): the semantic gate decides upstream which
// landmarks' observations are passed in.
//
// Inputs are plain values: keyframe times, nav/core ImuSample, per-keyframe landmark pixel
// observations with the PinholeRadtan camera and body_from_cam extrinsics, GPS antenna
// positions in world ENU, wheel-odometer speeds. It never throws on data faults: IMU gaps are propagated across and
// flagged, duplicated or backwards IMU stamps are dropped and counted, keyframes without
// usable landmarks are IMU-only steps; all are reported in SmootherStepSummary.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>

#include "nav/core/camera.h"
#include "nav/core/geometry.h"
#include "nav/core/measurements.h"
#include "nav/estimation/imu_preintegration.h"
#include "nav/estimation/manifolds.h"
#include "nav/estimation/nav_state.h"
#include "nav/estimation/prior_factor.h"
#include "nav/estimation/smoother_options.h"

namespace semnav {

/// The camera as the estimator sees it: intrinsics/distortion and body_from_cam extrinsics.
struct CameraRig {
  PinholeRadtan camera;
  Rigid3d body_from_cam;
};

/// One observation of a landmark in a keyframe image: distorted pixel coordinates [px].
/// `usable` is the semantic gate's condition variable c for the landmark as of this keyframe:
/// the landmark's flag is the one of its newest observation; a landmark whose flag is false
/// is kept out of triangulation, optimization and outlier removal (its observations are
/// stored, so it enters the window with all of them when the gate accepts it later).
struct LandmarkObservation {
  LandmarkId id;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  bool usable = true;
};

/// A GPS antenna position in world ENU [m] with its covariance [m^2] at time t_ns; the lever
/// arm is SmootherOptions::gps_lever_arm_in_body_m.
struct GpsPositionMeasurement {
  std::int64_t t_ns = 0;
  Eigen::Vector3d antenna_in_world_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_m2 = Eigen::Matrix3d::Identity();
};

/// An observation of a pre-mapped landmark (GPS-denied navigation, map_landmark_factor.h):
/// the matched distorted pixel [px] and the landmark's map position in world ENU [m] with its
/// 3x3 covariance [m^2] (zero = exact). The landmark is not a state; the factor acts on the
/// keyframe pose only. `map_id` is the map's landmark id (reporting only).
struct MapLandmarkObservation {
  std::int64_t map_id = -1;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector3d landmark_in_world_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d landmark_cov_m2 = Eigen::Matrix3d::Zero();
};

/// A map-landmark observation the smoother removed: the keyframe's stamp and the map id.
struct MapObservationRef {
  std::int64_t t_ns = 0;
  std::int64_t map_id = -1;
  bool operator==(const MapObservationRef&) const = default;
  auto operator<=>(const MapObservationRef&) const = default;
};

/// Everything that arrives with one keyframe: its time, the IMU samples since the previous
/// keyframe (up to and including t_ns; older or repeated stamps are dropped and counted), its
/// landmark observations, GPS fixes taken within gps_max_time_offset_s of t_ns, and
/// observations of map landmarks. A map observation whose whitened squared residual exceeds
/// map_outlier_chi2 after a solve is removed (2 degrees of freedom; 13.82 = 99.9 %).
struct KeyframeInput {
  std::int64_t t_ns = 0;
  std::vector<ImuSample> imu;
  std::vector<LandmarkObservation> observations;
  std::vector<GpsPositionMeasurement> gps;
  std::vector<MapLandmarkObservation> map_observations;
  double map_outlier_chi2 = 13.82;  // [-], > 0
  // The wheel odometer's forward speed at t_ns [m/s] (wheel_speed_factor.h WheelSpeedAt);
  // used when options.wheel_speed.enabled, dropped and counted when not finite.
  std::optional<double> wheel_speed_m_s;
};

enum class SmootherStatus {
  kOk,                // optimized with visual landmarks
  kImuOnly,           // the new keyframe has no usable landmark: IMU (GPS, prior) only
  kNoConvergence,     // iteration cap reached; the estimate is used
  kSolverFailed,      // Ceres returned an unusable solution; states kept at the prediction
  kNotInitialized,    // AddKeyframe before Initialize
  kRejectedKeyframe,  // keyframe time not after the previous keyframe, or no IMU data at all
};
std::string ToString(SmootherStatus status);

/// Result of one AddKeyframe call (Ceres Solver::Summary in spirit).
struct SmootherStepSummary {
  SmootherStatus status = SmootherStatus::kOk;
  std::string message;
  std::int64_t t_ns = 0;
  int iterations = 0;
  double initial_cost = 0.0;  // Ceres cost 0.5 |r|^2 (whitened), before and after
  double final_cost = 0.0;
  double latency_s = 0.0;     // wall time of the whole AddKeyframe call [s]
  double solve_time_s = 0.0;  // Ceres time [s]
  int window_size = 0;        // keyframes in the window after this step
  int num_landmarks_used = 0;     // landmarks in this step's optimization (whole window)
  int num_observations_used = 0;
  int num_new_landmarks = 0;       // triangulated in this step
  int num_rejected_observations = 0;  // outliers removed after the solve
  int num_dropped_observations = 0;   // could not be undistorted or duplicate ids
  int num_imu_samples_used = 0;
  int num_imu_dropped = 0;    // duplicated or backwards stamps in this input
  bool imu_gap = false;       // a sample was held longer than max_imu_gap_s
  double max_imu_hold_s = 0.0;
  int num_gps_used = 0;       // GPS factors in this step's optimization (whole window)
  int num_gps_dropped = 0;    // too far from the keyframe time or bad covariance
  int num_map_observations_used = 0;      // map-landmark factors in this step (whole window)
  int num_map_observations_new = 0;       // of the new keyframe's input, accepted [-]
  int num_map_observations_dropped = 0;   // could not be undistorted, bad values [-]
  // Removed by the chi-square check after the solve (any keyframe of the window), in window
  // and input order.
  std::vector<MapObservationRef> rejected_map_observations;
  int num_map_observations_marginalized = 0;  // folded into the prior with the oldest keyframe
  int num_wheel_used = 0;     // wheel-speed factors in this step's optimization (whole window)
  int num_wheel_dropped = 0;  // of the new keyframe's input: not finite, or wheel speed disabled
  bool marginalized = false;  // the oldest keyframe left the window in this step
};

/// A landmark estimate in world [m].
struct LandmarkEstimate {
  LandmarkId id;
  Eigen::Vector3d p_in_world_m = Eigen::Vector3d::Zero();
  int num_observations_in_window = 0;
};

class SlidingWindowSmoother {
 public:
  /// Gravity in world ENU [m/s^2] comes from the caller (GeographicLib NormalGravity at the
  /// geo-reference); options must have passed Validate().
  SlidingWindowSmoother(const SmootherOptions& options, const CameraRig& rig,
                        const Eigen::Vector3d& gravity_in_world_m_s2);
  ~SlidingWindowSmoother();
  SlidingWindowSmoother(const SlidingWindowSmoother&) = delete;
  SlidingWindowSmoother& operator=(const SlidingWindowSmoother&) = delete;

  /// (Re)starts the window with one keyframe at `initial` and a prior on it with the
  /// configured initial_prior sigmas. Clears all landmarks and IMU data. `observations` are
  /// the landmark observations of that first keyframe (e.g. the camera frame taken at the
  /// initial time); ones that cannot be undistorted or repeat an id are dropped.
  void Initialize(const NavState& initial,
                  const std::vector<LandmarkObservation>& observations = {});

  /// Adds a keyframe: buffers the IMU, preintegrates from the previous keyframe, predicts the
  /// new state, triangulates new landmarks, optimizes, removes outliers and marginalizes the
  /// oldest keyframe if the window is full. Never throws on data faults (see file comment).
  SmootherStepSummary AddKeyframe(const KeyframeInput& input);

  bool initialized() const { return !keyframes_.empty(); }
  /// The newest keyframe's state; InternalError before Initialize.
  NavState LatestState() const;
  /// All keyframe states in the window, oldest first.
  std::vector<NavState> WindowStates() const;
  /// Triangulated landmarks currently in the window, by id.
  std::vector<LandmarkEstimate> Landmarks() const;
  /// Marginal covariance of the newest pose in its tangent space [dp world (m), dtheta body
  /// (rad)] from the last solve, when options.compute_latest_covariance is set and Ceres could
  /// compute it; nullopt otherwise.
  const std::optional<Eigen::Matrix<double, 6, 6>>& latest_pose_covariance() const {
    return latest_pose_covariance_;
  }
  /// Landmarks observed in the oldest keyframe when the next AddKeyframe will marginalize it
  /// (the window is full), in id order; empty otherwise. A caller whose gate decisions must
  /// not change after marginalization freezes these before the call.
  std::vector<LandmarkId> LandmarksToMarginalize() const;
  /// Keyframes in the window.
  int window_size() const { return static_cast<int>(keyframes_.size()); }
  /// Total IMU samples dropped (duplicated/backwards stamps) since Initialize.
  int total_imu_dropped() const { return total_imu_dropped_; }

 private:
  struct Keyframe;
  struct Landmark {
    Eigen::Vector3d p_in_world = Eigen::Vector3d::Zero();
    bool triangulated = false;
    bool usable = true;  // the gate's c, from the newest observation
  };
  struct ImuSegment {
    Eigen::Vector3d gyro, accel;
    double dt_s;
  };

  bool BufferImu(const std::vector<ImuSample>& samples, SmootherStepSummary& summary);
  std::vector<ImuSegment> TakeSegments(std::int64_t t0_ns, std::int64_t t1_ns,
                                       SmootherStepSummary& summary);
  int AddObservations(const std::vector<LandmarkObservation>& observations, Keyframe& kf);
  int AddMapObservations(const KeyframeInput& input, Keyframe& kf);
  std::vector<MapObservationRef> RemoveMapOutliers();
  PreintegratedImu Integrate(const std::vector<ImuSegment>& segments, const Eigen::Vector3d& bg,
                             const Eigen::Vector3d& ba) const;
  void RepropagateIfNeeded();
  int TriangulateNewLandmarks();
  void Solve(SmootherStepSummary& summary);
  int RemoveOutliers();
  void MarginalizeOldest();
  void EraseUnobservedLandmarks();
  Rigid3d WorldFromCam(const Keyframe& kf) const;

  SmootherOptions options_;
  CameraRig rig_;
  Eigen::Vector3d gravity_;
  PoseManifold pose_manifold_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::deque<std::unique_ptr<Keyframe>> keyframes_;
  std::map<LandmarkId, Landmark> landmarks_;
  std::unique_ptr<LinearizedPrior> prior_;  // on prior_blocks_
  // Parameter blocks of prior_, in its block order: the oldest keyframe's pose, v, bg, ba,
  // then the poses of keyframes that shared landmarks with marginalized keyframes.
  std::vector<double*> prior_blocks_;
  std::vector<ImuSample> imu_buffer_;       // accepted samples, increasing stamps
  std::optional<std::int64_t> last_imu_t_ns_;
  int total_imu_dropped_ = 0;
  std::optional<Eigen::Matrix<double, 6, 6>> latest_pose_covariance_;
};

}  // namespace semnav
