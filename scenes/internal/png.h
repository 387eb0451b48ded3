#pragma once
// The scene generator's PNG policy for textures and the top-down map: zlib level 6 (textures
// are written once per scene, so size matters more than encoding time), no colour-space
// attribute. The encoder itself is the shared scenes/png_encode.h.

#include <cstdint>
#include <vector>

namespace semnav::scenes::internal {

/// Encodes an 8-bit image (`channels` 1..4 interleaved, row-major, first row = top) as PNG at
/// zlib level 6 (scenes::EncodePng). Throws InternalError if OpenImageIO fails.
std::vector<std::uint8_t> EncodePng(int width, int height, int channels,
                                    const std::uint8_t* pixels);

}  // namespace semnav::scenes::internal
