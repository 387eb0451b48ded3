#include "sim/sensors/wheel_odometer.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Geometry>

#include "nav/core/errors.h"
#include "nav/core/time.h"
#include "test/sim/sensors/noise_statistics.h"
#include "test/sim/trajectory/test_routes.h"

namespace semnav::sim {
namespace {

using Catch::Matchers::Contains;

const Trajectory& Loop() {
  static const Trajectory tr = Trajectory::FromRoute(test::BlockLoop(), TrajectoryOptions{});
  return tr;
}

// The loop with the drive configs' suspension vibration (pitch and heave).
const Trajectory& VibratingLoop() {
  static const Trajectory tr = [] {
    TrajectoryOptions o;
    o.vibration.enabled = true;
    return Trajectory::FromRoute(test::BlockLoop(), o);
  }();
  return tr;
}

// Residuals s_k - (1 + e) s_true(t_k) of samples 0 .. count - 1.
std::vector<double> Residuals(const WheelOdometerSimulator& wheel, std::int64_t count) {
  const std::vector<WheelSpeedSample> samples = wheel.Samples(0, count);
  std::vector<double> out;
  out.reserve(samples.size());
  for (const WheelSpeedSample& s : samples) {
    out.push_back(s.speed_m_s - (1.0 + wheel.scale_factor_error()) * wheel.TrueSpeed(s.t_ns));
  }
  return out;
}

TEST_CASE("wheel odometer: the truth is the body-frame forward speed of the body origin",
          "[wheel]") {
  const WheelOdometerSimulator flat(Loop(), WheelOdometerOptions{});
  const WheelOdometerSimulator vibrating(VibratingLoop(), WheelOdometerOptions{});
  double worst_lateral = 0.0, worst_vertical = 0.0, worst_lateral_vib = 0.0,
         worst_vertical_vib = 0.0, worst_gap_vib = 0.0, min_speed = 1e9;
  const std::int64_t duration_ns = Loop().DurationNs();
  for (std::int64_t t_ns = 0; t_ns < duration_ns; t_ns += 10'000'000) {
    for (const bool vib : {false, true}) {
      const TrajectoryState s = (vib ? VibratingLoop() : Loop()).Evaluate(t_ns);
      const Eigen::Vector3d v_body = s.world_from_body.rotation.inverse() * s.v_world_m_s;
      const double truth = (vib ? vibrating : flat).TrueSpeed(t_ns);
      REQUIRE(truth == Approx(v_body.x()).margin(1e-12));
      if (vib) {
        worst_lateral_vib = std::max(worst_lateral_vib, std::abs(v_body.y()));
        worst_vertical_vib = std::max(worst_vertical_vib, std::abs(v_body.z()));
        worst_gap_vib = std::max(worst_gap_vib, s.v_world_m_s.norm() - truth);
      } else {
        worst_lateral = std::max(worst_lateral, std::abs(v_body.y()));
        worst_vertical = std::max(worst_vertical, std::abs(v_body.z()));
        min_speed = std::min(min_speed, truth);
      }
    }
  }
  INFO("lateral " << worst_lateral << " vertical " << worst_vertical
                  << " | with vibration: " << worst_lateral_vib << ", " << worst_vertical_vib
                  << ", |v| - s " << worst_gap_vib << " m/s; slowest " << min_speed << " m/s");
  // Heading and pitch follow the path tangent: without vibration the velocity is along body x.
  CHECK(worst_lateral < 1e-9);
  CHECK(worst_vertical < 1e-9);
  // The loop is driven forwards throughout (about 2.3 m/s in its sharpest corner).
  CHECK(min_speed > 1.0);
  // Vibration (heave rate and pitch wobble) adds up to ~0.13 m/s along body z, below 1 mm/s
  // laterally, and |v| - s stays below 1 mm/s: far less than the odometer noise.
  CHECK(worst_lateral_vib < 1e-3);
  CHECK(worst_vertical_vib < 0.2);
  CHECK(worst_gap_vib < 1e-3);
}

TEST_CASE("wheel odometer: white noise has the configured std and no correlation",
          "[wheel][monte_carlo]") {
  WheelOdometerOptions options;
  options.rate_hz = 100.0;
  options.noise_sigma_m_s = 0.05;
  options.scale_factor_sigma = 0.01;
  options.seed = 11;
  const WheelOdometerSimulator wheel(Loop(), options);
  REQUIRE(wheel.scale_factor_error() != 0.0);
  const std::int64_t n = 40'000;
  const std::vector<double> r = Residuals(wheel, n);
  const double sigma = options.noise_sigma_m_s;
  const double mean = test::Mean(r);
  const double std = std::sqrt(test::AutoCovariance(r, 0));
  const double lag1 = test::AutoCovariance(r, 1);
  // 4-sigma sampling bounds: mean sigma/sqrt(n), std sigma/sqrt(2n), lag-1 cov sigma^2/sqrt(n).
  const double root_n = std::sqrt(static_cast<double>(n));
  INFO("mean " << mean << " std " << std << " lag-1 cov " << lag1);
  CHECK(std::abs(mean) < 4.0 * sigma / root_n);
  CHECK(std::abs(std / sigma - 1.0) < 4.0 / std::sqrt(2.0 * n));
  CHECK(std::abs(lag1) < 4.0 * sigma * sigma / root_n);

  options.noise_sigma_m_s = 0.0;
  for (const double e : Residuals(WheelOdometerSimulator(Loop(), options), 1000)) {
    REQUIRE(std::abs(e) < 1e-12);
  }
}

TEST_CASE("wheel odometer: the scale-factor error is drawn once per seed", "[wheel]") {
  WheelOdometerOptions options;
  options.noise_sigma_m_s = 0.0;
  options.scale_factor_sigma = 0.01;
  options.seed = 5;
  const WheelOdometerSimulator wheel(Loop(), options);
  const double e = wheel.scale_factor_error();
  REQUIRE(e != 0.0);
  // Constant over the drive: every noiseless sample is the truth times (1 + e).
  for (const WheelSpeedSample& s : wheel.Samples(0, 3000)) {
    REQUIRE(s.speed_m_s / wheel.TrueSpeed(s.t_ns) - 1.0 == Approx(e).margin(1e-12));
  }
  // The draw is the seed's, scaled by the sigma: independent of the rate and the noise.
  WheelOdometerOptions other = options;
  other.scale_factor_sigma = 0.02;
  other.rate_hz = 10.0;
  other.noise_sigma_m_s = 0.1;
  CHECK(WheelOdometerSimulator(Loop(), other).scale_factor_error() == Approx(2.0 * e));
  other.scale_factor_sigma = 0.0;
  CHECK(WheelOdometerSimulator(Loop(), other).scale_factor_error() == 0.0);

  // Over many seeds the errors are N(0, sigma^2) (4-sigma sampling bounds) and all differ.
  const int kSeeds = 4000;
  std::vector<double> errors;
  for (int seed = 0; seed < kSeeds; ++seed) {
    options.seed = 100 + seed;
    errors.push_back(WheelOdometerSimulator(Loop(), options).scale_factor_error());
  }
  const double sigma = options.scale_factor_sigma;
  const double mean = test::Mean(errors);
  const double std = std::sqrt(test::AutoCovariance(errors, 0));
  INFO("mean " << mean << " std " << std);
  CHECK(std::abs(mean) < 4.0 * sigma / std::sqrt(double{kSeeds}));
  CHECK(std::abs(std / sigma - 1.0) < 4.0 / std::sqrt(2.0 * kSeeds));
  std::sort(errors.begin(), errors.end());
  CHECK(std::adjacent_find(errors.begin(), errors.end()) == errors.end());
}

TEST_CASE("wheel odometer: samples are deterministic in the seed, per index",
          "[wheel][determinism]") {
  WheelOdometerOptions options;
  options.seed = 3;
  const WheelOdometerSimulator a(Loop(), options);
  const WheelOdometerSimulator b(Loop(), options);
  const std::vector<WheelSpeedSample> all = a.Samples(0, 500);
  const std::vector<WheelSpeedSample> again = b.Samples(0, 500);
  const std::vector<WheelSpeedSample> tail = a.Samples(321, 179);
  REQUIRE(all.size() == 500u);
  REQUIRE(tail.size() == 179u);
  for (std::size_t k = 0; k < all.size(); ++k) {
    REQUIRE(again[k].t_ns == all[k].t_ns);
    REQUIRE(again[k].speed_m_s == all[k].speed_m_s);  // bit for bit
  }
  for (std::size_t k = 0; k < tail.size(); ++k) {
    REQUIRE(tail[k].t_ns == all[321 + k].t_ns);
    REQUIRE(tail[k].speed_m_s == all[321 + k].speed_m_s);
  }
  CHECK(a.scale_factor_error() == b.scale_factor_error());

  options.seed = 4;
  const WheelOdometerSimulator c(Loop(), options);
  CHECK(c.scale_factor_error() != a.scale_factor_error());
  const std::vector<WheelSpeedSample> other = c.Samples(0, 500);
  int same = 0;
  for (std::size_t k = 0; k < all.size(); ++k) same += other[k].speed_m_s == all[k].speed_m_s;
  CHECK(same == 0);
}

TEST_CASE("wheel odometer: a resolution quantises the readings to its multiples", "[wheel]") {
  WheelOdometerOptions options;
  options.seed = 9;
  options.resolution_m_s = 0.1;
  const std::vector<WheelSpeedSample> coarse =
      WheelOdometerSimulator(Loop(), options).Samples(0, 2000);
  options.resolution_m_s = 0.0;
  const std::vector<WheelSpeedSample> fine =
      WheelOdometerSimulator(Loop(), options).Samples(0, 2000);
  std::set<long long> levels;
  bool any_unquantised = false;
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    const double steps = coarse[k].speed_m_s / 0.1;
    REQUIRE(std::abs(steps - std::round(steps)) < 1e-9);
    // Same noise draws: quantising moves a reading by at most half a step.
    REQUIRE(std::abs(coarse[k].speed_m_s - fine[k].speed_m_s) <= 0.05 + 1e-12);
    levels.insert(std::llround(steps));
    const double fine_steps = fine[k].speed_m_s / 0.1;
    any_unquantised = any_unquantised || std::abs(fine_steps - std::round(fine_steps)) > 1e-3;
  }
  CHECK(levels.size() > 10u);  // the loop's speed changes over many steps
  CHECK(any_unquantised);      // resolution 0 leaves the readings alone
}

TEST_CASE("wheel odometer: samples are at k / rate_hz up to and including the end", "[wheel]") {
  const WheelOdometerSimulator wheel(Loop(), WheelOdometerOptions{});  // 50 Hz
  const std::vector<WheelSpeedSample> samples = wheel.SamplesUntil(NsFromSeconds(5.0));
  REQUIRE(samples.size() == 251u);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    REQUIRE(samples[k].t_ns == static_cast<std::int64_t>(k) * 20'000'000);
  }
  CHECK(wheel.SamplesUntil(NsFromSeconds(5.0) - 1).size() == 250u);
  CHECK(wheel.SamplesUntil(0).size() == 1u);
  CHECK(wheel.SamplesUntil(-1).empty());
  CHECK(wheel.Samples(7, 0).empty());

