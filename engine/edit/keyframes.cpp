#include "edit/keyframes.h"

#include <algorithm>
#include <cassert>

namespace locshade::edit {

BlendKey blendKeyAt(std::span<const int> keyframes, int frame) {
  if (keyframes.empty() || frame <= keyframes.front()) return {0, 0, 0.0};
  if (frame >= keyframes.back()) return {keyframes.size() - 1, keyframes.size() - 1, 0.0};
  const auto b = static_cast<std::size_t>(
      std::upper_bound(keyframes.begin(), keyframes.end(), frame) - keyframes.begin());
  const std::size_t a = b - 1;
  return {a, b, double(frame - keyframes[a]) / double(keyframes[b] - keyframes[a])};
}

std::optional<std::size_t> KeyframeTimeline::find(int frame) const {
  const std::size_t k = insertionIndex(frame);
  if (k < frames_.size() && frames_[k] == frame) return k;
  return std::nullopt;
}

std::size_t KeyframeTimeline::insertionIndex(int frame) const {
  return static_cast<std::size_t>(std::lower_bound(frames_.begin(), frames_.end(), frame) -
                                  frames_.begin());
}

std::size_t KeyframeTimeline::insert(int frame) {
  assert(!find(frame));
  const std::size_t k = insertionIndex(frame);
  frames_.insert(frames_.begin() + static_cast<std::ptrdiff_t>(k), frame);
  return k;
}

void KeyframeTimeline::erase(std::size_t k) {
  assert(k < frames_.size());
  frames_.erase(frames_.begin() + static_cast<std::ptrdiff_t>(k));
}

std::optional<std::uint32_t> ColumnSet::find(ColumnKey key) const {
  const auto it = std::find(keys_.begin(), keys_.end(), key);
  if (it == keys_.end()) return std::nullopt;
  return static_cast<std::uint32_t>(it - keys_.begin());
}

std::uint32_t ColumnSet::add(ColumnKey key) {
  assert(!find(key));
  keys_.push_back(key);
  return static_cast<std::uint32_t>(keys_.size() - 1);
}

void ColumnSet::removeLast() {
  assert(!keys_.empty());
  keys_.pop_back();
}

}  // namespace locshade::edit
