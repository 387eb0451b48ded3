#pragma once
// The simulated wheel odometer (a car's CAN wheel-speed signal): the signed forward speed of
// the body origin along body x, with a per-vehicle scale-factor error, white noise and an
// optional quantisation. It makes the metric scale and the accelerometer bias observable to a
// monocular VIO at near-constant speed (Wu, Guo, Roumeliotis, "VINS on Wheels", ICRA 2017).
//
// Truth (body: x forward, y left, z up; origin on the road plus body_height_m):
//   s_true(t) = e_x . (R_wb(t)^T v_world(t))                               [m/s]
// from sim::Trajectory::Evaluate (world_from_body.rotation, v_world_m_s). The trajectory's
// heading and pitch follow the path tangent, so the body-frame velocity is along x up to the
// suspension vibration (pitch and heave add a few cm/s along body z; lateral is ~0).
// Measurement of sample k at t_k = k / rate_hz:
//   s_k = Q((1 + e) s_true(t_k) + n_k),   n_k ~ N(0, noise_sigma_m_s^2) white,
//   e ~ N(0, scale_factor_sigma^2) drawn once per seed (tyre radius / calibration error),
//   Q(x) = resolution_m_s * round(x / resolution_m_s) (ties away from zero); Q = identity
//   for resolution_m_s = 0.
// The noise is given per sample (a CAN speed signal is a filtered reading, not a rate
// sensor's density), so it does not scale with rate_hz.
// Randomness: keyed streams (nav/core/random.h) "wheel/scale_factor" (index 0) and
// "wheel/noise" (index k), so any sample is a pure function of (seed, options, trajectory, k).

#include <cstdint>
#include <vector>

#include "nav/core/config.h"
#include "nav/core/measurements.h"
#include "sim/trajectory/trajectory.h"

namespace semnav::sim {

/// The `wheel:` node of a drive config: the odometer's nominal model (what a consumer would
/// configure its estimator with) and the seed of its errors.
struct WheelOdometerOptions {
  bool enabled = true;                // false: no wheel0 folder in the drive
  double rate_hz = 50.0;              // [Hz] samples at t_k = k / rate_hz, in (0, 1000]
  double noise_sigma_m_s = 0.02;      // [m/s] white noise std per sample
  double scale_factor_sigma = 0.002;  // [-] std of the scale-factor error drawn per seed
  double resolution_m_s = 0.0;        // [m/s] quantisation step; 0: none
  std::uint64_t seed = 1;             // keys the odometer's random streams

  template <typename Io>
  void Map(Io& io) {
    io("enabled", enabled);
    io("rate_hz", rate_hz, Bounds{0.0, 1000.0, true, false});
    io("noise_sigma_m_s", noise_sigma_m_s, Bounds::NonNegative());
    io("scale_factor_sigma", scale_factor_sigma, Bounds::Closed(0.0, 0.1));
    io("resolution_m_s", resolution_m_s, Bounds::NonNegative());
    io("seed", seed);
  }
  /// Throws InputError naming the field for values outside the Map bounds (for options
  /// built in code rather than read from YAML).
  void Validate() const;
};

/// A wheel odometer riding on a trajectory (see the file comment). Keeps a pointer: the
/// trajectory must outlive it.
class WheelOdometerSimulator {
 public:
  /// Throws InputError from WheelOdometerOptions::Validate.
  WheelOdometerSimulator(const Trajectory& trajectory, const WheelOdometerOptions& options);

  /// Time of sample k [ns]: llround(k * 1e9 / rate_hz).
  std::int64_t SampleTimeNs(std::int64_t k) const;
  /// True forward speed of the body origin at t, e_x . (R_wb^T v_world) [m/s].
  double TrueSpeed(std::int64_t t_ns) const;
  /// Measured samples first .. first + count - 1, in time order (first, count >= 0;
  /// SEMNAV_CHECK otherwise). Samples are produced whether or not `enabled` is set.
  std::vector<WheelSpeedSample> Samples(std::int64_t first, std::int64_t count) const;
  /// Every sample with t_k <= t_end_ns (none for t_end_ns < 0).
  std::vector<WheelSpeedSample> SamplesUntil(std::int64_t t_end_ns) const;
  /// The drawn scale-factor error e [-] (hidden truth, for diagnostics).
  double scale_factor_error() const { return scale_factor_error_; }
  const WheelOdometerOptions& options() const { return options_; }

 private:
  const Trajectory* trajectory_;
  WheelOdometerOptions options_;
  double scale_factor_error_ = 0.0;
};

}  // namespace semnav::sim
