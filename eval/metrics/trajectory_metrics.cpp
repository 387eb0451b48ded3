#include "eval/metrics/trajectory_metrics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "nav/core/errors.h"

namespace semnav::eval {

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = q / 100.0 * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = rank - static_cast<double>(lo);
  return values[lo] + frac * (values[hi] - values[lo]);
}

ErrorStats ComputeStats(std::vector<double> errors) {
  ErrorStats s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
    s.max = std::max(s.max, e);
  }
  const double n = static_cast<double>(errors.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  s.std = std::sqrt(std::max(0.0, sum_sq / n - s.mean * s.mean));
  s.median = Percentile(errors, 50.0);
  s.p90 = Percentile(std::move(errors), 90.0);
  return s;
}

Alignment UmeyamaAlignment(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, bool with_scale) {
  SEMNAV_CHECK_EQ(source.size(), target.size());
  Alignment a;
  if (source.size() < 3) return a;
  const double n = static_cast<double>(source.size());
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_t = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) mu_s += source[i], mu_t += target[i];
  mu_s /= n, mu_t /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var_s = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    cov += (target[i] - mu_t) * (source[i] - mu_s).transpose();
    var_s += (source[i] - mu_s).squaredNorm();
  }
  cov /= n, var_s /= n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
  a.scale = with_scale && var_s > 0.0 ? (svd.singularValues().asDiagonal() * S).trace() / var_s
                                      : 1.0;
  a.target_from_source = Rigid3d(Eigen::Quaterniond(R).normalized(), mu_t - a.scale * R * mu_s);
  return a;
}

AbsoluteError ComputeAbsoluteError(const Trajectory& estimate, const Trajectory& truth,
                                   AlignMode mode) {
  AbsoluteError out;
  std::vector<Rigid3d> est, gt;
  std::vector<double> truth_distance;
  // Path length of the truth at each truth sample, for distance-at-pose.
  std::vector<double> cumulative(truth.size(), 0.0);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    cumulative[i] = cumulative[i - 1] + (truth[i].world_from_body.translation -
                                         truth[i - 1].world_from_body.translation)
                                            .norm();
  }
  for (const StampedPose& p : estimate) {
    const auto g = PoseAt(truth, p.t_ns);
    if (!g) {
      ++out.unmatched;
      continue;
    }
    const auto it = std::lower_bound(truth.begin(), truth.end(), p.t_ns,
                                     [](const StampedPose& q, std::int64_t t) { return q.t_ns < t; });
    const std::size_t k = static_cast<std::size_t>(it - truth.begin());
    truth_distance.push_back(k == 0 ? 0.0
                                    : cumulative[k - 1] + (g->translation -
                                                           truth[k - 1].world_from_body.translation)
                                                              .norm());
    est.push_back(p.world_from_body);
    gt.push_back(*g);
    out.t_ns.push_back(p.t_ns);
  }
  if (mode == AlignMode::kSe3) {
    std::vector<Eigen::Vector3d> src, dst;
    for (std::size_t i = 0; i < est.size(); ++i) {
      src.push_back(est[i].translation);
      dst.push_back(gt[i].translation);
    }
    out.alignment = UmeyamaAlignment(src, dst, false);
  }
  std::vector<double> rotation_errors;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Rigid3d aligned = out.alignment.target_from_source * est[i];
    const Eigen::Vector3d error = aligned.translation - gt[i].translation;
    out.errors_m.push_back(error.norm());
    out.errors_in_body_m.push_back(gt[i].rotation.conjugate() * error);
    rotation_errors.push_back(AngularDistance(aligned.rotation, gt[i].rotation) * 180.0 / M_PI);
  }
  out.distance_m = truth_distance;
  out.translation_m = ComputeStats(out.errors_m);
  out.rotation_deg = ComputeStats(rotation_errors);
  return out;
}

AxisErrors ComputeAxisErrors(const std::vector<Eigen::Vector3d>& errors_in_body_m) {
  AxisErrors out;
  if (errors_in_body_m.empty()) return out;
  for (const Eigen::Vector3d& e : errors_in_body_m) {
    out.rmse += e.cwiseAbs2();
    out.mean += e;
  }
  const double n = static_cast<double>(errors_in_body_m.size());
  out.rmse = (out.rmse / n).cwiseSqrt();
  out.mean /= n;
  return out;
}

DriftResult ComputeKittiDrift(const Trajectory& estimate, const Trajectory& truth,
                              const std::vector<double>& lengths_m, int step_poses) {
  SEMNAV_CHECK_GT(step_poses, 0);
  // Pair every estimated pose with the truth at its stamp.
  std::vector<Rigid3d> est, gt;
  for (const StampedPose& p : estimate) {
    if (const auto g = PoseAt(truth, p.t_ns)) {
      est.push_back(p.world_from_body);
      gt.push_back(*g);
    }
  }
  std::vector<double> dist(gt.size(), 0.0);
  for (std::size_t i = 1; i < gt.size(); ++i) {
    dist[i] = dist[i - 1] + (gt[i].translation - gt[i - 1].translation).norm();
  }
  DriftResult r;
  double t_sum = 0.0, r_sum = 0.0;
  for (std::size_t first = 0; first < gt.size(); first += static_cast<std::size_t>(step_poses)) {
    for (double length : lengths_m) {
      // The first pose at least `length` metres of truth path after `first`.
      const auto it = std::lower_bound(dist.begin() + static_cast<long>(first), dist.end(),
                                       dist[first] + length);
      if (it == dist.end()) continue;
      const std::size_t last = static_cast<std::size_t>(it - dist.begin());
      const Rigid3d delta_est = est[first].Inverse() * est[last];
      const Rigid3d delta_gt = gt[first].Inverse() * gt[last];
      const Rigid3d error = delta_est.Inverse() * delta_gt;
      t_sum += error.translation.norm() / length;
      r_sum += LogSO3(error.rotation).norm() * 180.0 / M_PI / length;
      ++r.segments;
    }
  }
  if (r.segments > 0) {
    r.translation_pct = 100.0 * t_sum / r.segments;
    r.rotation_deg_per_m = r_sum / r.segments;
  }
  return r;
}

double FinalLocationError(const Trajectory& estimate, const Trajectory& truth) {
  if (estimate.empty()) return -1.0;
  const auto g = PoseAt(truth, estimate.back().t_ns);
  if (!g) return -1.0;
  return (estimate.back().world_from_body.translation - g->translation).norm();
}

double PathLength(const Trajectory& trajectory) {
  double length = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    length += (trajectory[i].world_from_body.translation -
               trajectory[i - 1].world_from_body.translation)
                  .norm();
  }
  return length;
}

}  // namespace semnav::eval
