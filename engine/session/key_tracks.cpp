#include "session/key_tracks.h"

#include <algorithm>
#include <cassert>

#include "session/composer.h"
#include "session/offset_store.h"

namespace locshade::session {
namespace {

// Takes the buffer of `instance` out of `pending` (nullopt: it has none).
std::optional<gpu::Buffer> take(PendingKey& pending, std::size_t instance) {
  for (auto& [i, buffer] : pending.buffers)
    if (i == instance) return std::move(buffer);
  return std::nullopt;
}

}  // namespace

// ---- time keys ----

std::optional<std::size_t> TimeKeys::find(const KeyRef& key) const {
  return timeline_.find(key.frame);
}

PendingKey TimeKeys::prepare(const KeyRef& key, FrameComposer& composer) const {
  assert(!find(key));
  return {key, composer.timeSeeds(key.frame)};
}

std::size_t TimeKeys::insert(PendingKey pending) {
  const std::size_t k = timeline_.insert(pending.key.frame);
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    if (!store_.edited(i)) continue;
    std::optional<gpu::Buffer> seed = take(pending, i);
    assert(seed || timeline_.size() == 1);  // only the first keyframe starts at 0
    auto& keys = buffers_[i];
    keys.insert(keys.begin() + static_cast<std::ptrdiff_t>(k),
                seed ? std::move(*seed) : store_.zeroBuffer(i));
  }
  return k;
}

PendingKey TimeKeys::remove(std::size_t k) {
  PendingKey removed{key(k), {}};
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    if (!store_.edited(i)) continue;
    auto& keys = buffers_[i];
    removed.buffers.emplace_back(i, std::move(keys[k]));
    keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(k));
  }
  timeline_.erase(k);
  return removed;
}

gpu::Buffer& TimeKeys::buffer(std::size_t instance, std::size_t k) {
  assert(store_.edited(instance) && k < timeline_.size());
  return buffers_[instance][k];
}

void TimeKeys::addInstance(std::size_t instance) {
  for (std::size_t k = 0; k < timeline_.size(); ++k)
    buffers_[instance].push_back(store_.zeroBuffer(instance));
}

void TimeKeys::removeInstance(std::size_t instance) {
  buffers_[instance].clear();
}

void TimeKeys::forEachBuffer(const std::function<void(std::size_t, gpu::Buffer&)>& visit) {
  for (std::size_t i = 0; i < buffers_.size(); ++i)
    for (gpu::Buffer& b : buffers_[i]) visit(i, b);
}

// ---- light keys ----

std::optional<std::size_t> LightKeys::find(const KeyRef& key) const {
  for (std::size_t k = 0; k < keys_.size(); ++k)
    if (keys_[k].sameKey(key)) return k;
  return std::nullopt;
}

PendingKey LightKeys::prepare(const KeyRef& key, FrameComposer& composer) const {
  assert(!find(key));
  return {key, composer.lightSeeds(key.light, key.direction)};
}

std::size_t LightKeys::insert(PendingKey pending) {
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    if (!store_.edited(i)) continue;
    std::optional<gpu::Buffer> seed = take(pending, i);
    assert(seed);
    buffers_[i].push_back(std::move(*seed));
  }
  keys_.push_back(pending.key);
  return keys_.size() - 1;
}

PendingKey LightKeys::remove(std::size_t k) {
  assert(k + 1 == keys_.size());  // undo removes the newest key
  PendingKey removed{keys_.at(k), {}};
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    if (!store_.edited(i)) continue;
    auto& keys = buffers_[i];
    removed.buffers.emplace_back(i, std::move(keys[k]));
    keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(k));
  }
  keys_.erase(keys_.begin() + static_cast<std::ptrdiff_t>(k));
  return removed;
}

gpu::Buffer& LightKeys::buffer(std::size_t instance, std::size_t k) {
  assert(store_.edited(instance) && k < keys_.size());
  return buffers_[instance][k];
}

void LightKeys::addInstance(std::size_t instance) {
  for (std::size_t k = 0; k < keys_.size(); ++k)
    buffers_[instance].push_back(store_.zeroBuffer(instance));
}

void LightKeys::removeInstance(std::size_t instance) {
  buffers_[instance].clear();
}

void LightKeys::forEachBuffer(const std::function<void(std::size_t, gpu::Buffer&)>& visit) {
  for (std::size_t i = 0; i < buffers_.size(); ++i)
    for (gpu::Buffer& b : buffers_[i]) visit(i, b);
}

// ---- expression deltas ----

std::optional<std::size_t> ExpressionDeltas::find(const KeyRef& key) const {
  for (std::size_t d = 0; d < keys_.size(); ++d)
    if (keys_[d].sameKey(key)) return d;
  return std::nullopt;
}

PendingKey ExpressionDeltas::prepare(const KeyRef& key, FrameComposer&) const {
  assert(!find(key));
  PendingKey pending{key, {}};
  pending.buffers.emplace_back(key.instance, store_.zeroBuffer(key.instance));
  return pending;
}

std::size_t ExpressionDeltas::insert(PendingKey pending) {
  std::optional<gpu::Buffer> buffer = take(pending, pending.key.instance);
  assert(buffer);
  keys_.push_back(pending.key);
  buffers_.push_back(std::move(*buffer));
  return keys_.size() - 1;
}

PendingKey ExpressionDeltas::remove(std::size_t d) {
  assert(d + 1 == keys_.size());  // undo removes the newest delta
  PendingKey removed{keys_[d], {}};
  removed.buffers.emplace_back(keys_[d].instance, std::move(buffers_[d]));
  keys_.erase(keys_.begin() + static_cast<std::ptrdiff_t>(d));
  buffers_.erase(buffers_.begin() + static_cast<std::ptrdiff_t>(d));
  return removed;
}

gpu::Buffer& ExpressionDeltas::buffer([[maybe_unused]] std::size_t instance, std::size_t d) {
  assert(d < keys_.size() && keys_[d].instance == instance);
  return buffers_[d];
}

void ExpressionDeltas::forEachBuffer(const std::function<void(std::size_t, gpu::Buffer&)>& visit) {
  for (std::size_t d = 0; d < keys_.size(); ++d) visit(keys_[d].instance, buffers_[d]);
}

}  // namespace locshade::session
