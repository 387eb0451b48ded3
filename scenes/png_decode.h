#pragma once
// PNG decoding from memory for the images a drive is made of: one-channel (grey) 8- or 16-bit
// PNGs without interlacing, which is what scenes::EncodePng writes for frames, labels and ids.
// libdeflate inflates the image data; the container (signature, chunks with their CRC-32,
// IHDR, IDAT, IEND) and the row filters are read here (PNG specification, 2nd edition,
// W3C/ISO 15948). For other PNGs (colour, palette, interlaced, other depths) ReadPngHeader says
// so and the caller uses a general decoder.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace semnav::scenes {

/// The IHDR of a PNG (PNG spec section 11.2.2).
struct PngHeader {
  int width = 0;
  int height = 0;
  int bit_depth = 0;   // 1, 2, 4, 8 or 16
  int colour_type = 0; // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
  int interlace = 0;   // 0 none, 1 Adam7

  /// Whether DecodeGreyPng decodes it: colour type 0, bit depth 8 or 16, no interlace.
  bool IsPlainGrey() const { return colour_type == 0 && (bit_depth == 8 || bit_depth == 16) && interlace == 0; }
};

/// The header of the PNG `png`. Throws InputError naming `source` when the bytes do not start
/// with the PNG signature and a well-formed IHDR chunk (length 13, CRC, sizes 1..2^31-1, a
/// bit depth and colour type the spec allows together, compression and filter method 0).
PngHeader ReadPngHeader(std::string_view png, const std::string& source);

/// Decodes the plain grey PNG `png` (ReadPngHeader(png).IsPlainGrey()) into `out`, which
/// holds width * height samples of bit_depth / 8 bytes each, rows top first; 16-bit samples
/// are written native-endian. Throws InputError naming `source` for a malformed PNG: a chunk
/// cut short or with a wrong CRC, an unknown critical chunk, no IDAT or no IEND, zlib data
/// that are corrupt or do not inflate to exactly the image's size, or a row filter type above
/// 4. Throws InternalError when the header is not plain grey or `out_bytes` is not the size.
void DecodeGreyPng(std::string_view png, const std::string& source, void* out, std::size_t out_bytes);

}  // namespace semnav::scenes
