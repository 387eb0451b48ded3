#include "nav/tracking/orb_extractor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "cv_image.h"
#include "nav/core/errors.h"
#include "nav/core/random.h"

namespace semnav {
namespace {

constexpr int kHalfPatch = 15;        // intensity-centroid disc radius [px]
constexpr double kPatternRadius = 13.0;  // sampling points lie in this disc [px]
constexpr int kNumPairs = 256;

struct Corner {
  int x = 0, y = 0;  // level coordinates [px]
  float response = 0.0f;
};

struct QuadNode {
  double x0, y0, x1, y1;
  std::vector<int> corners;  // indices into the level's corner list
};

// Splits `node` into four children, appending the non-empty ones to `out`.
void SplitNode(const QuadNode& node, const std::vector<Corner>& corners,
               std::vector<QuadNode>& out) {
  const double mx = 0.5 * (node.x0 + node.x1), my = 0.5 * (node.y0 + node.y1);
  QuadNode child[4] = {{node.x0, node.y0, mx, my, {}},
                       {mx, node.y0, node.x1, my, {}},
                       {node.x0, my, mx, node.y1, {}},
                       {mx, my, node.x1, node.y1, {}}};
  for (int idx : node.corners) {
    const Corner& c = corners[idx];
    const int k = (c.x >= mx ? 1 : 0) + (c.y >= my ? 2 : 0);
    child[k].corners.push_back(idx);
  }
  for (QuadNode& c : child) {
    if (!c.corners.empty()) out.push_back(std::move(c));
  }
}

bool Splittable(const QuadNode& n) { return n.corners.size() > 1 && n.x1 - n.x0 > 1.0; }

// ORB-SLAM2's DistributeOctTree: split until the leaves reach the budget, then keep the
// strongest corner of each leaf. Deterministic: nodes are processed in creation order and
// ties keep the first corner.
std::vector<int> DistributeQuadtree(const std::vector<Corner>& corners, double min_x,
                                    double max_x, double min_y, double max_y, int budget) {
  if (corners.empty() || budget <= 0) return {};
  const double w = max_x - min_x, h = max_y - min_y;
  const int num_roots = std::max(1, static_cast<int>(std::lround(w / h)));
  const double root_w = w / num_roots;
  std::vector<QuadNode> nodes;
  for (int r = 0; r < num_roots; ++r) {
    nodes.push_back({min_x + r * root_w, min_y, min_x + (r + 1) * root_w, max_y, {}});
  }
  for (int i = 0; i < static_cast<int>(corners.size()); ++i) {
    const int r = std::clamp(static_cast<int>((corners[i].x - min_x) / root_w), 0, num_roots - 1);
    nodes[r].corners.push_back(i);
  }
  std::erase_if(nodes, [](const QuadNode& n) { return n.corners.empty(); });

  while (static_cast<int>(nodes.size()) < budget) {
    int num_splittable = 0;
    for (const QuadNode& n : nodes) num_splittable += Splittable(n);
    if (num_splittable == 0) break;
    if (static_cast<int>(nodes.size()) + 3 * num_splittable <= budget) {
      std::vector<QuadNode> next;
      next.reserve(nodes.size() + 3 * num_splittable);
      for (QuadNode& n : nodes) {
        if (Splittable(n)) {
          SplitNode(n, corners, next);
        } else {
          next.push_back(std::move(n));
        }
      }
      nodes = std::move(next);
      continue;
    }
    // Close to the budget: split the most populated nodes first, one at a time.
    std::vector<int> order(nodes.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return nodes[a].corners.size() > nodes[b].corners.size();
    });
    std::vector<QuadNode> added;
    std::vector<bool> split(nodes.size(), false);
    int count = static_cast<int>(nodes.size());
    for (int idx : order) {
      if (count >= budget || !Splittable(nodes[idx])) break;
      const std::size_t before = added.size();
      SplitNode(nodes[idx], corners, added);
      split[idx] = true;
      count += static_cast<int>(added.size() - before) - 1;
    }
    std::vector<QuadNode> next;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!split[i]) next.push_back(std::move(nodes[i]));
    }
    for (QuadNode& n : added) next.push_back(std::move(n));
    const bool progressed = next.size() > nodes.size();
    nodes = std::move(next);
    if (!progressed) break;
  }

  std::vector<int> kept;
  kept.reserve(nodes.size());
  for (const QuadNode& n : nodes) {
    int best = n.corners.front();
    for (int idx : n.corners) {
      if (corners[idx].response > corners[best].response) best = idx;
    }
    kept.push_back(best);
  }
  if (static_cast<int>(kept.size()) > budget) {
    std::stable_sort(kept.begin(), kept.end(), [&](int a, int b) {
      return corners[a].response > corners[b].response;
    });
    kept.resize(budget);
  }
  return kept;
}

