#include "eval/metrics/resection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "nav/core/errors.h"

namespace semnav::eval {
namespace {

// Checks every field's Bounds through the Map pattern, for options set in code or by flags
// (ReadOptions checks them only for YAML input).
class BoundsCheck {
 public:
  template <typename T>
  void operator()(std::string_view key, const T& value, const Bounds& bounds = {}) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const double v = static_cast<double>(value);
      if (!std::isfinite(v) || !bounds.Contains(v)) {
        throw InputError("resection options: " + std::string(key) + " = " + std::to_string(v) +
                         " is outside " + bounds.Describe());
      }
    }
  }
};

constexpr std::array<EnumName<ResectionStatus>, 4> kStatusNames = {{
    {ResectionStatus::kSolved, "solved"},
    {ResectionStatus::kTooFewMatches, "too_few_matches"},
    {ResectionStatus::kRansacFailed, "ransac_failed"},
    {ResectionStatus::kTooFewInliers, "too_few_inliers"},
}};

bool ValidLabel(SemanticClass c, const ClassMask& valid) {
  return c != SemanticClass::kVoid && valid[LabelIndex(c)];
}

// Undistorted pixel residual of a world point under cam_from_world; nullopt behind the camera.
std::optional<double> Residual(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                               const Eigen::Vector3d& p_in_world, const cv::Point2d& ideal,
                               const PinholeRadtan& camera) {
  const Eigen::Vector3d p = R * p_in_world + t;
  if (p.z() <= PinholeRadtan::kMinDepth) return std::nullopt;
  const double u = camera.fx * p.x() / p.z() + camera.cx;
  const double v = camera.fy * p.y() / p.z() + camera.cy;
  return std::hypot(u - ideal.x, v - ideal.y);
}

ResectionResult Fail(ResectionStatus status, std::string message, int matches, int inliers = 0) {
  ResectionResult r;
  r.status = status;
  r.message = std::move(message);
  r.num_matches = matches;
  r.num_inliers = inliers;
  return r;
}

}  // namespace

void ResectionOptions::Validate() const {
  BoundsCheck check;
  const_cast<ResectionOptions*>(this)->Map(check);  // Map only reads through a checker
}

std::span<const EnumName<ResectionStatus>> EnumNames(ResectionStatus) { return kStatusNames; }

std::vector<DescriptorMatch> MatchDescriptors(const std::vector<ResectionFeature>& features,
                                              const std::vector<ResectionCandidate>& candidates,
                                              const ResectionOptions& options) {
  std::vector<DescriptorMatch> matches;
  if (features.empty() || candidates.empty()) return matches;
  const std::size_t nf = features.size(), nc = candidates.size();
  constexpr int kNone = std::numeric_limits<int>::max();
  // Nearest and second-nearest candidate per feature; nearest feature per candidate.
  std::vector<int> best_c(nf, -1), best_d(nf, kNone), second_d(nf, kNone);
  std::vector<int> best_f(nc, -1), best_fd(nc, kNone);
  for (std::size_t i = 0; i < nf; ++i) {
    for (std::size_t j = 0; j < nc; ++j) {
      const int d = HammingDistance(features[i].descriptor, candidates[j].descriptor);
      if (d < best_d[i]) {
        second_d[i] = best_d[i];
        best_d[i] = d;
        best_c[i] = static_cast<int>(j);
      } else if (d < second_d[i]) {
        second_d[i] = d;
      }
      if (d < best_fd[j]) {
        best_fd[j] = d;
        best_f[j] = static_cast<int>(i);
      }
    }
  }
  std::vector<bool> used(nc, false);
  for (std::size_t i = 0; i < nf; ++i) {
    const int j = best_c[i];
    if (j < 0 || best_d[i] > options.max_hamming_distance) continue;
    if (second_d[i] != kNone &&
        !(static_cast<double>(best_d[i]) < options.ratio * static_cast<double>(second_d[i]))) {
      continue;
    }
    if (options.mutual_best && best_f[static_cast<std::size_t>(j)] != static_cast<int>(i)) continue;
    if (used[static_cast<std::size_t>(j)]) continue;  // only possible without mutual_best
    used[static_cast<std::size_t>(j)] = true;
    matches.push_back({static_cast<int>(i), j, best_d[i]});
  }
  return matches;
}

