#include "scenes/png_decode.h"

#include <libdeflate.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "nav/core/errors.h"
#include "scenes/png_encode.h"
#include "test/scenes/png_test_pixels.h"

namespace semnav::scenes {
namespace {

using Catch::Matchers::Contains;

template <typename T>
std::vector<T> Decode(const std::string& png, int width, int height) {
  std::vector<T> out(static_cast<std::size_t>(width) * height);
  DecodeGreyPng(png, "t.png", out.data(), out.size() * sizeof(T));
  return out;
}

std::string ToString(const std::vector<std::uint8_t>& v) { return std::string(v.begin(), v.end()); }

// libpng's writer through OpenImageIO: its own filter choice, IDAT chunks of at most 8 KiB.
std::string LibpngPng(int width, int height, OIIO::TypeDesc type, const void* pixels) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("png");
  REQUIRE(out);
  out->set_ioproxy(&proxy);
  OIIO::ImageSpec spec(width, height, 1, type);
  REQUIRE((out->open("x.png", spec) && out->write_image(type, pixels) && out->close()));
  return std::string(bytes.begin(), bytes.end());
}

void PutU32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<char>((v >> s) & 0xff));
}

void PutChunk(std::string& out, const std::string& type, const std::string& data) {
  PutU32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = type + data;
  out += body;
  PutU32(out, libdeflate_crc32(0, body.data(), body.size()));
}

// A PNG assembled by hand: an 8-bit grey IHDR of width x height, `filtered` (filter bytes and
// rows) zlib-compressed and cut into `idat_parts` IDAT chunks, then `extra` chunks, then IEND.
std::string HandPng(int width, int height, const std::string& filtered, int idat_parts = 1,
                    const std::string& before_iend = "", bool iend = true) {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  PutU32(ihdr, static_cast<std::uint32_t>(width));
  PutU32(ihdr, static_cast<std::uint32_t>(height));
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);
  PutChunk(png, "IHDR", ihdr);
  libdeflate_compressor* c = libdeflate_alloc_compressor(6);
  std::string z(libdeflate_zlib_compress_bound(c, filtered.size()), '\0');
  z.resize(libdeflate_zlib_compress(c, filtered.data(), filtered.size(), z.data(), z.size()));
  libdeflate_free_compressor(c);
  const std::size_t part = (z.size() + idat_parts - 1) / idat_parts;
  for (std::size_t at = 0; at < z.size(); at += part) PutChunk(png, "IDAT", z.substr(at, part));
  png += before_iend;
  if (iend) PutChunk(png, "IEND", "");
  return png;
}

// Filter type 0 rows of `pixels` (8-bit, width x height).
std::string Unfiltered(const std::vector<std::uint8_t>& pixels, int width, int height, char type = 0) {
  std::string f;
  for (int y = 0; y < height; ++y) {
    f.push_back(y == 0 ? type : 0);
    f.append(reinterpret_cast<const char*>(pixels.data()) + y * width, width);
  }
  return f;
}

TEST_CASE("DecodeGreyPng: what EncodePng writes decodes to the same pixels, every filter and depth", "[png]") {
  const int width = 53, height = 17;
  const std::vector<std::uint8_t> p8 = TestPixels<std::uint8_t>(width, height, 1, 255);
  const std::vector<std::uint16_t> p16 = TestPixels<std::uint16_t>(width, height, 1, 65535);
  for (const PngFilter filter : kFilters) {
    for (const int level : {0, 1, 9}) {
      INFO("filter " << static_cast<int>(filter) << " level " << level);
      const PngEncodeOptions o{.compression_level = level, .filter = filter, .linear = true};
      const std::string png8 = ToString(EncodePng(width, height, 1, p8.data(), o));
      const PngHeader h = ReadPngHeader(png8, "t.png");
      CHECK((h.width == width && h.height == height && h.bit_depth == 8 && h.IsPlainGrey()));
      CHECK(Decode<std::uint8_t>(png8, width, height) == p8);
      const std::string png16 = ToString(EncodePng(width, height, 1, p16.data(), o));
      CHECK(ReadPngHeader(png16, "t.png").bit_depth == 16);
      CHECK(Decode<std::uint16_t>(png16, width, height) == p16);
    }
  }
  const std::vector<std::uint8_t> one = {200};
  CHECK(Decode<std::uint8_t>(ToString(EncodePng(1, 1, 1, one.data(), {})), 1, 1) == one);
}

