#include "scenes/png_decode.h"

#include <libdeflate.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "nav/core/errors.h"

namespace semnav::scenes {
namespace {

constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
constexpr std::uint32_t kMaxDimension = 0x7fffffffu;  // PNG spec section 11.2.2

std::uint32_t U32(std::string_view bytes, std::size_t at) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + at);
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// One chunk of a PNG: its type and data, the CRC-32 over both checked.
struct Chunk {
  std::string_view type;
  std::string_view data;
};

// The chunk at `at` (advanced past it); InputError when it is cut short or its CRC is wrong.
Chunk NextChunk(std::string_view png, std::size_t& at, const std::string& source) {
  if (png.size() - at < 12) throw InputError(source + ": PNG cut short (a chunk header is missing)");
  const std::uint32_t length = U32(png, at);
  if (length > kMaxDimension || png.size() - at - 12 < length) {
    throw InputError(source + ": PNG cut short (a chunk is longer than the file)");
  }
  Chunk chunk{png.substr(at + 4, 4), png.substr(at + 8, length)};
  const std::uint32_t crc = U32(png, at + 8 + length);
  if (libdeflate_crc32(0, png.data() + at + 4, length + 4) != crc) {
    throw InputError(source + ": PNG chunk '" + std::string(chunk.type) + "' has a wrong CRC");
  }
  at += 12 + length;
  return chunk;
}

bool IsCritical(std::string_view type) { return (static_cast<unsigned char>(type[0]) & 0x20) == 0; }

int PaethPredictor(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Reverses the filter of one row in place (PNG spec section 9): `row` has `n` bytes,
// `previous` is the row above after unfiltering (zeros for the first), `bpp` bytes per pixel.
void Unfilter(int type, std::uint8_t* row, const std::uint8_t* previous, std::size_t n, std::size_t bpp) {
  switch (type) {
    case 0: return;
    case 1:
      for (std::size_t i = bpp; i < n; ++i) row[i] = static_cast<std::uint8_t>(row[i] + row[i - bpp]);
      return;
    case 2:
      for (std::size_t i = 0; i < n; ++i) row[i] = static_cast<std::uint8_t>(row[i] + previous[i]);
      return;
    case 3:
      for (std::size_t i = 0; i < bpp; ++i) row[i] = static_cast<std::uint8_t>(row[i] + (previous[i] >> 1));
      for (std::size_t i = bpp; i < n; ++i) {
        row[i] = static_cast<std::uint8_t>(row[i] + ((row[i - bpp] + previous[i]) >> 1));
      }
      return;
    case 4:
      for (std::size_t i = 0; i < bpp; ++i) row[i] = static_cast<std::uint8_t>(row[i] + previous[i]);
      for (std::size_t i = bpp; i < n; ++i) {
        row[i] = static_cast<std::uint8_t>(row[i] + PaethPredictor(row[i - bpp], previous[i], previous[i - bpp]));
      }
      return;
  }
}

struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

libdeflate_decompressor* Decompressor() {
  thread_local std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> d(libdeflate_alloc_decompressor());
  if (!d) throw InternalError("libdeflate: cannot allocate a decompressor");
  return d.get();
}

}  // namespace

PngHeader ReadPngHeader(std::string_view png, const std::string& source) {
  if (png.substr(0, kSignature.size()) != kSignature) throw InputError(source + ": not a readable PNG (no PNG signature)");
  std::size_t at = kSignature.size();
  const Chunk ihdr = NextChunk(png, at, source);
  if (ihdr.type != "IHDR" || ihdr.data.size() != 13) {
    throw InputError(source + ": PNG does not start with a 13-byte IHDR chunk");
  }
  const std::uint32_t width = U32(ihdr.data, 0), height = U32(ihdr.data, 4);
  PngHeader h;
  h.bit_depth = static_cast<unsigned char>(ihdr.data[8]);
  h.colour_type = static_cast<unsigned char>(ihdr.data[9]);
  h.interlace = static_cast<unsigned char>(ihdr.data[12]);
  const int compression = static_cast<unsigned char>(ihdr.data[10]), filter = static_cast<unsigned char>(ihdr.data[11]);
  if (width == 0 || height == 0 || width > kMaxDimension || height > kMaxDimension) {
    throw InputError(source + ": PNG IHDR has a size of " + std::to_string(width) + "x" + std::to_string(height));
  }
  // The bit depths each colour type allows (PNG spec table 11.1).
  const int d = h.bit_depth;
  const bool depth_ok = (h.colour_type == 0 && (d == 1 || d == 2 || d == 4 || d == 8 || d == 16)) ||
                        (h.colour_type == 3 && (d == 1 || d == 2 || d == 4 || d == 8)) ||
                        ((h.colour_type == 2 || h.colour_type == 4 || h.colour_type == 6) && (d == 8 || d == 16));
  if (!depth_ok || compression != 0 || filter != 0 || h.interlace > 1) {
    throw InputError(source + ": PNG IHDR is invalid (colour type " + std::to_string(h.colour_type) + ", bit depth " +
                     std::to_string(d) + ", compression " + std::to_string(compression) + ", filter " +
                     std::to_string(filter) + ", interlace " + std::to_string(h.interlace) + ")");
  }
  h.width = static_cast<int>(width);
  h.height = static_cast<int>(height);
  return h;
}

void DecodeGreyPng(std::string_view png, const std::string& source, void* out, std::size_t out_bytes) {
  const PngHeader h = ReadPngHeader(png, source);
  if (!h.IsPlainGrey()) throw InternalError("DecodeGreyPng: " + source + " is not a plain grey PNG");
  const std::size_t bpp = static_cast<std::size_t>(h.bit_depth / 8);
  const std::size_t row_bytes = static_cast<std::size_t>(h.width) * bpp;
  const std::size_t height = static_cast<std::size_t>(h.height);
  if (out_bytes != row_bytes * height) {
    throw InternalError("DecodeGreyPng: the output holds " + std::to_string(out_bytes) + " bytes, the image " +
                        std::to_string(row_bytes * height));
  }

  // The IDAT chunks must be consecutive (PNG spec section 5.6); one IDAT (what EncodePng
  // writes) is inflated in place, several are joined first.
  std::size_t at = kSignature.size();
  NextChunk(png, at, source);  // IHDR, checked by ReadPngHeader
  std::vector<std::string_view> parts;
  bool after_idat = false;  // a chunk other than IDAT came after the first IDAT
  for (Chunk c = NextChunk(png, at, source); c.type != "IEND"; c = NextChunk(png, at, source)) {
    if (c.type == "IDAT") {
      if (after_idat) throw InputError(source + ": PNG IDAT chunks are not consecutive");
      parts.push_back(c.data);
    } else if (IsCritical(c.type)) {  // a second IHDR, a PLTE (not allowed in grey) or unknown
      throw InputError(source + ": PNG has an unexpected critical chunk '" + std::string(c.type) + "'");
    } else if (!parts.empty()) {
      after_idat = true;
    }
  }
  std::string joined;
  if (parts.size() > 1) {
    for (std::string_view part : parts) joined.append(part);
  }
  const std::string_view idat = parts.size() == 1 ? parts.front() : std::string_view(joined);
  if (idat.empty()) throw InputError(source + ": PNG has no image data (no IDAT)");

  // Filtered rows: one filter byte, then the row's bytes.
  const std::size_t stride = row_bytes + 1;
  std::vector<std::uint8_t> filtered(stride * height);
  const libdeflate_result r = libdeflate_zlib_decompress(Decompressor(), idat.data(), idat.size(), filtered.data(),
                                                         filtered.size(), nullptr);
  if (r == LIBDEFLATE_SHORT_OUTPUT || r == LIBDEFLATE_INSUFFICIENT_SPACE) {
    throw InputError(source + ": PNG image data do not inflate to the " + std::to_string(h.width) + "x" +
                     std::to_string(h.height) + " image's size");
  }
  if (r != LIBDEFLATE_SUCCESS) throw InputError(source + ": corrupt PNG image data (zlib stream)");

  auto* dst = static_cast<std::uint8_t*>(out);
  const std::vector<std::uint8_t> zeros(row_bytes, 0);
  const std::uint8_t* previous = zeros.data();
  for (std::size_t y = 0; y < height; ++y) {
    const int type = filtered[y * stride];
    if (type > 4) throw InputError(source + ": PNG row " + std::to_string(y) + " has filter type " + std::to_string(type));
    std::uint8_t* row = dst + y * row_bytes;
    std::memcpy(row, filtered.data() + y * stride + 1, row_bytes);
    Unfilter(type, row, previous, row_bytes, bpp);
    previous = row;
  }
  if (bpp == 2) {  // big-endian in the file
    for (std::size_t i = 0; i < row_bytes * height; i += 2) {
      const std::uint16_t v = static_cast<std::uint16_t>((dst[i] << 8) | dst[i + 1]);
      std::memcpy(dst + i, &v, 2);
    }
  }
}

}  // namespace semnav::scenes
