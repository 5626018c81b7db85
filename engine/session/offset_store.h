#pragma once
// The GPU side of the keyframe store: per edited instance, one offset buffer
// per keyframe ([glTF vertex][column] floats, column order of
// edit::ColumnSet), and which two the raster pass mixes for a frame. It follows
// the rules of edit::KeyframeTimeline / edit::ColumnSet and can grow and
// shrink by exactly one step at a time (a keyframe, a column, an instance),
// which is what a stroke and its undo need. Instances no stroke touched hold
// no buffers; a (light, channel) pair nothing edits has no column.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "edit/keyframes.h"
#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "render/renderer.h"
#include "shaders/layout.h"

namespace locshade::session {

// A light-direction key (issue 15): the direction of light `light` at the
// frame of the stroke that made it (unit, as the shot resolves it). Keys of one
// light blend by that light's direction (edit/light_keys.h).
struct LightKeyId {
  int light = 0;
  glm::dvec3 direction{0.0, 0.0, -1.0};
  int frame = 0;  // the frame of the stroke that made it (for the report)
};

// An expression delta: morph target `target` of instance `instance`, added
// with that target's weight (o = o_neutral + Σ_j w_j·Δo_j).
struct DeltaId {
  std::size_t instance = 0;
  int target = 0;
  bool operator==(const DeltaId&) const = default;
};

// What a frame's light and expression keys blend by: the direction of each
// light of the frame (nullopt: not directional, its light keys contribute
// nothing), and per instance the morph weights in effect (empty: none).
struct FrameLayers {
  std::vector<std::optional<glm::dvec3>> lightDirections;
  std::vector<std::vector<float>> morphWeights;
};

class OffsetStore {
 public:
  // vertexCounts: glTF vertices of each instance of the scene.
  OffsetStore(gpu::Context& context, std::vector<std::uint32_t> vertexCounts);
  ~OffsetStore();
  OffsetStore(const OffsetStore&) = delete;
  OffsetStore& operator=(const OffsetStore&) = delete;

  const edit::KeyframeTimeline& timeline() const { return timeline_; }
  const std::vector<int>& keyframes() const { return timeline_.frames(); }
  const edit::ColumnSet& columns() const { return columns_; }
  std::size_t instanceCount() const { return instances_.size(); }
  std::uint32_t vertexCount(std::size_t instance) const { return vertexCounts_[instance]; }
  bool edited(std::size_t instance) const { return instances_[instance] != nullptr; }
  // Floats in one keyframe buffer of `instance`: vertices × max(columns, 1).
  std::size_t floatsPerKeyframe(std::size_t instance) const;

  // Keyframe k's buffer of an edited instance ([vertex][columns], host-mapped).
  gpu::Buffer& keys(std::size_t instance, std::size_t k);
  const gpu::Buffer& keys(std::size_t instance, std::size_t k) const;
  // The same read back; empty when the instance is unedited.
  std::vector<float> keyframeOffsets(std::size_t instance, std::size_t k) const;

  // ---- growing and shrinking (one step each) ----
  // A keyframe not yet in the store: the offsets it starts from, per edited
  // instance, the GPU blend of the keyframes that exist now at its frame
  // (spec "Keyframe seeding"). Making one changes nothing in the store.
  struct PendingKeyframe {
    int frame = 0;
    std::vector<std::pair<std::size_t, gpu::Buffer>> buffers;  // (instance, seed)
    // The seed of `instance` (nullptr: unedited, its keyframe starts at 0).
    const gpu::Buffer* seedOf(std::size_t instance) const;
  };
  PendingKeyframe prepareKeyframe(int frame);
  // Inserts a prepared keyframe (made against the store as it is now: same
  // keyframes, columns and edited instances); returns its index.
  std::size_t insertKeyframe(PendingKeyframe pending);
  // Removes keyframe k and hands back its buffers, for insertKeyframe.
  PendingKeyframe removeKeyframe(std::size_t k);
  // Adds the last column (a GPU pass re-lays out every buffer: existing
  // columns bit for bit, the new one 0); returns its index.
  std::uint32_t addColumn(edit::ColumnKey key);
  void removeLastColumn();
  // Zero buffers for every keyframe of an unedited instance.
  void addInstance(std::size_t instance);
  void removeInstance(std::size_t instance);

  // ---- frames ----
  edit::BlendKey blendKey(int frame) const { return timeline_.blendKey(frame); }
  // The offsets of `frame` for the raster pass, per edited instance (empty
  // when nothing is edited): the two keyframe buffers around the frame as
  // they are, with the weight t and which column holds each slot
  // (2·light + channel); the raster pass's vertex stage mixes them
  // (shaders/toon_vertex.glsl, mix(a, b, t); key a alone at a keyframe or
  // outside the keyed range). No pass and no submit: a blend pass into a
  // frame buffer took 4.8 ms of a 37 ms frame on the 62k-vertex ogre at
  // 1280x720.
  std::vector<render::OffsetBinding> blendFrame(int frame);

