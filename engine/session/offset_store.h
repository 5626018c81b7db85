#pragma once
// The GPU side of the keyframe store: per edited instance, the offset
// buffers of every key ([glTF vertex][column] floats, column order of
// edit::ColumnSet), one track per kind of key (session/key_tracks.h) behind
// one contract. It follows the rules of edit::KeyframeTimeline /
// edit::ColumnSet and grows and shrinks by exactly one step at a time (a key,
// a column, an instance), which is what a stroke and its undo need.
// Instances no stroke touched hold no buffers; a (light, channel) pair
// nothing edits has no column. What a frame's offsets are (the blend of the
// keys) is the frame composer's (session/composer.h).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "edit/keyframes.h"
#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "session/key_tracks.h"
#include "session/keys.h"

namespace locshade::session {

class OffsetStore {
 public:
  // vertexCounts: glTF vertices of each instance of the scene.
  OffsetStore(gpu::Context& context, std::vector<std::uint32_t> vertexCounts);
  ~OffsetStore();
  OffsetStore(const OffsetStore&) = delete;
  OffsetStore& operator=(const OffsetStore&) = delete;

  gpu::Context& context() const { return context_; }
  const edit::ColumnSet& columns() const { return columns_; }
  std::size_t instanceCount() const { return edited_.size(); }
  std::uint32_t vertexCount(std::size_t instance) const { return vertexCounts_[instance]; }
  bool edited(std::size_t instance) const { return edited_[instance]; }
  // Floats in one key buffer of `instance`: vertices × max(columns, 1).
  std::size_t floatsPerKeyframe(std::size_t instance) const;
  // The bytes of every key buffer: time and light keys on each edited
  // instance, each expression delta on its own (what the memory budget
  // counts for strokes, session/memory.h).
  std::uint64_t bytes() const;
  // A new key buffer of `instance` in the current layout: uninitialised, or 0.
  gpu::Buffer newBuffer(std::size_t instance) const;
  gpu::Buffer zeroBuffer(std::size_t instance) const;

  // ---- keys: one track per kind, one contract (key_tracks.h) ----
  KeyTrack& track(edit::KeyKind kind);
  const KeyTrack& track(edit::KeyKind kind) const;
  std::optional<std::size_t> find(const KeyRef& key) const { return track(key.kind).find(key); }
  PendingKey prepare(const KeyRef& key, FrameComposer& composer) const {
    return track(key.kind).prepare(key, composer);
  }
  std::size_t insert(PendingKey pending) {
    return track(pending.key.kind).insert(std::move(pending));
  }
  // Removes `key` (which the store has) and hands back its buffers.
  PendingKey remove(const KeyRef& key) { return track(key.kind).remove(*find(key)); }
  // `key`'s buffer of `instance` (the store has the key; time and light keys
  // need the instance edited).
  gpu::Buffer& buffer(std::size_t instance, const KeyRef& key) {
    return track(key.kind).buffer(instance, *find(key));
  }
  const gpu::Buffer& buffer(std::size_t instance, const KeyRef& key) const {
    return track(key.kind).buffer(instance, *find(key));
  }

  // ---- the shape (one step each) ----
  // Adds the last column (a GPU pass re-lays out every buffer: existing
  // columns bit for bit, the new one 0); returns its index.
  std::uint32_t addColumn(edit::ColumnKey key);
  void removeLastColumn();
  // Zero buffers for every key of an unedited instance, or none any more.
  void addInstance(std::size_t instance);
  void removeInstance(std::size_t instance);

  // ---- reading ----
  const TimeKeys& timeKeys() const { return time_; }
  const edit::KeyframeTimeline& timeline() const { return time_.timeline(); }
  const std::vector<int>& keyframes() const { return time_.timeline().frames(); }
  const std::vector<KeyRef>& lightKeys() const { return lights_.keys(); }
  const std::vector<KeyRef>& deltas() const { return deltas_.keys(); }
  // Whether any key besides time keys exists (a frame's offsets are then
  // composed by a pass, not mixed by the raster pass: composer.h).
  bool layered() const { return lights_.size() > 0 || deltas_.size() > 0; }
  // Key buffers by index, and the same read back (empty when unedited).
  const gpu::Buffer& keys(std::size_t instance, std::size_t k) const {
    return time_.buffer(instance, k);
  }
  const gpu::Buffer& lightKey(std::size_t instance, std::size_t k) const {
    return lights_.buffer(instance, k);
  }
  const gpu::Buffer& delta(std::size_t d) const {
    return deltas_.buffer(deltas_.key(d).instance, d);
  }
  // Writable, for tests that fill keys with chosen values.
  gpu::Buffer& lightKey(std::size_t instance, std::size_t k) { return lights_.buffer(instance, k); }
  gpu::Buffer& delta(std::size_t d) { return deltas_.buffer(deltas_.key(d).instance, d); }
  std::vector<float> keyframeOffsets(std::size_t instance, std::size_t k) const;
  std::vector<float> lightKeyOffsets(std::size_t instance, std::size_t k) const;
  std::vector<float> deltaOffsets(std::size_t d) const;

 private:
  gpu::Buffer newBuffer(std::size_t instance, std::size_t columns) const;
  void relayout(std::size_t columnsIn, std::size_t columnsOut);

  gpu::Context& context_;
  std::vector<std::uint32_t> vertexCounts_;
  edit::ColumnSet columns_;
  std::vector<bool> edited_;
  TimeKeys time_;
  LightKeys lights_;
  ExpressionDeltas deltas_;
  const gpu::ComputePipeline& columnsPass_;  // shared per context (Context::computePipeline)
};

}  // namespace locshade::session
