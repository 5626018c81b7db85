#pragma once
// What a frame's offsets are, from the store's keys, and the GPU passes that
// make them (shaders/blend.comp, shaders/layers.comp). A frame's offsets are
// the sum of three layers: the time keys' blend (the paper's keyframes), the
// light keys' blend by the frame's light directions (edit/light_keys.h), and
// the expression deltas times the frame's morph weights. Without light keys
// and deltas the last two are skipped (no pass, no binding) and the raster
// pass mixes the two keyframes itself. The fp64 twin of the composition is
// session/compose_twin.h.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "session/offset_store.h"
#include "shaders/layout.h"

namespace locshade::session {

// What a frame's light and expression keys blend by: the direction of each
// light of the frame (nullopt: not directional, its light keys contribute
// nothing), and per instance the morph weights in effect (empty: none).
struct FrameLayers {
  std::vector<std::optional<glm::dvec3>> lightDirections;
  std::vector<std::vector<float>> morphWeights;
};

// The layers of a frame posed as `state` (its lights and every instance's
// morph weights in its pose).
FrameLayers frameLayersAt(const scene::Scene& scene, const render::FrameState& state);

class FrameComposer {
 public:
  // `store` outlives the composer.
  explicit FrameComposer(OffsetStore& store);
  FrameComposer(const FrameComposer&) = delete;
  FrameComposer& operator=(const FrameComposer&) = delete;

  // ---- frames ----
  // The offsets of `frame` for the raster pass, per edited instance (empty
  // when nothing is edited): the two keyframe buffers around the frame as
  // they are, with the weight t and which column holds each slot
  // (2·light + channel); the raster pass's vertex stage mixes them
  // (shaders/toon_vertex.glsl, mix(a, b, t); key a alone at a keyframe or
  // outside the keyed range). No pass and no submit: a blend pass into a
  // frame buffer took 4.8 ms of a 37 ms frame on the 62k-vertex ogre at
  // 1280x720.
  std::vector<render::OffsetBinding> blendFrame(int frame);
  // The raster pass's bindings with all three layers, composed into one
  // buffer per instance (blendFrame(frame) when the store is not layered).
  std::vector<render::OffsetBinding> blendFrame(int frame, const FrameLayers& layers);
  // The frame's offsets of `instance` (edited), all three layers, submitted
  // and waited for, into a new buffer (0 where nothing contributes): the
  // editor's base for a layered stroke.
  gpu::Buffer compose(std::size_t instance, int frame, const FrameLayers& layers);
  // A stroke's change added to a key buffer: key += after − before, one pass.
  void addChange(gpu::Buffer& key, const gpu::Buffer& after, const gpu::Buffer& before,
                 std::size_t instance);
  // A copy of `buffer` (one of `instance`'s buffers) in the current layout.
  gpu::Buffer copyOf(const gpu::Buffer& buffer, std::size_t instance) const;
  // Per light, the weight of each of the store's light keys (0 for other
  // lights' keys), fp64.
  std::vector<std::vector<double>> lightWeights(const FrameLayers& layers) const;

  // ---- seeds of new keys (the tracks' prepare) ----
  // Per edited instance, the blend of the keyframes around `frame` (none
  // when there is no keyframe yet), checked finite.
  std::vector<std::pair<std::size_t, gpu::Buffer>> timeSeeds(int frame);
  // Per edited instance, the blend of `light`'s keys at `direction` (0 in
  // other lights' columns, 0 where the light has no key), checked finite.
  std::vector<std::pair<std::size_t, gpu::Buffer>> lightSeeds(int light, glm::dvec3 direction);

 private:
  // Per light key, its fp32 weight in each column at the frame: its blend
  // weight (perLight, lightWeights) in the columns of its light, 0 in others.
  using KeyWeights = std::vector<std::array<float, gpu::layout::kOffsetSlots>>;
  KeyWeights lightKeyWeights(const std::vector<std::vector<double>>& perLight) const;
  // The light keys' dispatches accumulating into `out` (the first writes it
  // unless `wrote`); returns whether any ran or `wrote`.
  bool recordLightKeys(VkCommandBuffer cb, std::size_t instance, const KeyWeights& weights,
                       gpu::Buffer& out, bool wrote) const;
  // The frame's offsets of `instance`, all three layers, into `out`
  // (floatsPerKeyframe floats), recorded into `cb`; fp32, one dispatch per
  // contributing key. Returns false when nothing contributes (out untouched).
  bool recordCompose(VkCommandBuffer cb, std::size_t instance, int frame, const FrameLayers& layers,
                     const KeyWeights& weights, gpu::Buffer& out) const;
  void recordBlend(VkCommandBuffer cb, const gpu::Buffer& a, const gpu::Buffer& b, double t,
                   gpu::Buffer& out, std::size_t instance) const;
  // Per slot (2·light + channel), the column that holds it, or -1.
  std::array<std::int32_t, gpu::layout::kOffsetSlots> slotColumns() const;
  void dispatchLayers(VkCommandBuffer cb, const gpu::Buffer& a, const gpu::Buffer& b,
                      gpu::Buffer& out, std::size_t instance, std::uint32_t mode,
                      const std::array<float, gpu::layout::kOffsetSlots>& weights) const;
  std::uint32_t columnStride() const;

  OffsetStore& store_;
  gpu::Context& context_;
  std::vector<gpu::Buffer> frames_;    // per instance: the layered frame's offsets
  const gpu::ComputePipeline& blend_;  // shared per context (Context::computePipeline)
  const gpu::ComputePipeline& layersPass_;
};

}  // namespace locshade::session
