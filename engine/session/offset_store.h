#pragma once
// The GPU side of the keyframe store: per edited instance, one offset buffer
// per keyframe ([glTF vertex][column] floats, column order of
// edit::ColumnSet), and which two the raster pass mixes for a frame. It follows
// the rules of edit::KeyframeTimeline / edit::ColumnSet and can grow and
// shrink by exactly one step at a time (a keyframe, a column, an instance),
// which is what a stroke and its undo need. Instances no stroke touched hold
// no buffers; a (light, channel) pair nothing edits has no column.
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

namespace locshade::session {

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

 private:
  struct Instance {
    std::vector<gpu::Buffer> keys;  // parallel to timeline_
  };
  gpu::Buffer newKeyBuffer(std::size_t instance, std::size_t columns) const;
  void relayout(std::size_t columnsIn, std::size_t columnsOut);

  gpu::Context& context_;
  std::vector<std::uint32_t> vertexCounts_;
  edit::KeyframeTimeline timeline_;
  edit::ColumnSet columns_;
  std::vector<std::unique_ptr<Instance>> instances_;
  const gpu::ComputePipeline& blend_;  // shared per context (Context::computePipeline)
  const gpu::ComputePipeline& columnsPass_;
};

}  // namespace locshade::session
