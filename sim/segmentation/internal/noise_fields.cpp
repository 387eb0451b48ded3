#include "sim/segmentation/internal/noise_fields.h"

#include <algorithm>
#include <cmath>

#include "nav/core/errors.h"

namespace semnav::sim::internal {
namespace {

double Fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

std::uint64_t LatticeKey(int ix, int iy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
         static_cast<std::uint32_t>(iy);
}

// Time position of `frame` on a lattice of spacing tau, with a per-stream phase so that the
// lattice times of different fields do not coincide.
double TimeCoordinate(const RandomStream& stream, double tau_frames, std::int64_t frame) {
  SEMNAV_CHECK_GE(frame, 0);
  RandomSequence r = stream.Child("time_origin").At(0);
  return static_cast<double>(frame) / tau_frames + r.Uniform();
}

}  // namespace

ValueNoiseFrame::ValueNoiseFrame(const RandomStream& stream, int width, int height, double scale_px,
                                 double tau_frames, std::int64_t frame)
    : scale_px_(scale_px) {
  SEMNAV_CHECK_GT(scale_px, 0.0);
  SEMNAV_CHECK_GT(tau_frames, 0.0);
  RandomSequence origin = stream.Child("space_origin").At(0);
  offset_x_ = origin.Uniform() * scale_px;
  offset_y_ = origin.Uniform() * scale_px;
  const double t = TimeCoordinate(stream, tau_frames, frame);
  const double t_floor = std::floor(t);
  time_fade_ = Fade(t - t_floor);
  const auto it0 = static_cast<std::uint64_t>(t_floor);
  nx_ = static_cast<int>(std::ceil((width + offset_x_) / scale_px)) + 2;
  ny_ = static_cast<int>(std::ceil((height + offset_y_) / scale_px)) + 2;
  lattice_.resize(static_cast<std::size_t>(2) * nx_ * ny_);
  const RandomStream values = stream.Child("lattice");
  for (int layer = 0; layer < 2; ++layer) {
    for (int iy = 0; iy < ny_; ++iy) {
      for (int ix = 0; ix < nx_; ++ix) {
        RandomSequence r = values.At(LatticeKey(ix, iy), it0 + layer);
        lattice_[(static_cast<std::size_t>(layer) * ny_ + iy) * nx_ + ix] = r.Uniform();
      }
    }
  }
  columns_.resize(static_cast<std::size_t>(std::max(width, 0)));
  for (int x = 0; x < width; ++x) {
    const double u = (x + 0.5 + offset_x_) / scale_px_;
    const int ix = static_cast<int>(u);  // u >= 0
    columns_[x] = {ix, Fade(u - ix)};
  }
}

ValueNoiseFrame::Axis ValueNoiseFrame::YAxis(int y) const {
  const double v = (y + 0.5 + offset_y_) / scale_px_;
  const int iy = static_cast<int>(v);  // v >= 0
  return {iy, Fade(v - iy)};
}

double ValueNoiseFrame::Layer(int layer, Axis x, Axis y) const {
  const int ix = x.i;
  const double* row0 = &lattice_[(static_cast<std::size_t>(layer) * ny_ + y.i) * nx_];
  const double* row1 = row0 + nx_;
  const double a = row0[ix] + (row0[ix + 1] - row0[ix]) * x.f;
  const double b = row1[ix] + (row1[ix + 1] - row1[ix]) * x.f;
  return a + (b - a) * y.f;
}

double ValueNoiseFrame::At(int x, int y) const {
  SEMNAV_CHECK(x >= 0 && static_cast<std::size_t>(x) < columns_.size());
  const Axis ax = columns_[x], ay = YAxis(y);
  const double l0 = Layer(0, ax, ay), l1 = Layer(1, ax, ay);
  return l0 + (l1 - l0) * time_fade_;
}

void ValueNoiseFrame::Row(int y, double* out) const {
  // The arithmetic of At() per pixel (so the same doubles), with the lattice values and their
  // differences hoisted out of each run of columns in one lattice cell.
  const Axis ay = YAxis(y);
  const double fy = ay.f, ft = time_fade_;
  const double* p00 = &lattice_[static_cast<std::size_t>(ay.i) * nx_];  // layer 0, row iy
  const double* p01 = p00 + nx_;                                        // layer 0, row iy + 1
  const double* p10 = p00 + static_cast<std::size_t>(ny_) * nx_;        // layer 1, row iy
  const double* p11 = p10 + nx_;                                        // layer 1, row iy + 1
  const int width = Width();
  for (int x = 0; x < width;) {
    const int ix = columns_[x].i;
    int end = x + 1;
    while (end < width && columns_[end].i == ix) ++end;
    const double c00 = p00[ix], d00 = p00[ix + 1] - p00[ix];
    const double c01 = p01[ix], d01 = p01[ix + 1] - p01[ix];
    const double c10 = p10[ix], d10 = p10[ix + 1] - p10[ix];
    const double c11 = p11[ix], d11 = p11[ix + 1] - p11[ix];
    for (; x < end; ++x) {
      const double fx = columns_[x].f;
      const double a0 = c00 + d00 * fx, b0 = c01 + d01 * fx;
      const double l0 = a0 + (b0 - a0) * fy;
      const double a1 = c10 + d10 * fx, b1 = c11 + d11 * fx;
      const double l1 = a1 + (b1 - a1) * fy;
      out[x] = l0 + (l1 - l0) * ft;
    }
  }
}

BlobFieldFrame::BlobFieldFrame(const RandomStream& stream, int width, int height, double scale_px,
                               double tau_frames, std::int64_t frame)
    : coarse_(stream.Child("coarse"), width, height, scale_px, tau_frames, frame),
      fine_(stream.Child("fine"), width, height, 0.5 * scale_px, tau_frames, frame) {}

void BlobFieldFrame::Row(int y, double* out, double* scratch) const {
  coarse_.Row(y, out);
  fine_.Row(y, scratch);
  const int width = coarse_.Width();
  for (int x = 0; x < width; ++x) out[x] = (2.0 * out[x] + scratch[x]) / 3.0;
}

CellUniformFrame::CellUniformFrame(const RandomStream& stream, int width, int height,
                                   double cell_px, double tau_frames, std::int64_t frame)
    : cell_px_(cell_px) {
  SEMNAV_CHECK_GT(cell_px, 0.0);
  nx_ = static_cast<int>(std::ceil(width / cell_px)) + 2;
  ny_ = static_cast<int>(std::ceil(height / cell_px)) + 2;
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_;
  site_x_.resize(n);
  site_y_.resize(n);
  value_.resize(n);
  const RandomStream sites = stream.Child("sites");
  const RandomStream values = stream.Child("values");
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * nx_ + ix;
      // Cell (ix, iy) covers [(ix - 1) s, ix s) x [(iy - 1) s, iy s): one cell of margin.
      RandomSequence r = sites.At(LatticeKey(ix, iy));
      site_x_[i] = (ix - 1 + r.Uniform()) * cell_px;
      site_y_[i] = (iy - 1 + r.Uniform()) * cell_px;
      SegmentUniforms(values, LatticeKey(ix, iy), tau_frames, frame, 1, &value_[i]);
    }
  }
}

