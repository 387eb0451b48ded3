#include "nav/core/trajectory.h"

#include <catch2/catch.hpp>

#include "nav/core/errors.h"
#include "test/support/matchers.h"

namespace semnav {
namespace {

using Catch::Matchers::Contains;
using test::PoseNear;

std::vector<StampedState> SomeStates() {
  std::vector<StampedState> states;
  RandomStream stream(3, "test/trajectory");
  for (int i = 0; i < 50; ++i) {
    RandomSequence r = stream.At(i);
    StampedState s;
    s.t_ns = 1'600'000'000'000'000'000LL + i * 50'000'000LL;
    s.world_from_body = test::RandomPose(r);
    s.v_world_m_s = {r.Normal(), r.Normal(), r.Normal()};
    s.gyro_bias_rad_s = {1e-4 * r.Normal(), 0.0, 1e-5};
    s.accel_bias_m_s2 = {0.01, -0.02, 0.03};
    states.push_back(s);
  }
  return states;
}

TEST_CASE("Trajectory: TUM and EuRoC text round-trip poses and states", "[trajectory]") {
  const auto states = SomeStates();
  const auto back = ParseEurocStates(FormatEurocStates(states), "gt.csv");
  REQUIRE(back.size() == states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    REQUIRE(back[i].t_ns == states[i].t_ns);
    REQUIRE_THAT(back[i].world_from_body, PoseNear(states[i].world_from_body, 1e-11, 1e-9));
    // Lossless: every number reads back to the same double.
    REQUIRE(back[i].world_from_body.translation == states[i].world_from_body.translation);
    REQUIRE(back[i].v_world_m_s == states[i].v_world_m_s);
    REQUIRE(back[i].gyro_bias_rad_s == states[i].gyro_bias_rad_s);
    REQUIRE(back[i].accel_bias_m_s2 == states[i].accel_bias_m_s2);
  }
  const Trajectory poses = PosesOf(states);
  const Trajectory tum = ParseTum(FormatTum(poses), "t.tum");
  REQUIRE(tum.size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    REQUIRE(tum[i].t_ns == poses[i].t_ns);  // nanosecond stamps survive the seconds format
    REQUIRE_THAT(tum[i].world_from_body, PoseNear(poses[i].world_from_body, 1e-11, 1e-9));
  }
}

TEST_CASE("Trajectory: KITTI lines are poses relative to the first", "[trajectory]") {
  const Trajectory poses = PosesOf(SomeStates());
  const std::string kitti = FormatKitti(poses);
  REQUIRE(std::count(kitti.begin(), kitti.end(), '\n') == static_cast<long>(poses.size()));
  REQUIRE(kitti.substr(0, kitti.find('\n')).find("1.000000000e+00 0.000000000e+00") == 0);
}

TEST_CASE("Trajectory: malformed rows and unordered stamps are input errors", "[trajectory]") {
  REQUIRE_THROWS_WITH(ParseTum("1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "a.tum"),
                      Contains("a.tum:2: column 1: timestamps must be strictly increasing"));
  REQUIRE_THROWS_WITH(ParseTum("1 0 0 0 0 0 0 2\n", "a.tum"), Contains("is not 1"));
  REQUIRE_THROWS_WITH(ParseTum("1 0 0 0 0 0 1\n", "a.tum"), Contains("expected 8 fields"));
  REQUIRE_THROWS_AS(ParseEurocStates("1,2,3\n", "gt.csv"), InputError);
}

TEST_CASE("Trajectory: pose covariances round-trip exactly and bad matrices are input errors",
          "[trajectory]") {
  std::vector<StampedPoseCovariance> covariances;
  RandomStream stream(4, "test/pose_covariance");
  for (int i = 0; i < 5; ++i) {
    RandomSequence r = stream.At(i);
    Eigen::Matrix<double, 6, 6> a;
    for (int k = 0; k < 36; ++k) a(k / 6, k % 6) = r.Normal();
    covariances.push_back({1000LL * (i + 1), a * a.transpose() * 1e-3});
  }
  const auto back = ParsePoseCovariances(FormatPoseCovariances(covariances), "c.csv");
  REQUIRE(back.size() == covariances.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    REQUIRE(back[i].t_ns == covariances[i].t_ns);
    REQUIRE(back[i].covariance == covariances[i].covariance);
  }
  StampedPoseCovariance bad = covariances[0];
  bad.covariance(0, 1) += 1.0;
  const std::string asymmetric = FormatPoseCovariances({bad});
  REQUIRE_THROWS_WITH(ParsePoseCovariances(asymmetric, "c.csv"), Contains("not symmetric"));
  REQUIRE_THROWS_WITH(ParsePoseCovariances("5,1,2\n", "c.csv"), Contains("expected 37 fields"));
  std::string nan_row = "5";
  for (int k = 0; k < 36; ++k) nan_row += k == 7 ? ",nan" : ",0";
  REQUIRE_THROWS_AS(ParsePoseCovariances(nan_row + "\n", "c.csv"), InputError);
}

TEST_CASE("PoseAt: interpolates between samples and refuses to extrapolate", "[trajectory]") {
  Trajectory t = {{0, Rigid3d()}, {100, Rigid3d(ExpSO3({0, 0, 1.0}), {10, 0, 0})}};
  const auto mid = PoseAt(t, 50);
  REQUIRE(mid.has_value());
  REQUIRE_THAT(*mid, PoseNear(Rigid3d(ExpSO3({0, 0, 0.5}), {5, 0, 0}), 1e-12, 1e-12));
  REQUIRE_FALSE(PoseAt(t, -1).has_value());
  REQUIRE_FALSE(PoseAt(t, 101).has_value());
  REQUIRE_THAT(*PoseAt(t, 100), PoseNear(t[1].world_from_body, 0, 0));
}

}  // namespace
}  // namespace semnav