TEST_CASE("DecodeGreyPng: libpng's PNGs (several IDAT chunks) and hand-split IDATs decode", "[png]") {
  const int width = 300, height = 200;  // noise: well over libpng's 8 KiB IDAT size
  const std::vector<std::uint8_t> p8 = TestPixels<std::uint8_t>(width, height, 1, 255);
  const std::string libpng8 = LibpngPng(width, height, OIIO::TypeDesc::UINT8, p8.data());
  CHECK(libpng8.find("IDAT", libpng8.find("IDAT") + 4) != std::string::npos);
  CHECK(Decode<std::uint8_t>(libpng8, width, height) == p8);
  const std::vector<std::uint16_t> p16 = TestPixels<std::uint16_t>(width, height, 1, 65535);
  CHECK(Decode<std::uint16_t>(LibpngPng(width, height, OIIO::TypeDesc::UINT16, p16.data()), width, height) == p16);
  const std::vector<std::uint8_t> small = TestPixels<std::uint8_t>(9, 4, 1, 255);
  // Ancillary chunks between the IDATs' end and IEND are skipped.
  std::string text;
  PutChunk(text, "tEXt", std::string("Comment\0hi", 10));
  CHECK(Decode<std::uint8_t>(HandPng(9, 4, Unfiltered(small, 9, 4), 3, text), 9, 4) == small);
}

TEST_CASE("ReadPngHeader: colour, palette and interlaced PNGs are not plain grey", "[png]") {
  const std::vector<std::uint8_t> rgb(3 * 4 * 3, 100);
  const PngHeader h = ReadPngHeader(ToString(EncodePng(4, 3, 3, rgb.data(), {})), "t.png");
  CHECK((h.colour_type == 2 && h.bit_depth == 8 && !h.IsPlainGrey()));
  PngHeader interlaced;
  interlaced.bit_depth = 8;
  interlaced.interlace = 1;
  CHECK_FALSE(interlaced.IsPlainGrey());
}

TEST_CASE("DecodeGreyPng: malformed PNGs are input errors naming the file", "[png]") {
  const std::vector<std::uint8_t> p = TestPixels<std::uint8_t>(9, 4, 1, 255);
  const std::string good = HandPng(9, 4, Unfiltered(p, 9, 4));
  REQUIRE(Decode<std::uint8_t>(good, 9, 4) == p);
  const auto fails = [](const std::string& png, const std::string& message) {
    std::vector<std::uint8_t> out(36);
    CHECK_THROWS_AS(DecodeGreyPng(png, "t.png", out.data(), out.size()), InputError);
    CHECK_THROWS_WITH(DecodeGreyPng(png, "t.png", out.data(), out.size()), Contains("t.png: ") && Contains(message));
  };
  fails("GIF89a", "not a readable PNG");
  fails(good.substr(0, 20), "cut short");
  fails(good.substr(0, good.size() - 6), "cut short");
  std::string flipped = good;
  flipped[good.find("IDAT") + 6] ^= 0x10;
  fails(flipped, "'IDAT' has a wrong CRC");
  std::string bad_ihdr = good;
  bad_ihdr[8 + 8 + 8] = 3;  // bit depth 3
  fails(bad_ihdr, "IHDR");
  fails(HandPng(9, 4, Unfiltered(p, 9, 4, 5)), "row 0 has filter type 5");
  fails(HandPng(9, 4, Unfiltered(p, 9, 4).substr(0, 30)), "do not inflate to the 9x4 image's size");
  fails(HandPng(9, 4, Unfiltered(p, 9, 4) + "extra"), "do not inflate to the 9x4 image's size");
  fails(HandPng(9, 4, Unfiltered(p, 9, 4), 1, "", false), "cut short");
  std::string unknown;
  PutChunk(unknown, "ZZZZ", "x");
  fails(HandPng(9, 4, Unfiltered(p, 9, 4), 1, unknown), "unexpected critical chunk 'ZZZZ'");
  std::string late_idat;
  PutChunk(late_idat, "tEXt", std::string("a\0b", 3));
  PutChunk(late_idat, "IDAT", "x");
  fails(HandPng(9, 4, Unfiltered(p, 9, 4), 1, late_idat), "not consecutive");
  // Corrupt zlib data with a right CRC.
  std::string zlib_bad = good;
  const std::size_t idat = zlib_bad.find("IDAT");
  const std::uint32_t n = (std::uint32_t{static_cast<unsigned char>(zlib_bad[idat - 4])} << 24) |
                          (std::uint32_t{static_cast<unsigned char>(zlib_bad[idat - 3])} << 16) |
                          (std::uint32_t{static_cast<unsigned char>(zlib_bad[idat - 2])} << 8) |
                          static_cast<unsigned char>(zlib_bad[idat - 1]);
  for (std::size_t i = idat + 6; i < idat + 4 + n; ++i) zlib_bad[i] = static_cast<char>(0xff);
  const std::uint32_t crc = libdeflate_crc32(0, zlib_bad.data() + idat, n + 4);
  for (int k = 0; k < 4; ++k) zlib_bad[idat + 4 + n + k] = static_cast<char>((crc >> (24 - 8 * k)) & 0xff);
  fails(zlib_bad, "corrupt PNG image data");
  std::vector<std::uint8_t> wrong(35);
  CHECK_THROWS_AS(DecodeGreyPng(good, "t.png", wrong.data(), wrong.size()), InternalError);
}

}  // namespace
}  // namespace semnav::scenes
