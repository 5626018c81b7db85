#pragma once
// Frame images written with OpenImageIO, atomically (io/atomic_file.h).
#include <cstdint>
#include <filesystem>
#include <span>

namespace locshade::io {

struct ImageView {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  bool isFloat = false;                  // RGBA16F linear, else RGBA8 sRGB
  std::span<const std::uint8_t> pixels;  // top row first, 4 channels
};

// Writes `image` to `path`: 8-bit sRGB PNG, or half-float linear EXR when the
// path ends in .exr (converting RGBA8 sRGB input to linear if needed). PNGs
// use zlib level 1 without row filters: 2-4x faster than the defaults for
// about 1.3x the size, which matters when writing frames at 30+ frames/s.
void writeImage(const std::filesystem::path& path, const ImageView& image);

}  // namespace locshade::io