bool SelectedBySemantics(const ResectionFeature& feature, const ResectionCandidate& candidate,
                         const ClassMask& valid) {
  if (!ValidLabel(candidate.semantic_class, valid)) return false;
  return feature.label == SemanticClass::kVoid || ValidLabel(feature.label, valid);
}

ResectionResult SolveResection(const std::vector<ResectionFeature>& features,
                               const std::vector<ResectionCandidate>& candidates,
                               const std::vector<DescriptorMatch>& matches,
                               const PinholeRadtan& camera, const ResectionOptions& options) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  object.reserve(matches.size());
  image.reserve(matches.size());
  for (const DescriptorMatch& m : matches) {
    SEMNAV_CHECK(m.feature >= 0 && static_cast<std::size_t>(m.feature) < features.size());
    SEMNAV_CHECK(m.candidate >= 0 && static_cast<std::size_t>(m.candidate) < candidates.size());
    const std::optional<Eigen::Vector3d> ray =
        camera.Unproject(features[static_cast<std::size_t>(m.feature)].pixel);
    if (!ray) continue;
    const Eigen::Vector3d& p = candidates[static_cast<std::size_t>(m.candidate)].position_in_world;
    object.emplace_back(p.x(), p.y(), p.z());
    // The ideal (distortion-free) pixel, so the RANSAC threshold stays in pixels.
    image.emplace_back(camera.fx * ray->x() + camera.cx, camera.fy * ray->y() + camera.cy);
  }
  const int n = static_cast<int>(object.size());
  if (n < options.min_matches) {
    return Fail(ResectionStatus::kTooFewMatches,
                std::to_string(n) + " usable matches, fewer than " +
                    std::to_string(options.min_matches),
                n);
  }

  const cv::Matx33d K(camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0);
  const cv::Mat no_distortion;
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  bool found = false;
  try {
    // RANSAC draws from the calling thread's cv::theRNG(): pin its state for reproducibility.
    cv::theRNG().state = options.ransac_seed;
    found = cv::solvePnPRansac(object, image, K, no_distortion, rvec, tvec, false,
                               options.ransac_iterations,
                               static_cast<float>(options.ransac_threshold_px),
                               options.ransac_confidence, inliers, cv::SOLVEPNP_EPNP);
  } catch (const cv::Exception& e) {
    return Fail(ResectionStatus::kRansacFailed, std::string("solvePnPRansac: ") + e.what(), n);
  }
  if (!found || rvec.empty() || tvec.empty()) {
    return Fail(ResectionStatus::kRansacFailed, "solvePnPRansac found no pose", n);
  }
  if (static_cast<int>(inliers.size()) < options.min_inliers) {
    return Fail(ResectionStatus::kTooFewInliers,
                std::to_string(inliers.size()) + " RANSAC inliers, fewer than " +
                    std::to_string(options.min_inliers),
                n, static_cast<int>(inliers.size()));
  }
  std::vector<cv::Point3d> object_in;
  std::vector<cv::Point2d> image_in;
  for (int k : inliers) {
    object_in.push_back(object[static_cast<std::size_t>(k)]);
    image_in.push_back(image[static_cast<std::size_t>(k)]);
  }
  try {
    cv::solvePnPRefineLM(object_in, image_in, K, no_distortion, rvec, tvec,
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50,
                                          1e-10));
  } catch (const cv::Exception& e) {
    return Fail(ResectionStatus::kRansacFailed, std::string("solvePnPRefineLM: ") + e.what(), n);
  }
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = R_cv.at<double>(r, c);
    t(r) = tvec.at<double>(r);
  }
  if (!R.allFinite() || !t.allFinite()) {
    return Fail(ResectionStatus::kRansacFailed, "PnP gave a non-finite pose", n);
  }

  // Inliers of the refined pose, at the RANSAC threshold.
  int num_inliers = 0;
  double sum_sq = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto& o = object[static_cast<std::size_t>(k)];
    const std::optional<double> e =
        Residual(R, t, Eigen::Vector3d(o.x, o.y, o.z), image[static_cast<std::size_t>(k)], camera);
    if (e && *e <= options.ransac_threshold_px) {
      ++num_inliers;
      sum_sq += *e * *e;
    }
  }
  if (num_inliers < options.min_inliers) {
    return Fail(ResectionStatus::kTooFewInliers,
                std::to_string(num_inliers) + " inliers after refinement, fewer than " +
                    std::to_string(options.min_inliers),
                n, num_inliers);
  }
  ResectionResult result;
  result.status = ResectionStatus::kSolved;
  result.message = "solved";
  result.num_matches = n;
  result.num_inliers = num_inliers;
  const Rigid3d cam_from_world(Eigen::Quaterniond(R).normalized(), t);
  result.world_from_cam = cam_from_world.Inverse();
  result.rms_reprojection_px = std::sqrt(sum_sq / num_inliers);
  return result;
}

