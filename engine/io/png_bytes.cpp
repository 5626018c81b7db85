#include "io/png_bytes.h"

#include <png.h>

#include <csetjmp>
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

namespace {

struct PngOutput {
  std::vector<unsigned char> bytes;
  std::string error;
};

[[noreturn]] void onWriteError(png_structp png, png_const_charp message) {
  static_cast<PngOutput*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}

void onWriteWarning(png_structp, png_const_charp) {}  // the engine never prints

void appendBytes(png_structp png, png_bytep data, png_size_t count) {
  auto* out = static_cast<PngOutput*>(png_get_io_ptr(png));
  out->bytes.insert(out->bytes.end(), data, data + count);
}

// Rows of `stride` bytes, `depth` bits per sample, of `colour` type, into PNG bytes.
std::vector<unsigned char> encode(std::uint32_t width, std::uint32_t height, int depth, int colour,
                                  const std::vector<unsigned char>& rows, std::size_t stride,
                                  const char* what) {
  PngOutput out;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &out, onWriteError, onWriteWarning);
  if (!png) throw Error(std::string(what) + ": cannot start the PNG encoder", Error::Kind::Runtime);
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    throw Error(std::string(what) + ": the PNG encoder failed: " + out.error, Error::Kind::Runtime);
  }
  png_set_write_fn(png, &out, appendBytes, nullptr);
  png_set_IHDR(png, info, width, height, depth, colour, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (std::uint32_t y = 0; y < height; ++y)
    png_write_row(png, rows.data() + std::size_t{y} * stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(out.bytes);
}

void checkCount(std::size_t got, std::size_t want, const char* what) {
  if (got != want)
    throw Error(std::string(what) + ": " + std::to_string(got) + " values, expected " +
                    std::to_string(want),
                Error::Kind::Runtime);
}

}  // namespace

std::vector<unsigned char> grey16Png(std::uint32_t width, std::uint32_t height,
                                     std::span<const std::uint16_t> texels) {
  checkCount(texels.size(), std::size_t{width} * height, "grey16Png");
  std::vector<unsigned char> rows(texels.size() * 2);
  for (std::size_t t = 0; t < texels.size(); ++t) {
    rows[2 * t] = static_cast<unsigned char>(texels[t] >> 8);
    rows[2 * t + 1] = static_cast<unsigned char>(texels[t] & 0xFF);
  }
  return encode(width, height, 16, PNG_COLOR_TYPE_GRAY, rows, std::size_t{width} * 2, "grey16Png");
}

std::vector<unsigned char> rgbPng(std::uint32_t width, std::uint32_t height,
                                  std::span<const std::uint8_t> rgb) {
  checkCount(rgb.size(), std::size_t{width} * height * 3, "rgbPng");
  return encode(width, height, 8, PNG_COLOR_TYPE_RGB,
                std::vector<unsigned char>(rgb.begin(), rgb.end()), std::size_t{width} * 3,
                "rgbPng");
}

}  // namespace locshade::io
