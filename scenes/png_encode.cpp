#include "scenes/png_encode.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "nav/core/errors.h"

namespace semnav::scenes {
namespace {

std::vector<std::uint8_t> Encode(int width, int height, int channels, OIIO::TypeDesc format,
                                 const void* pixels, const PngEncodeOptions& options) {
  SEMNAV_CHECK(width > 0 && height > 0 && channels >= 1 && channels <= 4);
  SEMNAV_CHECK(options.compression_level >= 0 && options.compression_level <= 9);
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("image.png", &proxy);
  if (!out) throw InternalError("OpenImageIO has no PNG writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, channels, format);
  spec.attribute("png:compressionLevel", options.compression_level);
  if (options.linear) spec.attribute("oiio:ColorSpace", "Linear");
  if (!out->open("image.png", spec) || !out->write_image(format, pixels) || !out->close()) {
    throw InternalError("PNG encoding failed: " + out->geterror());
  }
  return bytes;
}

}  // namespace

std::vector<std::uint8_t> EncodePng(int width, int height, int channels,
                                    const std::uint8_t* pixels, const PngEncodeOptions& options) {
  return Encode(width, height, channels, OIIO::TypeDesc::UINT8, pixels, options);
}

std::vector<std::uint8_t> EncodePng(int width, int height, int channels,
                                    const std::uint16_t* pixels, const PngEncodeOptions& options) {
  return Encode(width, height, channels, OIIO::TypeDesc::UINT16, pixels, options);
}

}  // namespace semnav::scenes
