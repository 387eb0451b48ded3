#pragma once
// ORB features (Rublee et al., ICCV 2011) extracted the way ORB-SLAM2's ORBextractor does
// (Mur-Artal & Tardos, TRO 2017), with the configuration of Murali et al. 2017 s IV-A:
// 2000 features, scale factor 1.2, 8 pyramid levels, FAST threshold 12 with a fallback to 7.
//
//  1. Pyramid: level i is level i-1 resized (bilinear) to round(W / 1.2^i) x round(H / 1.2^i).
//  2. Budget: level i gets N (1 - f) f^i / (1 - f^L) features, f = 1 / scale factor (the
//     last level gets the remainder), so finer levels get more.
//  3. FAST-9 on a grid of cell_size_px cells inside an edge_threshold_px border, with
//     non-maximum suppression; a cell where the initial threshold finds no corner is searched
//     again with the minimum threshold (low-contrast regions still get features).
//  4. A quadtree over the level's corners is split until it has as many non-empty leaves as
//     the budget; each leaf keeps its strongest corner (spreads features over the image).
//  5. Orientation by the intensity centroid in a radius-15 disc; a steered binary
//     descriptor (256 intensity comparisons of a Gaussian-smoothed patch, BRIEF G II
//     sampling drawn once from a keyed random stream, rotated by the orientation).
// Coordinates are returned in level-0 pixels (pixel centres at integers, as PinholeRadtan),
// mapped exactly through the resize: x0 = (x_i + 0.5) W / W_i - 0.5.
// Deterministic: single-threaded, no clock, no global RNG.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "nav/core/config.h"
#include "nav/core/image.h"

namespace semnav {

/// Options of the ORB extractor; defaults are the paper's ORB-SLAM2 configuration.
struct OrbExtractorOptions {
  int num_features = 2000;         // total over all levels [-]
  double scale_factor = 1.2;       // pyramid scale step [-]
  int num_levels = 8;              // pyramid levels [-]
  int initial_fast_threshold = 12; // FAST intensity threshold [grey levels]
  int min_fast_threshold = 7;      // fallback threshold in cells without corners [grey levels]
  int cell_size_px = 30;           // FAST grid cell size at every level [px]
  int edge_threshold_px = 19;      // border without features at every level [px]
  std::uint64_t pattern_seed = 2011;  // seed of the descriptor's sampling pattern [-]

  template <typename Io>
  void Map(Io& io) {
    io("num_features", num_features, Bounds::Closed(1, 100000));
    io("scale_factor", scale_factor, Bounds{1.0, 4.0, true, false});
    io("num_levels", num_levels, Bounds::Closed(1, 16));
    io("initial_fast_threshold", initial_fast_threshold, Bounds::Closed(1, 254));
    io("min_fast_threshold", min_fast_threshold, Bounds::Closed(1, 254));
    io("cell_size_px", cell_size_px, Bounds::Closed(8, 1024));
    io("edge_threshold_px", edge_threshold_px, Bounds::Closed(19, 256));
    io("pattern_seed", pattern_seed);
  }

  /// min_fast_threshold <= initial_fast_threshold. Throws InputError naming the fields.
  void Validate() const;
};

/// 256-bit binary descriptor, compared with HammingDistance.
using OrbDescriptor = std::array<std::uint8_t, 32>;

/// Number of differing bits, 0..256.
int HammingDistance(const OrbDescriptor& a, const OrbDescriptor& b);

/// One ORB feature.
struct OrbFeature {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // level-0 image coordinates [px]
  int level = 0;                                    // pyramid level it was found at [-]
  double size_px = 31.0;     // patch diameter in level-0 pixels (31 scale^level) [px]
  double angle_deg = 0.0;    // orientation of the intensity centroid, [0, 360) [deg]
  double response = 0.0;     // FAST score [grey levels]
  OrbDescriptor descriptor{};
};

/// What one extraction found, with its diagnostics.
struct OrbExtraction {
  std::vector<OrbFeature> features;           // level by level, quadtree order within a level
  std::vector<int> features_per_level;        // kept per level [-]
  std::vector<int> budget_per_level;          // asked per level [-]
  int num_fallback_cells = 0;  // cells searched again with min_fast_threshold (all levels) [-]
  int num_corners = 0;         // FAST corners before the quadtree (all levels) [-]
};

/// The extractor: holds the precomputed budgets and sampling pattern. Thread-compatible
/// (Extract is const and may run concurrently on different images).
class OrbExtractor {
 public:
  /// Validates the options (InputError).
  explicit OrbExtractor(const OrbExtractorOptions& options);
  ~OrbExtractor();
  OrbExtractor(OrbExtractor&&) noexcept;
  OrbExtractor& operator=(OrbExtractor&&) noexcept;

  /// Features of one 8-bit grayscale image. Images smaller than twice the edge threshold
  /// give no features (not an error).
  OrbExtraction Extract(const Image8& image) const;

  /// Chooses, from the features detected by steps 1-4 (Extract's order; angle_deg and
  /// descriptor not yet computed: 0), the indices of those to describe, each at most once.
  using FeatureSelector = std::function<std::vector<int>(const std::vector<OrbFeature>& detected)>;

  /// Extract with a selection between detection (steps 1-4, unchanged) and description
  /// (step 5): only the features `select` returns are oriented and described, and
  /// OrbExtraction::features holds them in the order returned (features_per_level counts
  /// them; num_corners and num_fallback_cells are the detection's). Selecting every index in
  /// order gives exactly Extract(image). For callers that keep a few of the features (the
  /// tracker starts tracks only in free image regions). An index out of range or repeated is
  /// a programmer error (InternalError).
  OrbExtraction Extract(const Image8& image, const FeatureSelector& select) const;

  const OrbExtractorOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semnav
