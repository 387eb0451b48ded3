#include "eval/metrics/trajectory_metrics.h"

#include <catch2/catch.hpp>

#include "test/support/matchers.h"

namespace semnav::eval {
namespace {

using Catch::Detail::Approx;

// A 2 km drive around a rounded rectangle at 10 m/s, poses every 0.1 s.
Trajectory Truth() {
  Trajectory t;
  const double speed = 10.0, dt = 0.1;
  double heading = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2000; ++i) {
    const double yaw_rate = (i % 500) > 420 ? (M_PI / 2) / 8.0 : 0.0;  // quarter turns
    t.push_back({i * 100'000'000LL, Rigid3d(ExpSO3({0, 0, heading}), p)});
    heading += yaw_rate * dt;
    p += speed * dt * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
  }
  return t;
}

TEST_CASE("ErrorStats: percentiles follow numpy's linear interpolation", "[metrics]") {
  const ErrorStats s = ComputeStats({1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  REQUIRE(s.count == 10);
  REQUIRE(s.mean == Approx(5.5));
  REQUIRE(s.median == Approx(5.5));
  REQUIRE(s.p90 == Approx(9.1));
  REQUIRE(s.max == 10.0);
  REQUIRE(s.rmse == Approx(std::sqrt(38.5)));
  REQUIRE(ComputeStats({}).count == 0);
}

TEST_CASE("ATE: a constant offset is the error unaligned and vanishes after SE(3) alignment", "[metrics]") {
  const Trajectory truth = Truth();
  Trajectory estimate = truth;
  const Rigid3d offset(ExpSO3({0, 0, 0.02}), {3.0, -4.0, 0.5});
  for (auto& p : estimate) p.world_from_body = offset * p.world_from_body;
  const auto raw = ComputeAbsoluteError(estimate, truth, AlignMode::kNone);
  REQUIRE(raw.translation_m.count == static_cast<int>(truth.size()));
  REQUIRE(raw.unmatched == 0);
  // At the origin the error is |t| exactly; elsewhere the rotation adds to it.
  REQUIRE(raw.errors_m.front() == Approx(std::sqrt(9.0 + 16.0 + 0.25)));
  REQUIRE(raw.translation_m.max > raw.errors_m.front());
  REQUIRE(raw.rotation_deg.mean == Approx(0.02 * 180.0 / M_PI));
  const auto aligned = ComputeAbsoluteError(estimate, truth, AlignMode::kSe3);
  REQUIRE(aligned.translation_m.rmse < 1e-9);
  REQUIRE_THAT(aligned.alignment.target_from_source, test::PoseNear(offset.Inverse(), 1e-9, 1e-8));
  REQUIRE(aligned.distance_m.back() == Approx(PathLength(truth)));
}

TEST_CASE("ATE: the error vectors in the body frame split along-track, cross-track and up",
          "[metrics]") {
  const Trajectory truth = Truth();
  Trajectory estimate = truth;
  // 0.3 m east and 0.1 m down in the world: on the first (eastbound) leg that is 0.3 m
  // forward, on the second (heading 79 turn steps of pi/160, nearly north) nearly 0.3 m to
  // the right.
  for (auto& p : estimate) p.world_from_body.translation += Eigen::Vector3d(0.3, 0.0, -0.1);
  const auto raw = ComputeAbsoluteError(estimate, truth, AlignMode::kNone);
  REQUIRE(raw.errors_in_body_m.size() == truth.size());
  REQUIRE((raw.errors_in_body_m[100] - Eigen::Vector3d(0.3, 0.0, -0.1)).norm() < 1e-12);
  const double heading = 79 * M_PI / 160.0;
  REQUIRE((raw.errors_in_body_m[700] -
           Eigen::Vector3d(0.3 * std::cos(heading), -0.3 * std::sin(heading), -0.1)).norm() < 1e-9);
  const std::vector<Eigen::Vector3d> two = {{0.3, 0.0, -0.1}, {0.0, -0.3, -0.1}};
  const AxisErrors axes = ComputeAxisErrors(two);
  REQUIRE((axes.rmse - Eigen::Vector3d(0.3 / std::sqrt(2.0), 0.3 / std::sqrt(2.0), 0.1)).norm() < 1e-12);
  REQUIRE((axes.mean - Eigen::Vector3d(0.15, -0.15, -0.1)).norm() < 1e-12);
  REQUIRE(ComputeAxisErrors({}).rmse.isZero());
}

TEST_CASE("ATE: poses outside the truth's time span are not matched", "[metrics]") {
  const Trajectory truth = Truth();
  Trajectory estimate = {truth[5], truth[6]};
  estimate.push_back({truth.back().t_ns + 1, truth.back().world_from_body});
  const auto r = ComputeAbsoluteError(estimate, truth, AlignMode::kNone);
  REQUIRE(r.translation_m.count == 2);
  REQUIRE(r.unmatched == 1);
}

TEST_CASE("KITTI drift: a 1% scale error is 1% drift; a perfect estimate is 0", "[metrics]") {
  const Trajectory truth = Truth();
  REQUIRE(PathLength(truth) == Approx(2000.0).epsilon(0.01));
  const DriftResult perfect = ComputeKittiDrift(truth, truth);
  REQUIRE(perfect.segments > 100);
  REQUIRE(perfect.translation_pct < 1e-9);
  // On a straight road a 1% scale error is 1% of every segment; with turns the chord of a
  // segment is shorter than its path length, so the figure is below 1%.
  Trajectory straight;
  for (int i = 0; i < 1500; ++i) {
    straight.push_back({i * 100'000'000LL, Rigid3d(Eigen::Quaterniond::Identity(), {i * 1.0, 0, 0})});
  }
  Trajectory scaled = straight;
  for (auto& p : scaled) p.world_from_body.translation *= 1.01;
  const DriftResult drift = ComputeKittiDrift(scaled, straight);
  REQUIRE(drift.translation_pct == Approx(1.0).epsilon(1e-9));
  REQUIRE(drift.rotation_deg_per_m < 1e-9);
  Trajectory scaled_loop = truth;
  for (auto& p : scaled_loop) p.world_from_body.translation *= 1.01;
  const double loop_pct = ComputeKittiDrift(scaled_loop, truth).translation_pct;
  REQUIRE(loop_pct < 1.0);
  REQUIRE(loop_pct > 0.7);
  // A constant offset cancels in relative poses: drift measures only what accumulates.
  Trajectory shifted = truth;
  for (auto& p : shifted) p.world_from_body = Rigid3d(ExpSO3({0, 0, 0.3}), {50, 50, 0}) * p.world_from_body;
  REQUIRE(ComputeKittiDrift(shifted, truth).translation_pct < 1e-6);
  // A path shorter than 100 m has no segment.
  REQUIRE(ComputeKittiDrift(Trajectory(truth.begin(), truth.begin() + 50),
                            Trajectory(truth.begin(), truth.begin() + 50)).segments == 0);
}

TEST_CASE("Final location error and Umeyama with scale", "[metrics]") {
  const Trajectory truth = Truth();
  Trajectory estimate = truth;
  estimate.back().world_from_body.translation += Eigen::Vector3d(0, 2, 0);
  REQUIRE(FinalLocationError(estimate, truth) == Approx(2.0));
  REQUIRE(FinalLocationError({}, truth) == -1.0);
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(i, i * i * 0.1, std::sin(i));
    src.push_back(p);
    dst.push_back(2.5 * (ExpSO3({0.1, 0.2, 0.3}) * p) + Eigen::Vector3d(1, 2, 3));
  }
  const Alignment a = UmeyamaAlignment(src, dst, true);
  REQUIRE(a.scale == Approx(2.5));
  REQUIRE((a.target_from_source.translation - Eigen::Vector3d(1, 2, 3)).norm() < 1e-9);
}

}  // namespace
}  // namespace semnav::eval
