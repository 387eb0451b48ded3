#pragma once
// PNG encoding to memory with OpenImageIO, shared by the scene generator (textures) and the
// frame writer of sim/render (images, labels, instance ids). The bytes are a pure function of
// the pixels and the options: fixed zlib level, no time stamp.

#include <cstdint>
#include <vector>

namespace semnav::scenes {

/// How EncodePng writes a PNG.
struct PngEncodeOptions {
  int compression_level = 6;  // zlib level 0 (stored) .. 9 (smallest); "png:compressionLevel"
  // true: the samples are tagged as linear data ("oiio:ColorSpace" = "Linear"), for values
  // that are not colours (labels, ids); false: no colour-space attribute is set.
  bool linear = false;
};

/// Encodes an 8-bit image of `channels` (1..4) interleaved channels, row-major, first row =
/// top, as PNG. Throws InternalError (a programmer or installation error) for a size or
/// channel count out of range or when OpenImageIO fails.
std::vector<std::uint8_t> EncodePng(int width, int height, int channels,
                                    const std::uint8_t* pixels, const PngEncodeOptions& options);

/// The same for a 16-bit image (native-endian samples; PNG stores them big-endian).
std::vector<std::uint8_t> EncodePng(int width, int height, int channels,
                                    const std::uint16_t* pixels, const PngEncodeOptions& options);

}  // namespace semnav::scenes
