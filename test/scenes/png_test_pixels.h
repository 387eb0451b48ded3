#pragma once
// Test images for the PNG codec tests (png_encode_test.cpp, png_decode_test.cpp).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "scenes/png_encode.h"

namespace semnav::scenes {

// Deterministic pixels with flat runs, ramps, edges and noise, so every filter branch (left,
// up, up-left predictors, wrap-around of the byte arithmetic) is exercised.
template <typename T>
inline std::vector<T> TestPixels(int width, int height, int channels, std::uint32_t max_value) {
  std::vector<T> pixels(static_cast<std::size_t>(width) * height * channels);
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    const std::size_t x = (i / channels) % width, y = i / channels / width;
    std::uint32_t v = 0;
    if (y % 4 == 0) v = static_cast<std::uint32_t>(x * 37 + y);          // ramp
    else if (y % 4 == 1) v = (x < static_cast<std::size_t>(width) / 2) ? 0 : max_value;  // edge
    else if (y % 4 == 2) v = state >> 8;                                  // noise
    else v = 7;                                                           // flat
    pixels[i] = static_cast<T>(v % (max_value + 1));
  }
  return pixels;
}

inline const PngFilter kFilters[] = {PngFilter::kNone, PngFilter::kSub, PngFilter::kUp,
                                     PngFilter::kAverage, PngFilter::kPaeth, PngFilter::kAdaptive};

}  // namespace semnav::scenes
