// The EXR writer, a module that io/image.cpp loads with dlopen on the first
// .exr frame: OpenImageIO writes it, and linking OpenImageIO into the engine
// would load its 238 shared libraries (~90 MB resident; libopenvdb alone
// 27 MB) into every process, PNG replays included. One C entry point, so
// nothing of C++ crosses the dlsym boundary but plain types.
#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>
#include "scene/srgb.h"

namespace {

float srgbToLinear(std::uint8_t v) {
  return locshade::scene::srgbToLinear(static_cast<float>(v) / 255.0f);
}

void copyMessage(const std::string& text, char* error, std::size_t errorSize) {
  if (errorSize == 0) return;
  std::snprintf(error, errorSize, "%s", text.c_str());
}

}  // namespace

// Writes a half-float RGBA EXR (zip) of width x height pixels to `temp`,
// choosing the format by `path`'s extension. `pixels`: RGBA16F linear when
// isFloat, else RGBA8 sRGB (converted to linear here). Returns 0, or 1 with a
// message in `error`.
extern "C" __attribute__((visibility("default"))) int locshade_write_exr(
    const char* path, const char* temp, std::uint32_t width, std::uint32_t height, int isFloat,
    const std::uint8_t* pixels, char* error, std::size_t errorSize) {
  try {
    const std::size_t pixelCount = std::size_t{width} * height;
    OIIO::ImageSpec spec(static_cast<int>(width), static_cast<int>(height), 4,
                         OIIO::TypeDesc::HALF);
    spec.attribute("compression", "zip");
    const void* data = pixels;
    std::vector<half> converted;
    if (!isFloat) {
      converted.resize(pixelCount * 4);
      for (std::size_t i = 0; i < pixelCount * 4; ++i)
        converted[i] =
            half((i % 4 == 3) ? static_cast<float>(pixels[i]) / 255.0f : srgbToLinear(pixels[i]));
      data = converted.data();
    }
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
      copyMessage(OIIO::geterror(), error, errorSize);
      return 1;
    }
    if (!out->open(temp, spec) || !out->write_image(OIIO::TypeDesc::HALF, data) || !out->close()) {
      copyMessage(out->geterror(), error, errorSize);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    copyMessage(e.what(), error, errorSize);
    return 1;
  }
}
