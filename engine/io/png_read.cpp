#include "io/png_read.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "error.h"

namespace locshade::io {
namespace {

struct PngInput {
  std::span<const std::uint8_t> bytes;
  std::size_t at = 0;
  char message[256] = "unknown libpng error";
};

[[noreturn]] void onReadError(png_structp png, png_const_charp message) {
  auto* input = static_cast<PngInput*>(png_get_error_ptr(png));
  std::snprintf(input->message, sizeof input->message, "%s", message);
  png_longjmp(png, 1);
}

void onReadWarning(png_structp, png_const_charp) {}  // the engine never prints

void readBytes(png_structp png, png_bytep out, png_size_t count) {
  auto* input = static_cast<PngInput*>(png_get_io_ptr(png));
  if (count > input->bytes.size() - input->at) png_error(png, "the file ends inside its data");
  std::memcpy(out, input->bytes.data() + input->at, count);
  input->at += count;
}

struct Decoder {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~Decoder() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
};

// The two steps that call into libpng, whose errors longjmp back to their
// setjmp: only trivially destructible locals live in them, and everything
// owned (the decoder, the pixels, the row table) lives in the caller.
// Each returns false with input.message set on an error.
bool readHeader(Decoder& d, PngInput& input, std::uint32_t& width, std::uint32_t& height) {
  d.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &input, onReadError, onReadWarning);
  if (!d.png) return false;
  d.info = png_create_info_struct(d.png);
  if (!d.info || setjmp(png_jmpbuf(d.png))) return false;
  png_set_user_limits(d.png, kMaxPngSide, kMaxPngSide);
  // zlib's Adler-32 of the pixel data took a quarter of a comparison's
  // time (it is not vectorised in Debian's zlib 1.2.13); every chunk's
  // CRC-32 is still checked, so a damaged file is still refused.
  png_set_option(d.png, PNG_IGNORE_ADLER32, PNG_OPTION_ON);
  png_set_read_fn(d.png, &input, readBytes);
  png_read_info(d.png, d.info);
  const png_byte type = png_get_color_type(d.png, d.info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(d.png);
  if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(d.png);
  if (png_get_bit_depth(d.png, d.info) < 8) png_set_expand(d.png);
  if (png_get_valid(d.png, d.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(d.png);
  png_set_strip_16(d.png);
  png_set_filler(d.png, 0xFF, PNG_FILLER_AFTER);
  png_set_interlace_handling(d.png);
  png_read_update_info(d.png, d.info);
  width = png_get_image_width(d.png, d.info);
  height = png_get_image_height(d.png, d.info);
  if (png_get_rowbytes(d.png, d.info) != std::size_t{width} * 4)
    png_error(d.png, "unexpected row layout after conversion to RGBA8");
  return true;
}

bool readRows(Decoder& d, png_bytepp rows) {
  if (setjmp(png_jmpbuf(d.png))) return false;
  png_read_image(d.png, rows);
  png_read_end(d.png, nullptr);
  return true;
}

}  // namespace

Rgba8Image decodePng(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0)
    throw Error(name + ": not a PNG file (no PNG signature)", Error::Kind::InvalidInput);
  PngInput input{bytes};
  Decoder decoder;
  Rgba8Image image;
  if (!readHeader(decoder, input, image.width, image.height))
    throw Error(name + ": cannot decode PNG: " + input.message, Error::Kind::InvalidInput);
  image.pixels.assign(std::size_t{image.width} * image.height * 4, 0);
  std::vector<png_bytep> rows(image.height);
  for (std::uint32_t y = 0; y < image.height; ++y)
    rows[y] = image.pixels.data() + std::size_t{y} * image.width * 4;
  if (!readRows(decoder, rows.data()))
    throw Error(name + ": cannot decode PNG: " + input.message, Error::Kind::InvalidInput);
  return image;
}

PngSize pngSize(std::span<const std::uint8_t> bytes, const std::string& name) {
  // Signature (8 bytes), then the IHDR chunk: length 13, "IHDR", width and
  // height as 32-bit big-endian.
  static constexpr std::uint8_t kIhdr[8] = {0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  if (bytes.size() < 24 || png_sig_cmp(bytes.data(), 0, 8) != 0 ||
      std::memcmp(bytes.data() + 8, kIhdr, 8) != 0)
    throw Error(name + ": not a PNG file (no PNG signature and header)", Error::Kind::InvalidInput);
  const auto be32 = [&](std::size_t at) {
    return std::uint32_t(bytes[at]) << 24 | std::uint32_t(bytes[at + 1]) << 16 |
           std::uint32_t(bytes[at + 2]) << 8 | std::uint32_t(bytes[at + 3]);
  };
  return {be32(16), be32(20)};
}

std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error("cannot read " + path.string(), Error::Kind::Runtime);
  const std::streamoff size = in.tellg();
  std::vector<std::uint8_t> bytes(size > 0 ? std::size_t(size) : 0);
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
    throw Error("cannot read " + path.string(), Error::Kind::Runtime);
  return bytes;
}

Rgba8Image readPng(const std::filesystem::path& path) {
  return decodePng(readFileBytes(path), path.string());
}

}  // namespace locshade::io
