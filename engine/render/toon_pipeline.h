#pragma once
// The toon raster pass's variants: the specialization constants and vertex
// streams one draw needs (shaders/toon_vertex.glsl, toon.frag), and the
// pipeline description they give.
#include <array>
#include <cstdint>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/pipeline.h"
#include "shaders/layout.h"

namespace locshade::render {

// The pipeline's vertex-buffer bindings, in binding order. Attributes a
// variant does not use read kStreamZero (stride 0, a buffer of zeros), so
// every variant has the same bindings and the shader the same inputs.
enum ToonStream : std::uint32_t {
  kStreamPosition,  // 3 floats: rest (rigid, skinned) or deformed positions
  kStreamNormal,    // 3 floats
  kStreamColor,     // vec4 linear base colour
  kStreamJoints,    // uvec4 (skinned in the vertex stage only)
  kStreamWeights,   // vec4
  kStreamKeyA,      // offsets [vertex][offsetColumns] (edited only)
  kStreamKeyB,      // the second keyframe (offsetKeys 2 only)
  kStreamZero,
  kToonStreams,
};

struct ToonVariant {
  std::uint32_t view = gpu::layout::kViewToon;
  std::uint32_t tone = gpu::layout::kToneToon;
  std::uint32_t lights = 1;  // 1..kMaxLights
  std::uint32_t source = gpu::layout::kVertexRigid;
  std::uint32_t offsetColumns = 0;  // floats per vertex in each offset key; 0: no offsets
  std::uint32_t offsetKeys = 1;     // 1: key a as it is; 2: mix(a, b, t)
  std::array<std::int32_t, gpu::layout::kOffsetSlots> slotColumn{-1, -1, -1, -1, -1, -1, -1, -1};
  bool encodeSrgb = true;        // an 8-bit target (the shader encodes sRGB)
  bool palette = false;          // pixels read the instance's palette (render/palette.h)
  std::uint32_t lightTypes = 0;  // kLight* of light l in bits 2 l, 2 l + 1

  // constant_id i = element i (toon_vertex.glsl, toon.frag); also the key of
  // the renderer's pipeline cache, since it determines the vertex layout too.
  std::vector<std::uint32_t> specialization() const;
};

// The pipeline of `variant` for a target of `colorFormat`.
gpu::GraphicsPipelineDesc toonPipelineDesc(const ToonVariant& variant, VkFormat colorFormat);

// Everything one instance's toon draw binds besides the frame block (binding
// 0): its variant, push constants, joint block (binding 1), palette (binding
// 2) and vertex streams.
struct ToonDraw {
  ToonVariant variant;
  gpu::layout::ToonPush push{};
  const gpu::Buffer* jointBlock = nullptr;
  const gpu::Buffer* palette = nullptr;
  std::array<const gpu::Buffer*, kToonStreams> streams{};
  // Back faces are culled unless the material is double-sided; a mirroring
  // node transform (negative determinant) of an unskinned primitive turns
  // its front faces clockwise, as glTF defines winding.
  VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
  VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
};

// Binds d.streams as vertex buffers 0..kToonStreams-1 (whole buffers).
void bindToonStreams(VkCommandBuffer cb, const ToonDraw& d);

}  // namespace locshade::render