FrameResection ResectFrame(const std::vector<ResectionFeature>& features,
                           const std::vector<ResectionCandidate>& candidates,
                           const PinholeRadtan& camera, const ClassMask& valid,
                           const ResectionOptions& options) {
  FrameResection frame;
  frame.matches = MatchDescriptors(features, candidates, options);
  std::vector<DescriptorMatch> selected;
  for (const DescriptorMatch& m : frame.matches) {
    if (SelectedBySemantics(features[static_cast<std::size_t>(m.feature)],
                            candidates[static_cast<std::size_t>(m.candidate)], valid)) {
      selected.push_back(m);
    }
  }
  frame.num_selected_matches = static_cast<int>(selected.size());
  frame.without_selection = SolveResection(features, candidates, frame.matches, camera, options);
  frame.with_selection = SolveResection(features, candidates, selected, camera, options);
  return frame;
}

std::vector<ResectionFeature> ExtractResectionFeatures(const OrbExtractor& extractor,
                                                       const Image8& image, const Image8* labels) {
  if (labels != nullptr) {
    SEMNAV_CHECK_EQ(labels->width, image.width);
    SEMNAV_CHECK_EQ(labels->height, image.height);
  }
  const OrbExtraction extraction = extractor.Extract(image);
  std::vector<ResectionFeature> features;
  features.reserve(extraction.features.size());
  for (const OrbFeature& f : extraction.features) {
    ResectionFeature r;
    r.pixel = f.pixel;
    r.descriptor = f.descriptor;
    if (labels != nullptr) {
      const int x = std::clamp(static_cast<int>(std::lround(f.pixel.x())), 0, labels->width - 1);
      const int y = std::clamp(static_cast<int>(std::lround(f.pixel.y())), 0, labels->height - 1);
      r.label = SemanticClassFromIndex((*labels)(x, y)).value_or(SemanticClass::kVoid);
    }
    features.push_back(r);
  }
  return features;
}

std::optional<std::size_t> NearestKeyframe(const std::vector<MapKeyframe>& keyframes,
                                           const Rigid3d& world_from_cam,
                                           const ResectionOptions& options) {
  const Eigen::Vector3d axis = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  const double cos_max = std::cos(options.max_view_angle_deg * M_PI / 180.0);
  std::optional<std::size_t> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const Rigid3d& k = keyframes[i].world_from_cam;
    const double d = (k.translation - world_from_cam.translation).norm();
    if (d > options.max_keyframe_distance_m || !(d < best_distance)) continue;
    const double cos_angle = axis.dot(k.rotation * Eigen::Vector3d::UnitZ());
    if (cos_angle < cos_max) continue;
    best = i;
    best_distance = d;
  }
  return best;
}

double ResectionError(const Rigid3d& estimated_world_from_cam, const Rigid3d& true_world_from_cam) {
  return (estimated_world_from_cam.translation - true_world_from_cam.translation).norm();
}

ResectionSummary SummarizeResection(const std::vector<ResectionResult>& results,
                                    const std::vector<Rigid3d>& true_world_from_cam) {
  SEMNAV_CHECK_EQ(results.size(), true_world_from_cam.size());
  ResectionSummary s;
  std::vector<double> errors;
  double inliers = 0.0, matches = 0.0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ResectionResult& r = results[i];
    ++s.tried;
    matches += r.num_matches;
    if (r.solved()) {
      ++s.solved;
      inliers += r.num_inliers;
      errors.push_back(ResectionError(r.world_from_cam, true_world_from_cam[i]));
    } else {
      ++s.failed;
      ++s.failures_by_status[static_cast<std::size_t>(r.status)];
    }
  }
  s.error_m = ComputeStats(std::move(errors));
  if (s.solved > 0) s.mean_inliers = inliers / s.solved;
  if (s.tried > 0) s.mean_matches = matches / s.tried;
  return s;
}

}  // namespace semnav::eval