  // ---- light keys and expression deltas (issue 15) ----
  // A frame's offsets are the sum of three layers: the time keys' blend (as
  // above), the light keys' blend by the frame's light directions, and the
  // expression deltas times the frame's morph weights. Without light keys and
  // deltas the last two are skipped (no pass, no binding), and blendFrame is
  // the time keys' path bit for bit.
  bool layered() const { return !lightKeys_.empty() || !deltas_.empty(); }
  const std::vector<LightKeyId>& lightKeys() const { return lightKeys_; }
  const std::vector<DeltaId>& deltas() const { return deltas_; }
  // The key of `light` at exactly `direction`, if there is one.
  std::optional<std::size_t> findLightKey(int light, glm::dvec3 direction) const;
  std::optional<std::size_t> findDelta(DeltaId id) const;
  // The buffers of light key k / delta d of an edited instance ([vertex][columns]).
  gpu::Buffer& lightKey(std::size_t instance, std::size_t k);
  const gpu::Buffer& lightKey(std::size_t instance, std::size_t k) const;
  gpu::Buffer& delta(std::size_t d);
  const gpu::Buffer& delta(std::size_t d) const;
  std::vector<float> lightKeyOffsets(std::size_t instance, std::size_t k) const;
  std::vector<float> deltaOffsets(std::size_t d) const;

  // Per light, the weight of each of the store's keys (0 for other lights' keys).
  std::vector<std::vector<double>> lightWeights(const FrameLayers& layers) const;

  // A light key not yet in the store, seeded per edited instance with the
  // blend of its light's keys at its direction (0 in other lights' columns).
  struct PendingLightKey {
    LightKeyId id;
    std::vector<std::pair<std::size_t, gpu::Buffer>> buffers;  // (instance, seed)
  };
  PendingLightKey prepareLightKey(LightKeyId id);
  std::size_t insertLightKey(PendingLightKey pending);  // appended; returns its index
  PendingLightKey removeLightKey(std::size_t k);
  // A zero delta for an edited instance; removing hands nothing back (a
  // delta is 0 where it is made, so redo makes it again and rewrites).
  std::size_t addDelta(DeltaId id);
  void removeDelta(std::size_t d);

  // The frame's offsets of `instance` (edited), all three layers, submitted
  // and waited for, into a new buffer (0 where nothing contributes); the
  // editor's base for a layered stroke.
  gpu::Buffer compose(std::size_t instance, int frame, const FrameLayers& layers);
  // A copy of `buffer` (one of `instance`'s [vertex][columns] buffers).
  gpu::Buffer copyOf(const gpu::Buffer& buffer, std::size_t instance) const;
  // A stroke's change added to a key buffer: key += after − before, one pass.
  void addChange(gpu::Buffer& key, const gpu::Buffer& after, const gpu::Buffer& before,
                 std::size_t instance);
  // The raster pass's bindings with all three layers (blendFrame(frame) when
  // the store is not layered).
  std::vector<render::OffsetBinding> blendFrame(int frame, const FrameLayers& layers);
  // The fp64 twin of the frame's offsets of instance `i`, column c, vertex v;
  // perLight: lightWeights(layers).
  double composeReference(std::size_t instance, int frame, const FrameLayers& layers,
                          const std::vector<std::vector<double>>& perLight, std::uint32_t vertex,
                          std::uint32_t column) const;

 private:
  struct Instance {
    std::vector<gpu::Buffer> keys;       // parallel to timeline_
    std::vector<gpu::Buffer> lightKeys;  // parallel to lightKeys_
    gpu::Buffer frame;                   // the layered frame's offsets (blendFrame)
  };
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
  // Per slot (2·light + channel), the column that holds it, or -1.
  std::array<std::int32_t, gpu::layout::kOffsetSlots> slotColumns() const;
  void dispatchLayers(VkCommandBuffer cb, const gpu::Buffer& a, const gpu::Buffer& b,
                      gpu::Buffer& out, std::size_t instance, std::uint32_t mode,
                      const std::array<float, gpu::layout::kOffsetSlots>& weights) const;
  gpu::Buffer newKeyBuffer(std::size_t instance, std::size_t columns) const;
  void relayout(std::size_t columnsIn, std::size_t columnsOut);

  gpu::Context& context_;
  std::vector<std::uint32_t> vertexCounts_;
  edit::KeyframeTimeline timeline_;
  edit::ColumnSet columns_;
  std::vector<std::unique_ptr<Instance>> instances_;
  std::vector<LightKeyId> lightKeys_;      // creation order
  std::vector<DeltaId> deltas_;            // creation order
  std::vector<gpu::Buffer> deltaBuffers_;  // parallel to deltas_
  const gpu::ComputePipeline& blend_;      // shared per context (Context::computePipeline)
  const gpu::ComputePipeline& columnsPass_;
  const gpu::ComputePipeline& layersPass_;
};

}  // namespace locshade::session