double CellUniformFrame::At(int x, int y) const {
  const double px = x + 0.5, py = y + 0.5;
  const int cx = static_cast<int>(px / cell_px_) + 1;
  const int cy = static_cast<int>(py / cell_px_) + 1;
  double best = INFINITY;
  std::size_t best_i = 0;
  for (int iy = cy - 1; iy <= cy + 1; ++iy) {
    for (int ix = cx - 1; ix <= cx + 1; ++ix) {
      if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) continue;
      const std::size_t i = static_cast<std::size_t>(iy) * nx_ + ix;
      const double dx = site_x_[i] - px, dy = site_y_[i] - py;
      const double d2 = dx * dx + dy * dy;
      if (d2 < best) {
        best = d2;
        best_i = i;
      }
    }
  }
  return value_[best_i];
}

void SegmentUniforms(const RandomStream& stream, std::uint64_t key, double tau_frames,
                     std::int64_t frame, int draws, double* out) {
  SEMNAV_CHECK_GE(frame, 0);
  SEMNAV_CHECK_GT(tau_frames, 0.0);
  RandomSequence phase = stream.Child("phase").At(key);
  const double t = static_cast<double>(frame) / tau_frames + phase.Uniform();
  const auto segment = static_cast<std::uint64_t>(std::floor(t));
  RandomSequence r = stream.At(key, segment);
  for (int i = 0; i < draws; ++i) out[i] = r.Uniform();
}

}  // namespace semnav::sim::internal
