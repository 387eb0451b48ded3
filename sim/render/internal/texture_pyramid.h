#pragma once
// A base-colour texture prepared for a grayscale renderer: sRGB decoded to linear (IEC
// 61966-2-1 EOTF), reduced to Rec. 709 luminance, and a mip pyramid of 2x2 box averages
// built once at scene load. Sampling is trilinear: bilinear within the two levels around the
// footprint's level of detail, blended linearly (Williams, "Pyramidal Parametrics", 1983).

#include <vector>

#include "sim/scene/scene.h"

namespace semnav::sim::internal {

class TexturePyramid {
 public:
  /// Decodes and builds the pyramid; throws InputError naming the texture when its pixel
  /// buffer does not match width * height * channels or a dimension is not positive.
  explicit TexturePyramid(const Texture& texture);

  /// Linear luminance at texture coordinates (u, v) (glTF: v = 0 is the top row) for a
  /// footprint of `footprint_texels` level-0 texels per pixel; wrap modes per axis.
  /// Equal to Fetch of the Locate of the same arguments.
  float Sample(float u, float v, float footprint_texels) const;

  /// The texels and weights of one trilinear lookup. Sample() in two halves, so that a
  /// renderer can locate the lookups of a whole ray packet (which prefetches their texels),
  /// do other work while the cache lines arrive, then fetch: texture reads are cache misses
  /// on long dependency chains otherwise.
  struct Lookup {
    const float* texel[8];  // finer level (x0,y0) (x1,y0) (x0,y1) (x1,y1), then coarser level
    float ax[2], ay[2];     // bilinear weights of x1 and y1 per level
    float blend;            // weight of the coarser level; 0 = the finer level alone
  };
  /// Computes a lookup into `out` and prefetches its texels; the pyramid must outlive it.
  void Locate(float u, float v, float footprint_texels, Lookup& out) const;
  /// The same for a level of detail log2(footprint_texels) given directly (>= 0; values at
  /// or past the last level select the last level).
  void LocateLod(float u, float v, float lod, Lookup& out) const;
  /// The luminance of a located lookup.
  static float Fetch(const Lookup& lookup) {
    const auto bilinear = [&](int l) {
      const float* const* t = &lookup.texel[4 * l];
      const float top = *t[0] + lookup.ax[l] * (*t[1] - *t[0]);
      const float bottom = *t[2] + lookup.ax[l] * (*t[3] - *t[2]);
      return top + lookup.ay[l] * (bottom - top);
    };
    const float s0 = bilinear(0);
    if (lookup.blend == 0.0f) return s0;
    return s0 + lookup.blend * (bilinear(1) - s0);
  }

  int width() const { return levels_.front().width; }
  int height() const { return levels_.front().height; }
  int num_levels() const { return static_cast<int>(levels_.size()); }
  /// Texel (x, y) of a level, for tests.
  float Texel(int level, int x, int y) const {
    const Level& l = levels_[level];
    return l.texels[static_cast<std::size_t>(y) * l.width + x];
  }

 private:
  struct Level {
    int width = 0;
    int height = 0;
    // width - 1 / height - 1 when that dimension is a power of two and wraps with kRepeat
    // (wrapping is then a bit mask, not a division); -1 otherwise.
    int mask_x = -1;
    int mask_y = -1;
    std::vector<float> texels;
  };
  // Texel pointers (x0,y0) (x1,y0) (x0,y1) (x1,y1) and weights of a bilinear lookup.
  void LocateLevel(const Level& level, float u, float v, const float** texel, float& ax,
                   float& ay) const;
  void SetMasks(Level& level) const;

  std::vector<Level> levels_;
  TextureWrap wrap_u_;
  TextureWrap wrap_v_;
};

/// sRGB-encoded 8-bit value to linear [0, 1] (exact EOTF, table lookup).
float SrgbToLinear(std::uint8_t value);

}  // namespace semnav::sim::internal
