#include "sim/sensors/wheel_odometer.h"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "nav/core/errors.h"
#include "nav/core/random.h"

namespace semnav::sim {
namespace {

void Require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw InputError(std::string("wheel.") + field + ": " + std::to_string(value) + " must be " +
                     rule);
  }
}

}  // namespace

void WheelOdometerOptions::Validate() const {
  Require(rate_hz > 0.0 && rate_hz <= 1000.0, "rate_hz", rate_hz, "in (0, 1000] Hz");
  Require(noise_sigma_m_s >= 0.0 && std::isfinite(noise_sigma_m_s), "noise_sigma_m_s",
          noise_sigma_m_s, ">= 0 and finite");
  Require(scale_factor_sigma >= 0.0 && scale_factor_sigma <= 0.1, "scale_factor_sigma",
          scale_factor_sigma, "in [0, 0.1]");
  Require(resolution_m_s >= 0.0 && std::isfinite(resolution_m_s), "resolution_m_s", resolution_m_s,
          ">= 0 and finite");
}

WheelOdometerSimulator::WheelOdometerSimulator(const Trajectory& trajectory,
                                               const WheelOdometerOptions& options)
    : trajectory_(&trajectory), options_((options.Validate(), options)) {
  RandomSequence r = RandomStream(options_.seed, "wheel/scale_factor").At(0);
  scale_factor_error_ = options_.scale_factor_sigma * r.Normal();
}

std::int64_t WheelOdometerSimulator::SampleTimeNs(std::int64_t k) const {
  return static_cast<std::int64_t>(std::llround(static_cast<long double>(k) * 1e9L /
                                                static_cast<long double>(options_.rate_hz)));
}

double WheelOdometerSimulator::TrueSpeed(std::int64_t t_ns) const {
  const TrajectoryState s = trajectory_->Evaluate(t_ns);
  // e_x . (R_wb^T v) = (R_wb e_x) . v: the body x axis in world is R_wb's first column.
  return s.world_from_body.rotation.toRotationMatrix().col(0).dot(s.v_world_m_s);
}

std::vector<WheelSpeedSample> WheelOdometerSimulator::Samples(std::int64_t first,
                                                              std::int64_t count) const {
  SEMNAV_CHECK_GE(first, 0);
  SEMNAV_CHECK_GE(count, 0);
  std::vector<WheelSpeedSample> out;
  out.reserve(static_cast<std::size_t>(count));
  const RandomStream noise_stream(options_.seed, "wheel/noise");
  const double resolution = options_.resolution_m_s;
  for (std::int64_t k = first; k < first + count; ++k) {
    WheelSpeedSample sample;
    sample.t_ns = SampleTimeNs(k);
    RandomSequence r = noise_stream.At(static_cast<std::uint64_t>(k));
    const double noise = options_.noise_sigma_m_s * r.Normal();
    double s = (1.0 + scale_factor_error_) * TrueSpeed(sample.t_ns) + noise;
    if (resolution > 0.0) s = resolution * std::round(s / resolution);
    // -0.0 would print as "-0"; a stopped car reads 0.
    sample.speed_m_s = s == 0.0 ? 0.0 : s;
    out.push_back(sample);
  }
  return out;
}

std::vector<WheelSpeedSample> WheelOdometerSimulator::SamplesUntil(std::int64_t t_end_ns) const {
  std::int64_t count = 0;
  while (SampleTimeNs(count) <= t_end_ns) ++count;
  return Samples(0, count);
}

}  // namespace semnav::sim
