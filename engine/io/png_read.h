#pragma once
// PNG frames read back (libpng), for comparing a run with its goldens
// (compare/). Writing stays in io/image.h.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "io/image.h"

namespace locshade::io {

// An RGBA8 image that owns its pixels: width * height * 4 bytes, top row
// first, channels as stored (sRGB for frames; no gamma is applied).
struct Rgba8Image {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> pixels;
  ImageView view() const { return {width, height, false, pixels}; }
};

// The largest side decodePng accepts: a frame of 16384 x 16384 is 1 GiB of
// RGBA8, far past any replay size, and a forged header cannot ask for more.
inline constexpr std::uint32_t kMaxPngSide = 16384;

// Decodes a PNG of any colour type and bit depth to RGBA8 (grey expanded to
// RGB, a missing alpha made opaque, 16-bit channels reduced to their high
// byte). `name` is the file the bytes came from, for messages. Throws
// locshade::Error (Kind::InvalidInput) naming it when the bytes are not a
// PNG, are cut short, or declare a side over kMaxPngSide.
Rgba8Image decodePng(std::span<const std::uint8_t> bytes, const std::string& name);

// The width and height a PNG's header (IHDR) declares, without decoding.
// Throws locshade::Error (InvalidInput) naming `name` when the bytes do not
// start with a PNG signature and header.
struct PngSize {
  std::uint32_t width = 0, height = 0;
};
PngSize pngSize(std::span<const std::uint8_t> bytes, const std::string& name);

// The whole file. Throws locshade::Error (Kind::Runtime) naming it when it
// cannot be read.
std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path);

// Reads and decodes `path`. Throws locshade::Error: Kind::Runtime when the
// file cannot be read, Kind::InvalidInput as decodePng.
Rgba8Image readPng(const std::filesystem::path& path);

}  // namespace locshade::io