double IntensityCentroidAngleDeg(const cv::Mat& level, int x, int y,
                                 const std::vector<int>& umax) {
  double m01 = 0.0, m10 = 0.0;
  for (int v = -kHalfPatch; v <= kHalfPatch; ++v) {
    const int d = umax[std::abs(v)];
    const std::uint8_t* row = level.ptr<std::uint8_t>(y + v);
    for (int u = -d; u <= d; ++u) {
      const double value = row[x + u];
      m10 += u * value;
      m01 += v * value;
    }
  }
  double angle = std::atan2(m01, m10) * 180.0 / M_PI;
  if (angle < 0.0) angle += 360.0;
  if (angle >= 360.0) angle -= 360.0;
  return angle;
}

}  // namespace

void OrbExtractorOptions::Validate() const {
  if (min_fast_threshold > initial_fast_threshold) {
    throw InputError("orb options: min_fast_threshold (" + std::to_string(min_fast_threshold) +
                     ") must not exceed initial_fast_threshold (" +
                     std::to_string(initial_fast_threshold) + ")");
  }
}

int HammingDistance(const OrbDescriptor& a, const OrbDescriptor& b) {
  int d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d += std::popcount(static_cast<unsigned>(a[i] ^ b[i]));
  }
  return d;
}

struct OrbExtractor::Impl {
  OrbExtractorOptions options;
  std::vector<int> budget;                 // per level
  std::vector<double> scale;               // nominal scale factor^i
  std::vector<std::array<double, 4>> pattern;  // (x1, y1, x2, y2) per pair, level pixels
  std::vector<int> umax;                   // half-width of the centroid disc per row
};

OrbExtractor::OrbExtractor(const OrbExtractorOptions& options) : impl_(std::make_unique<Impl>()) {
  options.Validate();
  Impl& m = *impl_;
  m.options = options;
  const int levels = options.num_levels;
  m.scale.resize(levels);
  for (int i = 0; i < levels; ++i) m.scale[i] = std::pow(options.scale_factor, i);
  const double f = 1.0 / options.scale_factor;
  double desired = options.num_features * (1.0 - f) / (1.0 - std::pow(f, levels));
  int sum = 0;
  m.budget.resize(levels);
  for (int i = 0; i < levels - 1; ++i) {
    m.budget[i] = static_cast<int>(std::lround(desired));
    sum += m.budget[i];
    desired *= f;
  }
  m.budget[levels - 1] = std::max(options.num_features - sum, 0);

  // BRIEF sampling G II (Calonder et al. 2010): both points i.i.d. isotropic Gaussian with
  // sigma = S / 5 for the patch size S = 31, kept inside the pattern disc.
  RandomStream stream(options.pattern_seed, "nav/tracking/orb_pattern");
  const double sigma = 31.0 / 5.0;
  for (int k = 0; k < kNumPairs; ++k) {
    RandomSequence r = stream.At(k);
    std::array<double, 4> pair{};
    for (int p = 0; p < 2; ++p) {
      double x = 0.0, y = 0.0;
      do {
        x = r.Normal(0.0, sigma);
        y = r.Normal(0.0, sigma);
      } while (x * x + y * y > kPatternRadius * kPatternRadius);
      pair[2 * p] = x;
      pair[2 * p + 1] = y;
    }
    m.pattern.push_back(pair);
  }
  m.umax.resize(kHalfPatch + 1);
  for (int v = 0; v <= kHalfPatch; ++v) {
    m.umax[v] = static_cast<int>(std::floor(std::sqrt(kHalfPatch * kHalfPatch - v * v + 0.5)));
  }
}

OrbExtractor::~OrbExtractor() = default;
OrbExtractor::OrbExtractor(OrbExtractor&&) noexcept = default;
OrbExtractor& OrbExtractor::operator=(OrbExtractor&&) noexcept = default;

const OrbExtractorOptions& OrbExtractor::options() const { return impl_->options; }

OrbExtraction OrbExtractor::Extract(const Image8& image) const {
  return Extract(image, [](const std::vector<OrbFeature>& detected) {
    std::vector<int> all(detected.size());
    std::iota(all.begin(), all.end(), 0);
    return all;
  });
}

