#include "io/png_bytes.h"

#include <string>

#include "error.h"

// stb_image_write (Debian's libstb-dev, as stb_image for reading textures):
// the one encoder here that writes to memory without a temporary file.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

namespace locshade::io {

std::vector<unsigned char> greyPng(std::uint32_t width, std::uint32_t height,
                                   std::span<const std::uint8_t> texels) {
  if (texels.size() != std::size_t{width} * height)
    throw Error("greyPng: " + std::to_string(texels.size()) + " texels for " +
                    std::to_string(width) + "x" + std::to_string(height),
                Error::Kind::Runtime);
  std::vector<unsigned char> out;
  const auto append = [](void* context, void* data, int size) {
    auto* bytes = static_cast<std::vector<unsigned char>*>(context);
    const auto* begin = static_cast<const unsigned char*>(data);
    bytes->insert(bytes->end(), begin, begin + size);
  };
  if (!stbi_write_png_to_func(append, &out, static_cast<int>(width), static_cast<int>(height), 1,
                              texels.data(), static_cast<int>(width)))
    throw Error("greyPng: the PNG encoder failed", Error::Kind::Runtime);
  return out;
}

}  // namespace locshade::io