  WheelOdometerOptions thirty;
  thirty.rate_hz = 30.0;
  const WheelOdometerSimulator odd(Loop(), thirty);
  const std::vector<WheelSpeedSample> s30 = odd.SamplesUntil(NsFromSeconds(1.0));
  REQUIRE(s30.size() == 31u);
  CHECK(s30[1].t_ns == 33'333'333);
  CHECK(s30[2].t_ns == 66'666'667);
  CHECK(s30.back().t_ns == 1'000'000'000);
}

TEST_CASE("wheel odometer: options map from YAML and bad values are InputErrors",
          "[wheel][config]") {
  const WheelOdometerOptions o = ReadOptions<WheelOdometerOptions>(ConfigDocument::FromString(
      "enabled: false\nrate_hz: 25\nnoise_sigma_m_s: 0.05\nscale_factor_sigma: 0.01\n"
      "resolution_m_s: 0.01\nseed: 8\n",
      "drive.yaml"));
  CHECK_FALSE(o.enabled);
  CHECK(o.rate_hz == 25.0);
  CHECK(o.noise_sigma_m_s == 0.05);
  CHECK(o.scale_factor_sigma == 0.01);
  CHECK(o.resolution_m_s == 0.01);
  CHECK(o.seed == 8u);
  const WheelOdometerOptions d;
  CHECK(d.enabled);
  CHECK(d.rate_hz == 50.0);
  CHECK(d.noise_sigma_m_s == 0.02);
  CHECK(d.scale_factor_sigma == 0.002);
  CHECK(d.resolution_m_s == 0.0);

  auto read = [](const std::string& text) {
    return ReadOptions<WheelOdometerOptions>(ConfigDocument::FromString(text, "drive.yaml"));
  };
  CHECK_THROWS_WITH(read("noise_sigma_m_s: -0.1\n"), Contains("noise_sigma_m_s"));
  CHECK_THROWS_AS(read("noise_sigma_m_s: -0.1\n"), InputError);
  CHECK_THROWS_WITH(read("rate_hz: 0\n"), Contains("rate_hz"));
  CHECK_THROWS_WITH(read("rate_hz: 1001\n"), Contains("rate_hz"));
  CHECK_NOTHROW(read("rate_hz: 1000\n"));
  CHECK_THROWS_WITH(read("scale_factor_sigma: 0.2\n"), Contains("scale_factor_sigma"));
  CHECK_THROWS_WITH(read("resolution_m_s: -1\n"), Contains("resolution_m_s"));
  CHECK_THROWS_WITH(read("resolution_m_s: .inf\n"), Contains("resolution_m_s"));
  CHECK_THROWS_WITH(read("sigma: 1\n"), Contains("sigma"));

  // Options built in code are checked by the simulator.
  WheelOdometerOptions bad;
  bad.noise_sigma_m_s = -0.01;
  CHECK_THROWS_AS(WheelOdometerSimulator(Loop(), bad), InputError);
  bad = {};
  bad.rate_hz = 0.0;
  CHECK_THROWS_WITH(WheelOdometerSimulator(Loop(), bad), Contains("wheel.rate_hz"));
}

}  // namespace
}  // namespace semnav::sim
