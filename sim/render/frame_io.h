#pragma once
// Encoding and writing of rendered frames with OpenImageIO (writer side only: NOTES.md
// "Untrusted input"). Images are encoded in memory and written with WriteFileAtomic, so a
// crash never leaves a half-written file. Output is deterministic: fixed PNG compression
// level, and EXR files carry a fixed DateTime attribute (OIIO otherwise stamps the clock).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "nav/core/image.h"
#include "sim/render/renderer.h"

namespace semnav::sim {

/// PNG bytes of an 8-bit image with 1 (grey) or 3 (RGB) interleaved channels (scenes::EncodePng,
/// zlib level 1, tagged linear). Throws InternalError when encoding fails.
std::string EncodePng8(int width, int height, int channels, const std::uint8_t* pixels);
/// PNG bytes of a 16-bit grey image, encoded like EncodePng8.
std::string EncodePng16(const Image16& image);
/// OpenEXR bytes of a float image (one channel "Z", ZIP compression, fixed DateTime).
std::string EncodeExrDepth(const ImageF& depth_m);

/// Writes image.png, labels.png, labels_color.png (CamVid palette), depth.exr and
/// instance.png (16-bit) of a frame into `folder` (created if missing). Throws InputError
/// when a file cannot be written, InternalError when encoding fails.
void WriteFrame(const std::filesystem::path& folder, const RenderedFrame& frame);

}  // namespace semnav::sim
