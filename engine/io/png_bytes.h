#pragma once
// PNG bytes in memory, for images embedded in a .glb or written by a bake
// (the MToon bake's shading-shift texture, the face map). Frames on disk go
// through io/image.h instead.
#include <cstdint>
#include <span>
#include <vector>

namespace locshade::io {

// An 8-bit greyscale PNG of width x height texels, top row first. Throws
// locshade::Error (Kind::Runtime) if the encoder fails.
std::vector<unsigned char> greyPng(std::uint32_t width, std::uint32_t height,
                                   std::span<const std::uint8_t> texels);
// A 16-bit greyscale PNG (libpng; samples big-endian in the file, as PNG
// stores them), top row first. Throws as greyPng.
std::vector<unsigned char> grey16Png(std::uint32_t width, std::uint32_t height,
                                     std::span<const std::uint16_t> texels);
// An 8-bit RGB PNG, 3 bytes per texel, top row first. Throws as greyPng.
std::vector<unsigned char> rgbPng(std::uint32_t width, std::uint32_t height,
                                  std::span<const std::uint8_t> rgb);

}  // namespace locshade::io