OrbExtraction OrbExtractor::Extract(const Image8& image, const FeatureSelector& select) const {
  const Impl& m = *impl_;
  const OrbExtractorOptions& o = m.options;
  OrbExtraction out;
  out.budget_per_level = m.budget;
  out.features_per_level.assign(o.num_levels, 0);
  if (image.empty()) return out;

  std::vector<cv::Mat> pyramid(o.num_levels);
  pyramid[0] = tracking_internal::CvView(image);
  for (int i = 1; i < o.num_levels; ++i) {
    const cv::Size size(static_cast<int>(std::lround(image.width / m.scale[i])),
                        static_cast<int>(std::lround(image.height / m.scale[i])));
    if (size.width < 1 || size.height < 1) break;
    cv::resize(pyramid[i - 1], pyramid[i], size, 0, 0, cv::INTER_LINEAR);
  }

  // Steps 1-4: corners kept by the quadtree, level by level.
  std::vector<OrbFeature> detected;
  std::vector<Corner> detected_corners;  // level coordinates of each detected feature
  const int edge = o.edge_threshold_px;
  const int cell = o.cell_size_px;
  for (int level = 0; level < o.num_levels; ++level) {
    const cv::Mat& img = pyramid[level];
    if (img.empty()) break;
    // FAST needs a 3-px ring: the search windows start 3 px inside the border so corners lie
    // at least edge_threshold_px from the level's edges (ORB-SLAM2's minBorder = EDGE - 3).
    const int min_border_x = edge - 3, min_border_y = edge - 3;
    const int max_border_x = img.cols - edge + 3, max_border_y = img.rows - edge + 3;
    const int w = max_border_x - min_border_x, h = max_border_y - min_border_y;
    if (w <= 6 || h <= 6) continue;
    const int num_cols = std::max(1, w / cell), num_rows = std::max(1, h / cell);
    const int cell_w = (w + num_cols - 1) / num_cols, cell_h = (h + num_rows - 1) / num_rows;

    std::vector<Corner> corners;
    std::vector<cv::KeyPoint> found;
    for (int r = 0; r < num_rows; ++r) {
      const int y0 = min_border_y + r * cell_h;
      if (y0 >= max_border_y - 3) continue;
      const int y1 = std::min(y0 + cell_h + 6, max_border_y);
      for (int c = 0; c < num_cols; ++c) {
        const int x0 = min_border_x + c * cell_w;
        if (x0 >= max_border_x - 6) continue;
        const int x1 = std::min(x0 + cell_w + 6, max_border_x);
        const cv::Mat window = img(cv::Range(y0, y1), cv::Range(x0, x1));
        found.clear();
        cv::FAST(window, found, o.initial_fast_threshold, true);
        if (found.empty() && o.min_fast_threshold < o.initial_fast_threshold) {
          ++out.num_fallback_cells;
          cv::FAST(window, found, o.min_fast_threshold, true);
        }
        for (const cv::KeyPoint& kp : found) {
          corners.push_back({x0 + static_cast<int>(std::lround(kp.pt.x)),
                             y0 + static_cast<int>(std::lround(kp.pt.y)), kp.response});
        }
      }
    }
    out.num_corners += static_cast<int>(corners.size());
    const std::vector<int> kept = DistributeQuadtree(
        corners, min_border_x, max_border_x, min_border_y, max_border_y, m.budget[level]);
    const double sx = static_cast<double>(image.width) / img.cols;
    const double sy = static_cast<double>(image.height) / img.rows;
    for (int idx : kept) {
      const Corner& c = corners[idx];
      OrbFeature f;
      f.level = level;
      f.pixel = Eigen::Vector2d((c.x + 0.5) * sx - 0.5, (c.y + 0.5) * sy - 0.5);
      f.size_px = 31.0 * m.scale[level];
      f.response = c.response;
      detected.push_back(f);
      detected_corners.push_back(c);
    }
  }

  // Step 5 for the selected features only; each level is smoothed the first time one of its
  // features is described.
  const std::vector<int> selected = select(detected);
  std::vector<bool> taken(detected.size(), false);
  std::vector<cv::Mat> blurred(pyramid.size());
  out.features.reserve(selected.size());
  for (int idx : selected) {
    SEMNAV_CHECK_GE(idx, 0);
    SEMNAV_CHECK_LT(static_cast<std::size_t>(idx), detected.size());
    SEMNAV_CHECK(!taken[static_cast<std::size_t>(idx)]);
    taken[static_cast<std::size_t>(idx)] = true;
    OrbFeature f = detected[static_cast<std::size_t>(idx)];
    const Corner& c = detected_corners[static_cast<std::size_t>(idx)];
    const cv::Mat& img = pyramid[static_cast<std::size_t>(f.level)];
    cv::Mat& smooth = blurred[static_cast<std::size_t>(f.level)];
    if (smooth.empty()) {
      cv::GaussianBlur(img, smooth, cv::Size(7, 7), 2.0, 2.0, cv::BORDER_REFLECT_101);
    }
    f.angle_deg = IntensityCentroidAngleDeg(img, c.x, c.y, m.umax);
    const double a = f.angle_deg * M_PI / 180.0;
    const double ca = std::cos(a), sa = std::sin(a);
    const auto sample = [&](double px, double py) {
      const int u = c.x + static_cast<int>(std::lround(ca * px - sa * py));
      const int v = c.y + static_cast<int>(std::lround(sa * px + ca * py));
      return smooth.at<std::uint8_t>(v, u);
    };
    for (int k = 0; k < kNumPairs; ++k) {
      const std::array<double, 4>& p = m.pattern[k];
      if (sample(p[0], p[1]) < sample(p[2], p[3])) {
        f.descriptor[k / 8] |= static_cast<std::uint8_t>(1u << (k % 8));
      }
    }
    ++out.features_per_level[static_cast<std::size_t>(f.level)];
    out.features.push_back(f);
  }
  return out;
}

}  // namespace semnav
