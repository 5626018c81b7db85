#include "render/toon_pipeline.h"

#include <algorithm>
#include <cassert>

#include "shaders/toon_frag.h"
#include "shaders/toon_narrow_frag.h"
#include "shaders/toon_narrow_vert.h"
#include "shaders/toon_vert.h"

namespace locshade::render {
namespace {

namespace layout = gpu::layout;

// RGBA32F-style float formats by component count (1..4).
VkFormat floatFormat(std::uint32_t components) {
  constexpr std::array<VkFormat, 4> formats{VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32G32_SFLOAT,
                                            VK_FORMAT_R32G32B32_SFLOAT,
                                            VK_FORMAT_R32G32B32A32_SFLOAT};
  assert(components >= 1 && components <= 4);
  return formats[components - 1];
}

}  // namespace

std::vector<std::uint32_t> ToonVariant::specialization() const {
  std::vector<std::uint32_t> c{view, tone, lights, source, offsetColumns, offsetKeys};
  for (std::int32_t column : slotColumn) c.push_back(static_cast<std::uint32_t>(column));
  c.push_back(encodeSrgb ? 1u : 0u);  // constant_id 14
  c.push_back(palette ? 1u : 0u);     // constant_id 15
  c.push_back(lightTypes);            // constant_id 16
  return c;
}

gpu::GraphicsPipelineDesc toonPipelineDesc(const ToonVariant& v, VkFormat colorFormat) {
  // Slots read columns 0..7 of a key (two vec4 attributes); a key may have
  // more columns (the stride), which the frame does not read.
  assert(v.offsetKeys == 1 || v.offsetKeys == 2);
  for ([[maybe_unused]] std::int32_t column : v.slotColumn)
    assert(column < static_cast<std::int32_t>(layout::kOffsetSlots));
  gpu::GraphicsPipelineDesc d;
  // A palette with at most two lights needs one varying (toon_narrow.vert).
  const bool narrow = v.palette && v.lights <= 2;
  d.vertexSpirv = narrow ? std::span<const std::uint32_t>(locshade_spv_toon_narrow_vert)
                         : std::span<const std::uint32_t>(locshade_spv_toon_vert);
  d.fragmentSpirv = narrow ? std::span<const std::uint32_t>(locshade_spv_toon_narrow_frag)
                           : std::span<const std::uint32_t>(locshade_spv_toon_frag);
  d.specialization = v.specialization();
  d.colorFormat = colorFormat;
  d.name = "toon";
  d.dynamicCulling = true;  // per draw, from the instance's material and transform
  const std::uint32_t keyStride = sizeof(float) * std::max(v.offsetColumns, 1u);
  d.bindings = {
      {kStreamPosition, 3 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX},
      {kStreamNormal, 3 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX},
      {kStreamColor, 4 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX},
      {kStreamJoints, 4 * sizeof(std::uint32_t), VK_VERTEX_INPUT_RATE_VERTEX},
      {kStreamWeights, 4 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX},
      {kStreamKeyA, keyStride, VK_VERTEX_INPUT_RATE_VERTEX},
      {kStreamKeyB, keyStride, VK_VERTEX_INPUT_RATE_VERTEX},
      {kStreamZero, 0, VK_VERTEX_INPUT_RATE_VERTEX},  // stride 0: every vertex reads the zeros
  };
  const bool skinned = v.source == layout::kVertexSkinned;
  const auto stream = [](bool used, ToonStream s) { return used ? s : kStreamZero; };
  d.attributes = {
      {0, kStreamPosition, VK_FORMAT_R32G32B32_SFLOAT, 0},
      {1, kStreamNormal, VK_FORMAT_R32G32B32_SFLOAT, 0},
      {2, kStreamColor, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
      {3, stream(skinned, kStreamJoints), VK_FORMAT_R32G32B32A32_UINT, 0},
      {4, stream(skinned, kStreamWeights), VK_FORMAT_R32G32B32A32_SFLOAT, 0},
  };
  // Offset columns 0-3 and 4-7 of each key as one attribute each, of exactly
  // as many floats as the key has there: no read past a vertex's columns.
  const std::uint32_t low = std::min(v.offsetColumns, 4u);
  const std::uint32_t high = std::min(v.offsetColumns - low, 4u);
  for (std::uint32_t key = 0; key < 2; ++key) {
    const bool used = key < v.offsetKeys;
    const ToonStream s = key == 0 ? kStreamKeyA : kStreamKeyB;
    const std::uint32_t location = 5 + 2 * key;
    d.attributes.push_back(low > 0 && used
                               ? VkVertexInputAttributeDescription{location, s, floatFormat(low), 0}
                               : VkVertexInputAttributeDescription{
                                     location, kStreamZero, VK_FORMAT_R32G32B32A32_SFLOAT, 0});
    d.attributes.push_back(
        high > 0 && used ? VkVertexInputAttributeDescription{location + 1, s, floatFormat(high),
                                                             4 * sizeof(float)}
                         : VkVertexInputAttributeDescription{location + 1, kStreamZero,
                                                             VK_FORMAT_R32G32B32A32_SFLOAT, 0});
  }
  return d;
}

void bindToonStreams(VkCommandBuffer cb, const ToonDraw& d) {
  std::array<VkBuffer, kToonStreams> buffers{};
  for (std::size_t s = 0; s < buffers.size(); ++s) buffers[s] = d.streams[s]->handle();
  const std::array<VkDeviceSize, kToonStreams> origins{};
  vkCmdBindVertexBuffers(cb, 0, kToonStreams, buffers.data(), origins.data());
}

}  // namespace locshade::render
