#pragma once
// PNG bytes in memory, for images embedded in a .glb (the MToon bake's
// shading-shift texture). Frames on disk go through io/image.h instead.
#include <cstdint>
#include <span>
#include <vector>

namespace locshade::io {

// An 8-bit greyscale PNG of width x height texels, top row first. Throws
// locshade::Error (Kind::Runtime) if the encoder fails.
std::vector<unsigned char> greyPng(std::uint32_t width, std::uint32_t height,
                                   std::span<const std::uint8_t> texels);

}  // namespace locshade::io
