#pragma once
// Keyed, temporally correlated random fields over an image, each a pure function of
// (stream, pixel, frame): frame k is produced without frames 0..k-1 and at any thread count.
// Used by the segmentation-noise model (docs/segmentation_noise.md "Fields").

#include <cstdint>
#include <vector>

#include "nav/core/random.h"

namespace semnav::sim::internal {

/// Smooth 3-D value noise (lattice values uniform in [0, 1) keyed by (stream, ix, iy, it),
/// quintic interpolation; Perlin, "Improving noise", SIGGRAPH 2002 for the fade curve) with
/// lattice spacing `scale_px` in x and y and `tau_frames` in time, evaluated for one frame.
/// Two frames tau apart are independent; consecutive frames differ by O(1/tau).
class ValueNoiseFrame {
 public:
  /// Precomputes the lattice for `frame` (>= 0) over a width x height image.
  ValueNoiseFrame(const RandomStream& stream, int width, int height, double scale_px,
                  double tau_frames, std::int64_t frame);

  /// The field at pixel centre (x, y), 0 <= x < width, 0 <= y < height, in [0, 1).
  double At(int x, int y) const;

  /// The field of row y (0 <= y < height) at x = 0 .. width - 1 into out[0 .. width): the
  /// same doubles as At(x, y), with the per-column lattice positions shared by the rows.
  void Row(int y, double* out) const;

  /// The image width the field was made for [px].
  int Width() const { return static_cast<int>(columns_.size()); }

 private:
  // Where a pixel column x (or row y) lies on the lattice: cell i, fade weight f in [0, 1].
  struct Axis {
    int i;
    double f;
  };
  Axis YAxis(int y) const;
  double Layer(int layer, Axis x, Axis y) const;

  double scale_px_;
  double offset_x_, offset_y_;   // random lattice origin, so octaves and streams do not align
  double time_fade_;             // interpolation weight of the second time layer
  int nx_ = 0, ny_ = 0;          // lattice points per row / column
  std::vector<double> lattice_;  // [layer][iy][ix]
  std::vector<Axis> columns_;    // lattice cell and fade of each pixel column x
};

/// Two octaves of ValueNoiseFrame (spacing s and s/2, amplitudes 2/3 and 1/3): the blob
/// field whose upper level sets are the error regions.
class BlobFieldFrame {
 public:
  BlobFieldFrame(const RandomStream& stream, int width, int height, double scale_px,
                 double tau_frames, std::int64_t frame);
  /// The field at pixel (x, y) (inside the image), in [0, 1).
  double At(int x, int y) const { return (2.0 * coarse_.At(x, y) + fine_.At(x, y)) / 3.0; }

  /// The field of row y into out[0 .. width) (the same doubles as At); `scratch` holds
  /// width doubles of working space.
  void Row(int y, double* out, double* scratch) const;

 private:
  ValueNoiseFrame coarse_, fine_;
};

/// Cells of a jittered grid (a Voronoi diagram of one random site per grid cell of size
/// cell_px) carrying a uniform number that is piecewise constant in time: each cell redraws
/// it every tau frames, with a random phase per cell so cells change at different frames.
/// Used to give every error region one wrong class that persists.
class CellUniformFrame {
 public:
  CellUniformFrame(const RandomStream& stream, int width, int height, double cell_px,
                   double tau_frames, std::int64_t frame);

  /// The uniform [0, 1) of the cell whose site is nearest to pixel (x, y).
  double At(int x, int y) const;

 private:
  double cell_px_;
  int nx_ = 0, ny_ = 0;  // cells per row / column, with a margin of one on each side
  std::vector<double> site_x_, site_y_, value_;  // per cell [iy][ix]
};

/// A uniform [0, 1) that is piecewise constant in time with segments of tau frames and a
/// random phase per key: the value of `key` at `frame`. Draws `draws` numbers into `out`
/// (the same segment gives the same numbers).
void SegmentUniforms(const RandomStream& stream, std::uint64_t key, double tau_frames,
                     std::int64_t frame, int draws, double* out);

}  // namespace semnav::sim::internal
