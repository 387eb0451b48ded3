#include "sim/segmentation/internal/difficulty.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "nav/core/errors.h"

namespace semnav::sim::internal {

Image8 DifficultyGroups(const DifficultyOptions& options, int width, int height, const Image16& instances,
                        const SegmentationCues& cues) {
  const Image8 *gray = cues.gray, *sun = cues.sun;
  Image8 groups(width, height, 0);
  if (sun && options.shadow_factor > 1.0) {
    // Dark pixels dilated by the radius: a separable min filter on the threshold mask.
    const int r = options.shadow_radius_px;
    Image8 rows(width, height, 0);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        bool dark = false;
        for (int u = std::max(0, x - r); u <= std::min(width - 1, x + r) && !dark; ++u) {
          dark = (*sun)(u, y) <= options.shadow_max_sun;
        }
        rows(x, y) = dark;
      }
    }
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        bool dark = false;
        for (int v = std::max(0, y - r); v <= std::min(height - 1, y + r) && !dark; ++v) dark = rows(x, v);
        if (dark) groups(x, y) |= kShadowBit;
      }
    }
  }
  if (gray && options.exposure_factor > 1.0) {
    const int lo = options.exposure_margin, hi = 255 - options.exposure_margin;
    for (std::size_t i = 0; i < groups.data.size(); ++i) {
      if (gray->data[i] <= lo || gray->data[i] >= hi) groups.data[i] |= kExposureBit;
    }
  }
  if (!instances.empty() && options.small_object_factor > 1.0) {
    std::vector<std::int64_t> area(std::size_t{1} << 16, 0);  // pixels per 16-bit instance id
    for (std::uint16_t id : instances.data) {
      if (id != 0) ++area[id];
    }
    for (std::size_t i = 0; i < groups.data.size(); ++i) {
      const std::uint16_t id = instances.data[i];
      if (id != 0 && area[id] <= options.small_object_max_px) groups.data[i] |= kSmallObjectBit;
    }
  }
  if (cues.blur && options.blur_factor > 1.0) {
    const double min_quarters = 4.0 * options.blur_min_px;
    for (std::size_t i = 0; i < groups.data.size(); ++i) {
      if (cues.blur->data[i] >= min_quarters) groups.data[i] |= kBlurBit;
    }
  }
  if (cues.cover && options.surface_factor > 1.0) {
    for (std::size_t i = 0; i < groups.data.size(); ++i) {
      if (IsHardCover(cues.cover->data[i])) groups.data[i] |= kSurfaceBit;
    }
  }
  return groups;
}

double GroupWeight(const DifficultyOptions& options, std::uint8_t bits) {
  double w = 1.0;
  if (bits & kShadowBit) w *= options.shadow_factor;
  if (bits & kExposureBit) w *= options.exposure_factor;
  if (bits & kSmallObjectBit) w *= options.small_object_factor;
  if (bits & kBlurBit) w *= options.blur_factor;
  if (bits & kSurfaceBit) w *= options.surface_factor;
  return w;
}

std::array<std::int64_t, kNumDifficultyGroups> AllocateByDifficulty(
    const std::array<std::int64_t, kNumDifficultyGroups>& pixels,
    const std::array<std::int64_t, kNumDifficultyGroups>& wrong,
    const std::array<std::int64_t, kNumDifficultyGroups>& available,
    const std::array<double, kNumDifficultyGroups>& weight, std::int64_t budget) {
  std::int64_t capacity = 0;
  for (std::int64_t a : available) capacity += a;
  SEMNAV_CHECK_LE(budget, capacity);
  std::array<double, kNumDifficultyGroups> x{};
  const auto fill = [&](double lambda) {
    double sum = 0.0;
    for (int g = 0; g < kNumDifficultyGroups; ++g) {
      const double want = lambda * weight[g] * static_cast<double>(pixels[g]) - static_cast<double>(wrong[g]);
      x[g] = std::clamp(want, 0.0, static_cast<double>(available[g]));
      sum += x[g];
    }
    return sum;
  };
  // Every group is full at lambda = max_g (wrong_g + available_g) / (weight_g pixels_g).
  double lo = 0.0, hi = 0.0;
  for (int g = 0; g < kNumDifficultyGroups; ++g) {
    if (pixels[g] > 0) {
      hi = std::max(hi, static_cast<double>(wrong[g] + available[g]) / (weight[g] * static_cast<double>(pixels[g])));
    }
  }
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (fill(mid) < static_cast<double>(budget) ? lo : hi) = mid;
  }
  fill(hi);
  std::array<std::int64_t, kNumDifficultyGroups> b{};
  std::int64_t placed = 0;
  for (int g = 0; g < kNumDifficultyGroups; ++g) {
    b[g] = std::min<std::int64_t>(available[g], static_cast<std::int64_t>(std::floor(x[g])));
    placed += b[g];
  }
  // The rest by largest remainder among groups with room (then lower group), then anywhere.
  while (placed < budget) {
    int best = -1;
    for (int g = 0; g < kNumDifficultyGroups; ++g) {
      if (b[g] >= available[g]) continue;
      if (best < 0 || x[g] - static_cast<double>(b[g]) > x[best] - static_cast<double>(b[best])) best = g;
    }
    ++b[best];
    ++placed;
  }
  while (placed > budget) {  // only from rounding x up past the budget: undo the smallest
    int worst = -1;
    for (int g = 0; g < kNumDifficultyGroups; ++g) {
      if (b[g] == 0) continue;
      if (worst < 0 || x[g] - static_cast<double>(b[g]) < x[worst] - static_cast<double>(b[worst])) worst = g;
    }
    --b[worst];
    --placed;
  }
  return b;
}

}  // namespace semnav::sim::internal
