#include "io/image.h"

#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <vector>

#include "error.h"
#include "io/atomic_file.h"

namespace locshade::io {
namespace {

constexpr int kPngFilterNone = 0x08;  // libpng's PNG_FILTER_NONE

float srgbToLinear(std::uint8_t v) {
  const float c = static_cast<float>(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

bool isExr(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr";
}

}  // namespace

void writeImage(const std::filesystem::path& path, const ImageView& image) {
  const bool exr = isExr(path);
  const std::size_t pixelCount = std::size_t{image.width} * image.height;
  if (image.pixels.size() != pixelCount * (image.isFloat ? 8u : 4u))
    throw Error("writeImage: pixel buffer size does not match " + std::to_string(image.width) +
                    "x" + std::to_string(image.height),
                Error::Kind::Runtime);

  OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height), 4,
                       exr || image.isFloat ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
  const void* data = image.pixels.data();
  OIIO::TypeDesc format = image.isFloat ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8;
  std::vector<half> converted;
  if (exr) {
    spec.attribute("compression", "zip");
    if (!image.isFloat) {
      converted.resize(pixelCount * 4);
      for (std::size_t i = 0; i < pixelCount * 4; ++i) {
        const std::uint8_t v = image.pixels[i];
        converted[i] = half((i % 4 == 3) ? static_cast<float>(v) / 255.0f : srgbToLinear(v));
      }
      data = converted.data();
      format = OIIO::TypeDesc::HALF;
    }
  } else {
    if (image.isFloat)
      throw Error(path.string() + ": float frames can only be written as .exr",
                  Error::Kind::InvalidInput);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", kPngFilterNone);
  }

  writeAtomically(path, [&](const std::filesystem::path& temp) {
    // The temporary keeps the real extension last so OIIO picks the format.
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out)
      throw Error("cannot write " + path.string() + ": " + OIIO::geterror(), Error::Kind::Runtime);
    if (!out->open(temp.string(), spec) || !out->write_image(format, data) || !out->close())
      throw Error("cannot write " + path.string() + ": " + out->geterror(), Error::Kind::Runtime);
  });
}

}  // namespace locshade::io
