// Closed-loop tests of the sliding-window smoother on a synthetic drive built here: a smooth
// analytic trajectory (a circle at car-like speed with speed, height and roll variations), a
// 100 Hz IMU with white noise and constant biases, 10 Hz keyframes observing a few hundred
// random landmarks with 0.5 px pixel noise.

#include "nav/estimation/smoother.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include <catch2/catch.hpp>

#include "nav/core/random.h"
#include "nav/core/time.h"
#include "nav/estimation/imu_preintegration.h"

namespace semnav {
namespace {

constexpr double kRadius = 40.0;      // [m]
constexpr double kOmega0 = 0.25;      // mean angular rate around the circle [rad/s] (10 m/s)
const Eigen::Vector3d kGravity(0.0, 0.0, -9.8035);  // not 9.81: the caller's value is used

struct TruthSample {
  Rigid3d world_from_body;
  Eigen::Vector3d v, a;  // world [m/s], [m/s^2]
  Eigen::Vector3d w_body;  // [rad/s]
};

TruthSample Truth(double t) {
  const double A = 0.2, w1 = 0.5;
  const double th = kOmega0 * t + A * std::sin(w1 * t);
  const double thd = kOmega0 + A * w1 * std::cos(w1 * t);
  const double thdd = -A * w1 * w1 * std::sin(w1 * t);
  const Eigen::Vector3d radial(std::cos(th), std::sin(th), 0.0);
  const Eigen::Vector3d tangent(-std::sin(th), std::cos(th), 0.0);
  TruthSample s;
  const double z = 1.5 + 0.3 * std::sin(0.7 * t);
  s.world_from_body.translation = kRadius * radial + Eigen::Vector3d(0, 0, z);
  s.v = kRadius * thd * tangent + Eigen::Vector3d(0, 0, 0.21 * std::cos(0.7 * t));
  s.a = kRadius * thdd * tangent - kRadius * thd * thd * radial +
        Eigen::Vector3d(0, 0, -0.147 * std::sin(0.7 * t));
  const double roll = 0.03 * std::sin(1.1 * t), roll_d = 0.033 * std::cos(1.1 * t);
  const Eigen::Quaterniond Rz(Eigen::AngleAxisd(th + M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond Rx(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  s.world_from_body.rotation = Rz * Rx;
  s.w_body = Rx.conjugate() * Eigen::Vector3d(0, 0, thd) + Eigen::Vector3d(roll_d, 0, 0);
  return s;
}

NavState TruthState(double t) {
  const TruthSample s = Truth(t);
  NavState n;
  n.t_ns = NsFromSeconds(t);
  n.world_from_body = s.world_from_body;
  n.v_in_world_m_s = s.v;
  return n;
}

struct Drive {
  CameraRig rig;
  ImuNoiseOptions imu_noise;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d(1.5e-3, -1.0e-3, 2.0e-3);  // [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d(0.06, -0.04, 0.05);      // [m/s^2]
  std::vector<Eigen::Vector3d> landmarks;
  std::vector<KeyframeInput> keyframes;
  std::vector<NavState> truth;  // at the keyframes
};

constexpr double kImuRateHz = 100.0;
constexpr double kKeyframeRateHz = 10.0;
constexpr double kPixelSigma = 0.5;

// Biases default to fixed values; NEES runs draw them from the prior instead.
struct Biases {
  Eigen::Vector3d gyro, accel;
};

Drive MakeDrive(double duration_s, std::uint64_t seed, bool with_vision, double noise_scale = 1.0,
                const std::optional<Biases>& biases = std::nullopt) {
  Drive d;
  if (biases) {
    d.gyro_bias = biases->gyro;
    d.accel_bias = biases->accel;
  }
  d.rig.camera = PinholeRadtan::FromHorizontalFov(640, 480, 70.0);
  Eigen::Matrix3d R_bc;  // cam z = body x, cam x = -body y, cam y = -body z
  R_bc << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  d.rig.body_from_cam = Rigid3d(Eigen::Quaterniond(R_bc), Eigen::Vector3d(1.0, 0.0, 0.3));
  d.imu_noise.gyroscope_noise_density = 2e-4;
  d.imu_noise.accelerometer_noise_density = 2e-3;
  d.imu_noise.gyroscope_random_walk = 2e-5;
  d.imu_noise.accelerometer_random_walk = 2e-4;
  const RandomStream root(seed, "test/smoother/drive");
  const RandomStream lm_stream = root.Child("landmarks"), gyro = root.Child("gyro"),
                     accel = root.Child("accel"), pixel = root.Child("pixel");
  for (int i = 0; i < 400; ++i) {
    RandomSequence r = lm_stream.At(i);
    const double side = r.Uniform() < 0.5 ? -1.0 : 1.0;
    const double radius = kRadius + side * r.Uniform(8.0, 25.0);
    const double angle = r.Uniform(0.0, 2 * M_PI);
    d.landmarks.emplace_back(radius * std::cos(angle), radius * std::sin(angle), r.Uniform(0.0, 8.0));
  }
  const std::int64_t imu_period = PeriodNs(kImuRateHz);
  const std::int64_t kf_period = PeriodNs(kKeyframeRateHz);
  const int num_kf = static_cast<int>(std::lround(duration_s * kKeyframeRateHz));
  std::int64_t imu_t = 0;
  std::uint64_t imu_index = 0;
  d.truth.push_back(TruthState(0.0));
  for (int k = 1; k <= num_kf; ++k) {
    KeyframeInput in;
    in.t_ns = k * kf_period;
    // Samples up to and including the keyframe stamp. Each holds until the next, so its
    // value is the exact average the zero-order-hold model assumes: the gyro the rotation
    // increment Log(R_k^T R_k+1) / dt, the accelerometer R_k^T ((v_k+1 - v_k) / dt - g).
    while (imu_t <= in.t_ns) {
      const double dt = 1.0 / kImuRateHz;
      const TruthSample s0 = Truth(SecondsFromNs(imu_t));
      const TruthSample s1 = Truth(SecondsFromNs(imu_t) + dt);
      const Eigen::Quaterniond& R0 = s0.world_from_body.rotation;
      RandomSequence rg = gyro.At(imu_index), ra = accel.At(imu_index);
      ImuSample m;
      m.t_ns = imu_t;
      const double sg = noise_scale * d.imu_noise.gyroscope_noise_density * std::sqrt(kImuRateHz);
      const double sa = noise_scale * d.imu_noise.accelerometer_noise_density * std::sqrt(kImuRateHz);
      m.gyro_rad_s = LogSO3(R0.conjugate() * s1.world_from_body.rotation) / dt + d.gyro_bias +
                     sg * Eigen::Vector3d(rg.Normal(), rg.Normal(), rg.Normal());
      m.accel_m_s2 = R0.conjugate() * ((s1.v - s0.v) / dt - kGravity) + d.accel_bias +
                     sa * Eigen::Vector3d(ra.Normal(), ra.Normal(), ra.Normal());
      in.imu.push_back(m);
      imu_t += imu_period;
      ++imu_index;
    }
    const NavState truth = TruthState(SecondsFromNs(in.t_ns));
    d.truth.push_back(truth);
    if (with_vision) {
      const Rigid3d cam_from_world = (truth.world_from_body * d.rig.body_from_cam).Inverse();
      for (std::size_t i = 0; i < d.landmarks.size(); ++i) {
        const Eigen::Vector3d p = cam_from_world * d.landmarks[i];
        if (p.z() > 60.0) continue;
        const std::optional<Eigen::Vector2d> px = d.rig.camera.Project(p);
        if (!px) continue;
        RandomSequence r = pixel.At(static_cast<std::uint64_t>(k), i);
        in.observations.push_back({LandmarkId{i}, *px + noise_scale * kPixelSigma * Eigen::Vector2d(r.Normal(), r.Normal())});
      }
    }
    d.keyframes.push_back(std::move(in));
  }
  return d;
}

NavState PerturbedInitial(const Drive& d) {
  NavState s = d.truth.front();
  s.world_from_body.rotation = s.world_from_body.rotation * ExpSO3(Eigen::Vector3d(0.004, -0.003, 0.005));
  s.v_in_world_m_s += Eigen::Vector3d(0.05, -0.04, 0.02);
  return s;
}

SmootherOptions BaseOptions(const Drive& d) {
  SmootherOptions o;
  o.imu = d.imu_noise;
  o.pixel_sigma_px = kPixelSigma;
  o.initial_prior.position_sigma_m = 0.01;
  o.initial_prior.rotation_sigma_rad = 0.01;
  o.initial_prior.velocity_sigma_m_s = 0.1;
  o.initial_prior.gyro_bias_sigma_rad_s = 0.005;
  o.initial_prior.accel_bias_sigma_m_s2 = 0.1;
  return o;
}

struct RunResult {
  double final_error_m = 0.0;
  double ate_m = 0.0;   // RMS position error of the causal estimates at every keyframe
  double path_m = 0.0;
  std::vector<double> latencies_s;
  std::vector<SmootherStepSummary> steps;
  NavState final_estimate;
};

RunResult Run(const Drive& d, const SmootherOptions& options) {
  SlidingWindowSmoother smoother(options, d.rig, kGravity);
  smoother.Initialize(PerturbedInitial(d));
  RunResult out;
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < d.keyframes.size(); ++k) {
    const SmootherStepSummary s = smoother.AddKeyframe(d.keyframes[k]);
    out.steps.push_back(s);
    out.latencies_s.push_back(s.latency_s);
    const NavState est = smoother.LatestState();
    const double e = (est.world_from_body.translation - d.truth[k + 1].world_from_body.translation).norm();
    sum_sq += e * e;
    out.final_error_m = e;
    out.path_m += (d.truth[k + 1].world_from_body.translation - d.truth[k].world_from_body.translation).norm();
    out.final_estimate = est;
  }
  out.ate_m = std::sqrt(sum_sq / static_cast<double>(d.keyframes.size()));
  return out;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Named tolerances of the closed-loop run (20 s, ~200 m).
constexpr double kDurationS = 20.0;
// Vision must bound the drift: final error and ATE at most this fraction of IMU-only's.
constexpr double kVisionGainFraction = 0.2;
// And absolutely: ATE below this fraction of the distance travelled (forward-looking
// monocular VIO at 10 m/s with 8-60 m landmark depths).
constexpr double kMaxAteFractionOfPath = 0.01;
// Schur marginalization must keep information that the naive alternative (drop the oldest
// keyframe and hold the next one fixed) throws away: ATE at most this fraction of it.
constexpr double kMarginalizationGainFraction = 0.5;

TEST_CASE("SlidingWindowSmoother: vision bounds the drift of IMU-only integration",
          "[smoother][closed_loop]") {
  const Drive vio = MakeDrive(kDurationS, 1, true);
  const Drive imu_only = MakeDrive(kDurationS, 1, false);

  SmootherOptions options = BaseOptions(vio);
  options.window_size = 10;
  const RunResult small_window = Run(vio, options);
  options.window_size = 16;
  const RunResult large_window = Run(vio, options);
  options.window_size = 10;
  options.marginalization = MarginalizationMode::kFixOldest;
  const RunResult fixed_oldest = Run(vio, options);
  const RunResult inertial = Run(imu_only, BaseOptions(imu_only));

  std::printf(
      "closed loop %.0f s, %.0f m: final/ATE [m] imu-only %.3f/%.3f, vio w10 schur %.3f/%.3f, "
      "w16 schur %.3f/%.3f, w10 fix-oldest %.3f/%.3f; latency w10 median %.2f ms p90 %.2f ms, "
      "w16 median %.2f ms p90 %.2f ms\n",
      kDurationS, small_window.path_m, inertial.final_error_m, inertial.ate_m,
      small_window.final_error_m, small_window.ate_m, large_window.final_error_m, large_window.ate_m,
      fixed_oldest.final_error_m, fixed_oldest.ate_m, 1e3 * Percentile(small_window.latencies_s, 0.5),
      1e3 * Percentile(small_window.latencies_s, 0.9), 1e3 * Percentile(large_window.latencies_s, 0.5),
      1e3 * Percentile(large_window.latencies_s, 0.9));

  for (const SmootherStepSummary& s : inertial.steps) CHECK(s.status == SmootherStatus::kImuOnly);
  int vision_steps = 0;
  for (const SmootherStepSummary& s : small_window.steps) {
    vision_steps += s.status == SmootherStatus::kOk || s.status == SmootherStatus::kNoConvergence;
    CHECK(s.status != SmootherStatus::kSolverFailed);
  }
  // Only the first keyframe has no triangulated landmark yet.
  CHECK(vision_steps >= static_cast<int>(small_window.steps.size()) - 1);
  CHECK(small_window.final_error_m < kVisionGainFraction * inertial.final_error_m);
  CHECK(small_window.ate_m < kVisionGainFraction * inertial.ate_m);
  CHECK(small_window.ate_m < kMaxAteFractionOfPath * small_window.path_m);
  CHECK(large_window.ate_m < kMaxAteFractionOfPath * large_window.path_m);
  CHECK(small_window.ate_m < kMarginalizationGainFraction * fixed_oldest.ate_m);
  // A larger window (fewer marginalization steps) is not worse.
  CHECK(large_window.ate_m <= small_window.ate_m);
}

// GPS antenna fixes with a lever arm pull IMU-only integration back to the fixes.
constexpr double kGpsSigmaM = 0.3;
constexpr double kGpsErrorBoundM = 3.0 * kGpsSigmaM;

TEST_CASE("SlidingWindowSmoother: GPS position factors with lever arm bound the drift",
          "[smoother][gps]") {
  Drive d = MakeDrive(10.0, 2, false);
  const Eigen::Vector3d lever(0.5, -0.2, 1.3);
  const RandomStream gps_stream(2, "test/smoother/gps");
  for (std::size_t k = 0; k < d.keyframes.size(); ++k) {
    RandomSequence r = gps_stream.At(k);
    GpsPositionMeasurement g;
    g.t_ns = d.keyframes[k].t_ns;
    g.antenna_in_world_m = d.truth[k + 1].world_from_body * lever +
                           kGpsSigmaM * Eigen::Vector3d(r.Normal(), r.Normal(), r.Normal());
    g.cov_m2 = kGpsSigmaM * kGpsSigmaM * Eigen::Matrix3d::Identity();
    d.keyframes[k].gps.push_back(g);
  }
  // One fix far from its keyframe time and one with a broken covariance: dropped, counted.
  GpsPositionMeasurement late = d.keyframes[5].gps.front();
  late.t_ns += 50'000'000;
  d.keyframes[5].gps.push_back(late);
  GpsPositionMeasurement broken = d.keyframes[6].gps.front();
  broken.cov_m2 = -Eigen::Matrix3d::Identity();
  d.keyframes[6].gps.push_back(broken);

  SmootherOptions options = BaseOptions(d);
  options.gps_lever_arm_in_body_m = lever;
  const RunResult with_gps = Run(d, options);
  options.gps_lever_arm_in_body_m.setZero();  // ignoring the lever arm is measurably worse
  const RunResult no_lever = Run(d, options);
  SmootherOptions plain = BaseOptions(d);
  Drive no_gps = d;
  for (auto& kf : no_gps.keyframes) kf.gps.clear();
  const RunResult inertial = Run(no_gps, plain);
  std::printf("gps 10 s: final/ATE [m] imu-only %.3f/%.3f, imu+gps %.3f/%.3f, without lever arm %.3f/%.3f\n",
              inertial.final_error_m, inertial.ate_m, with_gps.final_error_m, with_gps.ate_m,
              no_lever.final_error_m, no_lever.ate_m);
  CHECK(with_gps.steps[5].num_gps_dropped == 1);
  CHECK(with_gps.steps[6].num_gps_dropped == 1);
  CHECK(with_gps.final_error_m < kGpsErrorBoundM);
  CHECK(with_gps.ate_m < kGpsErrorBoundM);
  CHECK(with_gps.ate_m < no_lever.ate_m);
  CHECK(with_gps.ate_m < 0.2 * inertial.ate_m);
}

// A wheel odometer (forward speed, 0.02 m/s noise) with the non-holonomic constraint makes
// IMU-only integration's velocity, and with it the scale of the path, observable. The
// synthetic drive's 0.21 m/s vertical velocity amplitude needs a vertical sigma above it.
constexpr double kWheelSigmaMS = 0.02;
// Velocity error of IMU + wheel at most this fraction of IMU-only's.
constexpr double kWheelVelocityGainFraction = 0.2;
// Position: without vision the heading is not observable, so the initial yaw error (0.005 rad
// in PerturbedInitial) alone gives ~0.5 m over the ~100 m; the ATE must still halve.
constexpr double kWheelAteGainFraction = 0.5;

TEST_CASE("SlidingWindowSmoother: wheel speed and the non-holonomic constraint bound drift",
          "[smoother][wheel]") {
  Drive d = MakeDrive(10.0, 3, false);
  const RandomStream wheel_stream(3, "test/smoother/wheel");
  for (std::size_t k = 0; k < d.keyframes.size(); ++k) {
    const NavState& truth = d.truth[k + 1];
    const Eigen::Vector3d v_body = truth.world_from_body.rotation.conjugate() * truth.v_in_world_m_s;
    d.keyframes[k].wheel_speed_m_s = v_body.x() + kWheelSigmaMS * wheel_stream.At(k).Normal();
  }
  d.keyframes[4].wheel_speed_m_s = std::nan("");  // a broken reading: dropped, counted
  SmootherOptions options = BaseOptions(d);
  options.wheel_speed.enabled = true;
  options.wheel_speed.forward_sigma_m_s = kWheelSigmaMS;
  options.wheel_speed.lateral_sigma_m_s = 0.05;
  options.wheel_speed.vertical_sigma_m_s = 0.3;
  const RunResult with_wheel = Run(d, options);
  const RunResult disabled = Run(d, BaseOptions(d));  // the readings are ignored and counted
  const auto velocity_error = [&](const RunResult& r) {
    return (r.final_estimate.v_in_world_m_s - d.truth.back().v_in_world_m_s).norm();
  };
  std::printf("wheel 10 s: final/ATE [m], final velocity error [m/s]: imu-only %.3f/%.3f/%.3f, "
              "imu+wheel %.3f/%.3f/%.3f\n",
              disabled.final_error_m, disabled.ate_m, velocity_error(disabled),
              with_wheel.final_error_m, with_wheel.ate_m, velocity_error(with_wheel));
  CHECK(with_wheel.steps[4].num_wheel_dropped == 1);
  CHECK(with_wheel.steps[3].num_wheel_dropped == 0);
  // The solve runs before the oldest of window_size + 1 keyframes is marginalized.
  CHECK(with_wheel.steps.back().num_wheel_used == options.window_size + 1);
  CHECK(disabled.steps[3].num_wheel_dropped == 1);
  CHECK(disabled.steps.back().num_wheel_used == 0);
  CHECK(with_wheel.ate_m < kWheelAteGainFraction * disabled.ate_m);
  CHECK(velocity_error(with_wheel) < kWheelVelocityGainFraction * velocity_error(disabled));
}

TEST_CASE("SlidingWindowSmoother: data faults are statuses and counters, never crashes",
          "[smoother][faults]") {
  Drive d = MakeDrive(4.0, 3, true);
  SlidingWindowSmoother smoother(BaseOptions(d), d.rig, kGravity);
  SECTION("before Initialize") {
    CHECK(smoother.AddKeyframe(d.keyframes[0]).status == SmootherStatus::kNotInitialized);
  }
  SECTION("duplicated and backwards IMU stamps, an IMU gap, a keyframe without landmarks") {
    // Keyframe 10: a duplicated sample and one from the past. Keyframe 20: its IMU samples
    // (0.1 s) are missing, so the last one of keyframe 19 is held across. Keyframe 25: no
    // observations.
    d.keyframes[10].imu.insert(d.keyframes[10].imu.begin() + 3, d.keyframes[10].imu[2]);
    ImuSample past = d.keyframes[9].imu.front();
    d.keyframes[10].imu.push_back(past);
    d.keyframes[20].imu.clear();
    d.keyframes[25].observations.clear();
    smoother.Initialize(PerturbedInitial(d));
    std::vector<SmootherStepSummary> steps;
    for (const KeyframeInput& in : d.keyframes) steps.push_back(smoother.AddKeyframe(in));
    CHECK(steps[10].num_imu_dropped == 2);
    CHECK(smoother.total_imu_dropped() == 2);
    CHECK_FALSE(steps[19].imu_gap);
    CHECK(steps[20].imu_gap);
    CHECK(steps[20].max_imu_hold_s > 0.099);  // the 0.1 s hold of the last sample before
    CHECK(steps[20].status != SmootherStatus::kSolverFailed);
    CHECK(steps[25].status == SmootherStatus::kImuOnly);
    CHECK(steps[26].status != SmootherStatus::kImuOnly);
    const double error = (smoother.LatestState().world_from_body.translation -
                          d.truth.back().world_from_body.translation).norm();
    const RunResult clean = Run(MakeDrive(4.0, 3, true), BaseOptions(d));
    std::printf("faults 4 s: final error %.3f m (clean run %.3f m)\n", error, clean.final_error_m);
    CHECK(error < 0.5);  // the faults do not derail a 4 s, 40 m run
  }
  SECTION("a keyframe that does not move forward in time is rejected") {
    smoother.Initialize(PerturbedInitial(d));
    CHECK(smoother.AddKeyframe(d.keyframes[0]).status != SmootherStatus::kRejectedKeyframe);
    KeyframeInput again = d.keyframes[0];
    again.imu.clear();
    CHECK(smoother.AddKeyframe(again).status == SmootherStatus::kRejectedKeyframe);
    CHECK(smoother.WindowStates().size() == 2);
  }
}

// NEES of the final 6-dof pose over independent short runs: the mean of a consistent
// estimator is 6 (with 6 runs the mean's own spread is about +-1.4). Relinearized sliding
// windows without FEJ tend to be overconfident (docs/preintegration.md s7), so the upper end
// of the band is wider; the test guards against grossly wrong covariances.
constexpr int kNeesRuns = 6;
constexpr double kNeesMeanLow = 6.0 / 3.0;
constexpr double kNeesMeanHigh = 6.0 * 4.0;

TEST_CASE("SlidingWindowSmoother: final pose NEES is within a consistency band",
          "[smoother][nees]") {
  double sum = 0.0;
  for (int run = 0; run < kNeesRuns; ++run) {
    // True biases and the initial-state error drawn from the estimator's prior, so the
    // errors have the distribution the covariance describes.
    const Drive nominal = MakeDrive(0.1, 0, false);
    const InitialPriorOptions p = BaseOptions(nominal).initial_prior;
    RandomSequence r = RandomStream(100, "test/smoother/nees").At(static_cast<std::uint64_t>(run));
    const auto draw = [&r](double sigma) {
      return Eigen::Vector3d(sigma * r.Normal(), sigma * r.Normal(), sigma * r.Normal());
    };
    const Biases biases{draw(p.gyro_bias_sigma_rad_s), draw(p.accel_bias_sigma_m_s2)};
    const Drive d = MakeDrive(3.0, 100 + static_cast<std::uint64_t>(run), true, 1.0, biases);
    NavState initial = d.truth.front();
    initial.world_from_body.translation += draw(p.position_sigma_m);
    initial.world_from_body.rotation = initial.world_from_body.rotation * ExpSO3(draw(p.rotation_sigma_rad));
    initial.v_in_world_m_s += draw(p.velocity_sigma_m_s);
    SmootherOptions options = BaseOptions(d);
    options.compute_latest_covariance = true;
    SlidingWindowSmoother smoother(options, d.rig, kGravity);
    smoother.Initialize(initial);
    for (const KeyframeInput& in : d.keyframes) smoother.AddKeyframe(in);
    REQUIRE(smoother.latest_pose_covariance().has_value());
    const NavState est = smoother.LatestState();
    const NavState& truth = d.truth.back();
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = truth.world_from_body.translation - est.world_from_body.translation;
    e.tail<3>() = LogSO3(est.world_from_body.rotation.conjugate() * truth.world_from_body.rotation);
    sum += e.dot(smoother.latest_pose_covariance()->ldlt().solve(e));
  }
  const double mean = sum / kNeesRuns;
  std::printf("final pose NEES over %d runs of 3 s: mean %.2f (consistent: 6)\n", kNeesRuns, mean);
  CHECK(mean > kNeesMeanLow);
  CHECK(mean < kNeesMeanHigh);
}

TEST_CASE("SlidingWindowSmoother: same inputs give bit-identical estimates",
          "[smoother][determinism]") {
  const Drive d = MakeDrive(2.0, 4, true);
  const RunResult a = Run(d, BaseOptions(d));
  const RunResult b = Run(d, BaseOptions(d));
  CHECK(a.final_estimate.world_from_body.translation == b.final_estimate.world_from_body.translation);
  CHECK(a.final_estimate.world_from_body.rotation.coeffs() == b.final_estimate.world_from_body.rotation.coeffs());
  CHECK(a.final_estimate.v_in_world_m_s == b.final_estimate.v_in_world_m_s);
}

}  // namespace
}  // namespace semnav
