#include "nav/localization/map_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "nav/estimation/map_landmark_factor.h"

namespace semnav {
namespace {

// Features bucketed on a square grid for radius queries.
class FeatureGrid {
 public:
  FeatureGrid(const std::vector<MatchFeature>& features, int width, int height, double cell)
      : cell_(cell),
        cols_(std::max(1, static_cast<int>(std::ceil((width + 1.0) / cell)))),
        rows_(std::max(1, static_cast<int>(std::ceil((height + 1.0) / cell)))),
        buckets_(static_cast<std::size_t>(cols_ * rows_)) {
    for (std::size_t i = 0; i < features.size(); ++i) {
      const Eigen::Vector2d& p = features[i].pixel;
      buckets_[static_cast<std::size_t>(Row(p.y()) * cols_ + Col(p.x()))].push_back(static_cast<int>(i));
    }
  }

  // Indices of features within `radius` of `center`, in increasing index order.
  std::vector<int> Near(const std::vector<MatchFeature>& features, const Eigen::Vector2d& center,
                        double radius) const {
    std::vector<int> out;
    const int c0 = Col(center.x() - radius), c1 = Col(center.x() + radius);
    const int r0 = Row(center.y() - radius), r1 = Row(center.y() + radius);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        for (int i : buckets_[static_cast<std::size_t>(r * cols_ + c)]) {
          if ((features[static_cast<std::size_t>(i)].pixel - center).norm() <= radius) out.push_back(i);
        }
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  int Col(double x) const {
    return std::clamp(static_cast<int>(std::floor((x + 0.5) / cell_)), 0, cols_ - 1);
  }
  int Row(double y) const {
    return std::clamp(static_cast<int>(std::floor((y + 0.5) / cell_)), 0, rows_ - 1);
  }

  double cell_;
  int cols_, rows_;
  std::vector<std::vector<int>> buckets_;
};

}  // namespace

MapMatchResult MatchMapLandmarks(const std::vector<MapCandidate>& candidates,
                                 const std::vector<MatchFeature>& features,
                                 const Rigid3d& world_from_body, const Rigid3d& body_from_cam,
                                 const PinholeRadtan& camera, double position_sigma_m,
                                 double rotation_sigma_rad, const SemanticGate& gate,
                                 const MapMatchingOptions& options) {
  MapMatchResult result;
  MapMatchStats& stats = result.stats;
  stats.candidates = static_cast<int>(candidates.size());
  const bool gate_on = gate.options().policy != GatePolicy::kOff;
  Eigen::Matrix<double, 6, 6> pose_cov = Eigen::Matrix<double, 6, 6>::Zero();
  pose_cov.diagonal() << Eigen::Vector3d::Constant(position_sigma_m * position_sigma_m),
      Eigen::Vector3d::Constant(rotation_sigma_rad * rotation_sigma_rad);
  const FeatureGrid grid(features, camera.width, camera.height, 32.0);
  const Rigid3d world_from_cam = world_from_body * body_from_cam;
  const Rigid3d cam_from_world = world_from_cam.Inverse();

  std::vector<MapMatch> tentative;
  double radius_sum = 0.0;
  int projected = 0;
  for (const MapCandidate& c : candidates) {
    if (gate_on && !gate.Decide(c.label_counts).Usable()) {
      ++stats.rejected_landmark_class;
      continue;
    }
    const auto projection =
        ProjectMapLandmark(world_from_body, body_from_cam, camera.fx, camera.fy, c.p_in_world);
    const std::optional<Eigen::Vector2d> pixel = camera.ProjectUnbounded(cam_from_world * c.p_in_world);
    if (!projection || !pixel || !(projection->p_in_cam.z() >= options.min_depth_m)) {
      ++stats.behind_camera;
      continue;
    }
    Eigen::Matrix2d S = MapObservationCovariance(*projection, c.cov_m2.allFinite() ? c.cov_m2
                                                                                  : Eigen::Matrix3d::Zero(),
                                                 options.pixel_sigma_px) +
                        projection->d_px_d_pose * pose_cov * projection->d_px_d_pose.transpose();
    S = 0.5 * (S + S.transpose());
    const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues().maxCoeff();
    const double radius = std::clamp(options.search_sigma_k * std::sqrt(std::max(lambda_max, 0.0)),
                                     options.min_search_radius_px, options.max_search_radius_px);
    radius_sum += radius;
    ++projected;
    // Hamming distance of each feature in the window: minimum over the stored observations
    // at compatible pyramid levels.
    int best = std::numeric_limits<int>::max(), second = std::numeric_limits<int>::max();
    int best_index = -1;
    bool any = false;
    for (int i : grid.Near(features, *pixel, radius)) {
      const MatchFeature& f = features[static_cast<std::size_t>(i)];
      int d = std::numeric_limits<int>::max();
      for (std::size_t k = 0; k < c.descriptors.size(); ++k) {
        const int octave = k < c.octaves.size() ? c.octaves[k] : f.level;
        if (std::abs(octave - f.level) > options.max_level_difference) continue;
        d = std::min(d, HammingDistance(f.descriptor, c.descriptors[k]));
      }
      if (d == std::numeric_limits<int>::max()) continue;
      any = true;
      if (d < best) {
        second = best;
        best = d;
        best_index = i;
      } else if (d < second) {
        second = d;
      }
    }
    if (!any) {
      ++stats.no_feature_in_window;
      continue;
    }
    const bool ratio_ok = second == std::numeric_limits<int>::max() ||
                          static_cast<double>(best) < options.lowe_ratio * static_cast<double>(second);
    if (best > options.max_hamming_distance || !ratio_ok) {
      ++stats.descriptor_failed;
      continue;
    }
    const MatchFeature& f = features[static_cast<std::size_t>(best_index)];
    const std::optional<Eigen::Vector3d> ray = camera.Unproject(f.pixel);
    if (!ray) {
      ++stats.chi2_failed;
      continue;
    }
    const Eigen::Vector2d observed(camera.fx * ray->x(), camera.fy * ray->y());
    const Eigen::Vector2d e = observed - projection->undistorted_px;
    const double chi2 = e.dot(S.ldlt().solve(e));
    if (!(chi2 <= options.chi2_threshold)) {
      ++stats.chi2_failed;
      continue;
    }
    if (gate_on) {
      LabelHistogram all = c.label_counts;
      if (f.has_track) {
        all.Merge(f.track_labels);
      } else {
        all.Add(f.label);
      }
      const bool observation_ok = gate.Decide(all).Usable();
      if (!observation_ok) {
        ++stats.rejected_observation_class;
        continue;
      }
    }
    MapMatch m;
    m.landmark_id = c.id;
    m.feature_index = best_index;
    m.pixel = f.pixel;
    m.p_in_world = c.p_in_world;
    m.cov_m2 = c.cov_m2;
    m.landmark_class = c.semantic_class;
    m.distance = best;
    m.chi2 = chi2;
    tentative.push_back(m);
  }
  stats.mean_search_radius_px = projected > 0 ? radius_sum / projected : 0.0;

  // One landmark per feature, then the cap; lowest distance first.
  std::sort(tentative.begin(), tentative.end(), [](const MapMatch& a, const MapMatch& b) {
    return std::tie(a.distance, a.landmark_id) < std::tie(b.distance, b.landmark_id);
  });
  std::vector<bool> taken(features.size(), false);
  for (const MapMatch& m : tentative) {
    if (taken[static_cast<std::size_t>(m.feature_index)] ||
        static_cast<int>(result.matches.size()) >= options.max_matches) {
      ++stats.duplicate_feature;
      continue;
    }
    taken[static_cast<std::size_t>(m.feature_index)] = true;
    result.matches.push_back(m);
  }
  stats.matched = static_cast<int>(result.matches.size());
  return result;
}

}  // namespace semnav
