#include "scenes/png_encode.h"

#include <cstdint>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "test/scenes/png_test_pixels.h"

namespace semnav::scenes {
namespace {

// Decodes PNG bytes with OpenImageIO's PNG reader (libpng), a decoder independent of ours.
template <typename T>
std::vector<T> DecodePng(const std::vector<std::uint8_t>& png, int width, int height,
                         int channels) {
  OIIO::Filesystem::IOMemReader reader(const_cast<std::uint8_t*>(png.data()), png.size());
  auto in = OIIO::ImageInput::create("png");
  REQUIRE(in);
  REQUIRE(in->set_ioproxy(&reader));
  // Without this, OpenImageIO premultiplies the colour of grey+alpha and RGBA images by alpha.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  OIIO::ImageSpec spec;
  REQUIRE(in->open("memory.png", spec, config));
  CHECK(spec.width == width);
  CHECK(spec.height == height);
  CHECK(spec.nchannels == channels);
  const OIIO::TypeDesc format =
      sizeof(T) == 1 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
  CHECK(spec.format == format);
  std::vector<T> pixels(static_cast<std::size_t>(width) * height * channels);
  REQUIRE(in->read_image(0, 0, 0, channels, format, pixels.data()));
  return pixels;
}

TEST_CASE("EncodePng: 8-bit images of 1..4 channels decode to the same pixels", "[png]") {
  const int width = 37, height = 11;
  for (int channels = 1; channels <= 4; ++channels) {
    const std::vector<std::uint8_t> pixels =
        TestPixels<std::uint8_t>(width, height, channels, 255);
    for (const PngFilter filter : kFilters) {
      for (const int level : {0, 1, 2, 6, 12}) {
        INFO("channels " << channels << " filter " << static_cast<int>(filter) << " level "
                         << level);
        const PngEncodeOptions options{.compression_level = level, .filter = filter};
        const std::vector<std::uint8_t> png =
            EncodePng(width, height, channels, pixels.data(), options);
        CHECK(DecodePng<std::uint8_t>(png, width, height, channels) == pixels);
      }
    }
  }
}

TEST_CASE("EncodePng: 16-bit grey and RGB images decode to the same pixels", "[png]") {
  const int width = 29, height = 9;
  for (const int channels : {1, 3}) {
    const std::vector<std::uint16_t> pixels =
        TestPixels<std::uint16_t>(width, height, channels, 65535);
    for (const PngFilter filter : kFilters) {
      INFO("channels " << channels << " filter " << static_cast<int>(filter));
      const PngEncodeOptions options{.compression_level = 2, .filter = filter, .linear = true};
      const std::vector<std::uint8_t> png =
          EncodePng(width, height, channels, pixels.data(), options);
      CHECK(DecodePng<std::uint16_t>(png, width, height, channels) == pixels);
    }
  }
}

TEST_CASE("EncodePng: the same pixels and options give identical bytes", "[png]") {
  const std::vector<std::uint8_t> pixels = TestPixels<std::uint8_t>(64, 48, 1, 255);
  const PngEncodeOptions options{.compression_level = 1, .filter = PngFilter::kSub,
                                 .linear = true};
  const std::vector<std::uint8_t> a = EncodePng(64, 48, 1, pixels.data(), options);
  const std::vector<std::uint8_t> b = EncodePng(64, 48, 1, pixels.data(), options);
  CHECK(a == b);
  // Signature, then IHDR first and IEND last; a linear image carries gAMA = 1.0.
  const std::string text(a.begin(), a.end());
  CHECK(text.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(text.substr(12, 4) == "IHDR");
  CHECK(text.substr(text.size() - 8, 4) == "IEND");
  CHECK(text.find("gAMA") != std::string::npos);
  CHECK(text.find("tEXt") == std::string::npos);
  const PngEncodeOptions colour{.compression_level = 1, .filter = PngFilter::kSub};
  const std::vector<std::uint8_t> c = EncodePng(64, 48, 1, pixels.data(), colour);
  CHECK(std::string(c.begin(), c.end()).find("gAMA") == std::string::npos);
}

TEST_CASE("EncodePng: a 1x1 image and a single row encode and decode", "[png]") {
  const std::vector<std::uint8_t> one = {200};
  CHECK(DecodePng<std::uint8_t>(EncodePng(1, 1, 1, one.data(), {}), 1, 1, 1) == one);
  const std::vector<std::uint16_t> row = {0, 1, 65535, 256, 255};
  const PngEncodeOptions paeth{.compression_level = 9, .filter = PngFilter::kPaeth};
  CHECK(DecodePng<std::uint16_t>(EncodePng(5, 1, 1, row.data(), paeth), 5, 1, 1) == row);
}

}  // namespace
}  // namespace semnav::scenes
