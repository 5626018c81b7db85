#pragma once
// The keys of one kind and their buffers, behind one contract that every
// kind keeps (a new kind of key is one more track):
// - find: the index of a key (KeyRef::sameKey), if the store has it;
// - prepare: the buffers a new key starts from, per instance, seeded by the
//   kind's own rule (the blend of the keys there at its place); changes
//   nothing, so a stroke can still be refused after it;
// - insert / remove: one key in or out, its buffers handed over (remove hands
//   them back for redo);
// - buffer: the key's [glTF vertex][column] floats of an instance.
// The store (session/offset_store.h) owns the tracks and the shape they share
// (columns, edited instances); seeding runs the frame composer's passes
// (session/composer.h).
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "edit/keyframes.h"
#include "gpu/buffer.h"
#include "session/keys.h"

namespace locshade::session {

class OffsetStore;
class FrameComposer;

class KeyTrack {
 public:
  explicit KeyTrack(OffsetStore& store) : store_(store) {}
  virtual ~KeyTrack() = default;
  KeyTrack(const KeyTrack&) = delete;
  KeyTrack& operator=(const KeyTrack&) = delete;

  virtual std::size_t size() const = 0;
  virtual KeyRef key(std::size_t k) const = 0;
  virtual std::optional<std::size_t> find(const KeyRef& key) const = 0;
  virtual PendingKey prepare(const KeyRef& key, FrameComposer& composer) const = 0;
  // Inserts a key prepared against the store as it is now (same keys,
  // columns and edited instances); returns its index.
  virtual std::size_t insert(PendingKey pending) = 0;
  virtual PendingKey remove(std::size_t k) = 0;
  virtual gpu::Buffer& buffer(std::size_t instance, std::size_t k) = 0;
  const gpu::Buffer& buffer(std::size_t instance, std::size_t k) const {
    return const_cast<KeyTrack&>(*this).buffer(instance, k);
  }
  // An instance becomes edited (zero buffers for every key of the track
  // that has one per instance) or stops being.
  virtual void addInstance(std::size_t instance) = 0;
  virtual void removeInstance(std::size_t instance) = 0;
  // Every buffer, with the instance it belongs to (column relayout).
  virtual void forEachBuffer(const std::function<void(std::size_t, gpu::Buffer&)>& visit) = 0;

 protected:
  OffsetStore& store_;
};

// The paper's keyframes: one buffer per keyframe and edited instance, in
// frame order (edit::KeyframeTimeline), blended in time (shaders/blend.comp).
// A new keyframe starts from the blend of the keyframes around its frame
// (spec "Keyframe seeding"); the first starts at 0.
class TimeKeys final : public KeyTrack {
 public:
  TimeKeys(OffsetStore& store, std::size_t instances) : KeyTrack(store), buffers_(instances) {}
  const edit::KeyframeTimeline& timeline() const { return timeline_; }
  std::size_t size() const override { return timeline_.size(); }
  KeyRef key(std::size_t k) const override { return KeyRef::time(timeline_.frames()[k]); }
  std::optional<std::size_t> find(const KeyRef& key) const override;
  PendingKey prepare(const KeyRef& key, FrameComposer& composer) const override;
  std::size_t insert(PendingKey pending) override;
  PendingKey remove(std::size_t k) override;
  using KeyTrack::buffer;
  gpu::Buffer& buffer(std::size_t instance, std::size_t k) override;
  void addInstance(std::size_t instance) override;
  void removeInstance(std::size_t instance) override;
  void forEachBuffer(const std::function<void(std::size_t, gpu::Buffer&)>& visit) override;

 private:
  edit::KeyframeTimeline timeline_;
  std::vector<std::vector<gpu::Buffer>> buffers_;  // [instance][keyframe]
};

// Light-direction keys: one buffer per key and edited instance, in creation
// order; keys of one light blend by its direction (edit/light_keys.h). A new
// key starts from the blend of its light's keys at its direction.
class LightKeys final : public KeyTrack {
 public:
  LightKeys(OffsetStore& store, std::size_t instances) : KeyTrack(store), buffers_(instances) {}
  const std::vector<KeyRef>& keys() const { return keys_; }
  std::size_t size() const override { return keys_.size(); }
  KeyRef key(std::size_t k) const override { return keys_.at(k); }
  std::optional<std::size_t> find(const KeyRef& key) const override;
  PendingKey prepare(const KeyRef& key, FrameComposer& composer) const override;
  std::size_t insert(PendingKey pending) override;  // appended
  PendingKey remove(std::size_t k) override;        // the newest (undo)
  using KeyTrack::buffer;
  gpu::Buffer& buffer(std::size_t instance, std::size_t k) override;
  void addInstance(std::size_t instance) override;
  void removeInstance(std::size_t instance) override;
  void forEachBuffer(const std::function<void(std::size_t, gpu::Buffer&)>& visit) override;

 private:
  std::vector<KeyRef> keys_;
  std::vector<std::vector<gpu::Buffer>> buffers_;  // [instance][key]
};

// Expression deltas: one buffer per delta, of its own instance only, in
// creation order. A new delta starts at 0 (it adds nothing at weight 0).
class ExpressionDeltas final : public KeyTrack {
 public:
  explicit ExpressionDeltas(OffsetStore& store) : KeyTrack(store) {}
  const std::vector<KeyRef>& keys() const { return keys_; }
  std::size_t size() const override { return keys_.size(); }
  KeyRef key(std::size_t k) const override { return keys_.at(k); }
  std::optional<std::size_t> find(const KeyRef& key) const override;
  PendingKey prepare(const KeyRef& key, FrameComposer& composer) const override;
  std::size_t insert(PendingKey pending) override;  // appended
  PendingKey remove(std::size_t k) override;        // the newest (undo)
  // The buffer of delta k (`instance` must be its own).
  using KeyTrack::buffer;
  gpu::Buffer& buffer(std::size_t instance, std::size_t k) override;
  void addInstance(std::size_t) override {}  // a delta is made with its buffer
  void removeInstance(std::size_t) override {}
  void forEachBuffer(const std::function<void(std::size_t, gpu::Buffer&)>& visit) override;

 private:
  std::vector<KeyRef> keys_;
  std::vector<gpu::Buffer> buffers_;  // [delta]
};

}  // namespace locshade::session
