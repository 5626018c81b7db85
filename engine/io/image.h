#pragma once
// Frame images written atomically (io/atomic_file.h): PNG with libpng, EXR
// with OpenImageIO in a module loaded on the first one (exr/exr_module.cpp).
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

// Writes `image` to `path`: 8-bit sRGB PNG (libpng), or half-float linear
// EXR (OpenImageIO, loaded on the first one) when the path ends in .exr
// (converting RGBA8 sRGB input to linear if needed). PNGs use zlib level 1
// without row filters. Measured on a 1280x720 ogre frame (2-core machine
// under load, medians, through OpenImageIO): level 1 / no filter 29 KB in
// 10-12 ms; level 6 / no filter 11 KB in 40 ms (76 ms per frame in a replay);
// level 1 with OIIO's default adaptive filters 29 KB in 114 ms; level 0
// 3.7 MB in 34 ms (the write dominates); libdeflate 1.14 slower on these
// mostly empty frames (20-23 ms). Toon frames are flat colour over a
// transparent background, so deflate's fastest level already finds the runs;
// the extra time of anything stronger buys a smaller file that replays do
// not need. The same settings through libpng directly (the
// bench's ogre replay, quiet machine, report.json median_frame_write_ms):
// 4.5-4.6 ms against OpenImageIO's 8.3-8.5 ms, the same 34 KB.
void writeImage(const std::filesystem::path& path, const ImageView& image);

}  // namespace locshade::io
