#pragma once
// The keyframe store's rules, on plain data (stroke-log spec, "Keyframes",
// "Keyframe seeding"): which keyframes exist, which two a frame blends and
// with what weight, and which (light, channel) pairs own an offset column.
// The GPU buffers that hold the offsets follow these (session::OffsetStore);
// blendOffset is the fp64 twin of the blend pass (shaders/blend.comp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "edit/stroke_log.h"

namespace locshade::edit {

// Frame `frame` shows (1 − t)·keyframe[a] + t·keyframe[b]: linear between the
// two keyframes around it, held (a = b, t = 0) before the first and after the
// last. With no keyframe, (0, 0, 0): nothing is edited. Two frames with equal
// keys have equal offsets.
struct BlendKey {
  std::size_t a = 0, b = 0;
  double t = 0.0;
  bool operator==(const BlendKey&) const = default;
};

// keyframes: ascending, distinct.
BlendKey blendKeyAt(std::span<const int> keyframes, int frame);

// The blend of one value, in fp64 (the twin of blend.comp's fp32 mix).
inline double blendOffset(double a, double b, double t) {
  return (1.0 - t) * a + t * b;
}

// The keyframes of a shot: distinct frames, ascending. A new keyframe starts
// as the blend (blendKeyAt) of the keyframes that exist when it is created,
// in log order, not frame order (spec "Keyframe seeding").
class KeyframeTimeline {
 public:
  const std::vector<int>& frames() const { return frames_; }
  std::size_t size() const { return frames_.size(); }
  bool empty() const { return frames_.empty(); }
  // The index of keyframe `frame`, if it exists.
  std::optional<std::size_t> find(int frame) const;
  // Where keyframe `frame` is or would be inserted.
  std::size_t insertionIndex(int frame) const;
  // Inserts `frame` (not present yet); returns its index.
  std::size_t insert(int frame);
  // Removes keyframe `k` (< size()).
  void erase(std::size_t k);
  BlendKey blendKey(int frame) const { return blendKeyAt(frames_, frame); }

 private:
  std::vector<int> frames_;
};

// What one offset column edits: a light's diffuse (L·N) or specular (H·N) term.
struct ColumnKey {
  int light = 0;
  Channel channel = Channel::Diffuse;
  bool operator==(const ColumnKey&) const = default;
};
inline ColumnKey columnKeyOf(const Stroke& stroke) {
  return {stroke.light, stroke.channel};
}

// The (light, channel) pairs some stroke edited, in order of first use (the
// column order of every offset buffer and of the export). A pair no stroke
// edits has no column.
class ColumnSet {
 public:
  const std::vector<ColumnKey>& keys() const { return keys_; }
  std::size_t size() const { return keys_.size(); }
  std::optional<std::uint32_t> find(ColumnKey key) const;
  // Appends `key` (not present yet); returns its column.
  std::uint32_t add(ColumnKey key);
  // Removes the last column (undoing the add that made it).
  void removeLast();

 private:
  std::vector<ColumnKey> keys_;
};

}  // namespace locshade::edit
