#pragma once
// A per-vertex value baked into a texture over UV space, on the GPU: each
// primitive is drawn with TEXCOORD_0 as its position (shaders/bake_uv.vert),
// writing its keyframe-blended offset, twice, keeping the smallest and the
// largest value where triangles overlap; a resolve pass takes their mean and
// finds texels where overlapping UVs carry different offsets; dilation
// passes then grow every island by one texel each across its seams. The
// MToon bake (bake/mtoon.h) and the face map (bake/face_map.h) are its
// users; the fp64 twins are in tests/bake_test.cpp.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "gpu/buffer.h"
#include "gpu/context.h"

namespace locshade::bake {

// One primitive to draw. Its offset at vertex v is mix(a[i], b[i], weight),
// i = v * columns + column, in fp32 as the toon pass's vertex stage mixes it;
// without `keyA` it is 0 (an unedited primitive sharing an edited material).
struct UvDraw {
  std::span<const glm::vec2> uvs;          // TEXCOORD_0, one per vertex
  std::span<const std::uint32_t> indices;  // 3 per triangle
  const gpu::Buffer* keyA = nullptr;       // [vertex][columns] floats, or null
  const gpu::Buffer* keyB = nullptr;       // the second keyframe, or null: a as it is
  float weight = 0.0f;
  std::uint32_t columns = 1;
  std::uint32_t column = 0;
};

// Texels per side of a bake: 8192 is the Vulkan Roadmap 2022 minimum of
// maxImageDimension2D (core 1.3 requires 4096; lavapipe has 16384), and
// 256 MB of R32F per target, several of which the bake holds at once.
inline constexpr std::uint32_t kMaxBakeSize = 8192;
// Throws locshade::Error (InvalidInput) naming --bake-size unless 1..kMaxBakeSize.
void checkBakeSize(std::uint32_t size);

struct UvBakeOptions {
  std::uint32_t size = 1024;   // texels per side
  std::uint32_t dilation = 4;  // passes of one texel each
  // Overlapping triangles whose offsets at a texel differ by more than this
  // fraction of the covered range (including 0) are a conflict.
  double conflictFraction = 1.0 / 508.0;
  // Also hand back max - min of every texel (UvTexture::spread), which the
  // face map flags texel by texel; off, the bake holds no buffer for it.
  bool keepSpread = false;
};

// Texel value of uncovered texels (shaders/layout.h, kBakeUncoveredBits).
float uncoveredTexel();
bool isUncovered(float texel);

struct UvTexture {
  std::uint32_t size = 0;
  // size x size, row 0 at v = 0 (the image's top row): the value after
  // dilation, or uncoveredTexel() where no triangle and no dilation reached.
  std::vector<float> texels;
  std::uint64_t covered = 0;        // texels some triangle covers (before dilation)
  float lo = 0.0f, hi = 0.0f;       // smallest and largest covered value (0, 0: none)
  double conflictTolerance = 0.0;   // what `conflicts` counted against
  std::uint32_t conflicts = 0;      // texels where overlapping offsets differ
  std::uint32_t firstConflict = 0;  // texel index of the first of them
  // With keepSpread: per texel, the largest minus the smallest value that
  // overlapping triangles carry there (0 where one triangle or none covers
  // it), before dilation; else empty.
  std::vector<float> spread;
};

// Draws `draws` into one texture (two submits: the raster passes and the
// range, then the conflicts and dilation).
UvTexture bakeUv(gpu::Context& context, std::span<const UvDraw> draws,
                 const UvBakeOptions& options);
// The same for several textures of one size (one per entry of `channels`),
// through one set of targets and pipelines: what bakeUv of each would give.
std::vector<UvTexture> bakeUvChannels(gpu::Context& context,
                                      std::span<const std::vector<UvDraw>> channels,
                                      const UvBakeOptions& options);

}  // namespace locshade::bake
