#pragma once
// What an edit is keyed to, as one shape for every kind (stroke-log "key"):
// a key of the offset store names the buffer a stroke writes, and every kind
// of key keeps the same store contract (session/key_tracks.h: find, prepare,
// insert, remove, buffer), so a stroke, its undo and its redo treat all kinds
// alike.
#include <cstddef>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "edit/stroke_log.h"
#include "gpu/buffer.h"

namespace locshade::session {

// A key of the offset store. Which fields matter follows `kind`:
// - Time: `frame`, a keyframe of the paper's timeline;
// - Light: `light` and `direction` (unit, that light's direction at the frame
//   of the stroke that made the key, which `frame` records for the report and
//   the export); keys of one light blend by its direction (edit/light_keys.h);
// - Expression: morph target `target` of instance `instance`, a delta added
//   with that target's weight (o = o_neutral + Σ_j w_j·Δo_j).
struct KeyRef {
  edit::KeyKind kind = edit::KeyKind::Time;
  int frame = 0;
  int light = 0;
  glm::dvec3 direction{0.0, 0.0, -1.0};
  std::size_t instance = 0;
  int target = -1;

  static KeyRef time(int frame) { return {edit::KeyKind::Time, frame}; }
  static KeyRef lightKey(int light, glm::dvec3 direction, int frame) {
    return {edit::KeyKind::Light, frame, light, direction};
  }
  static KeyRef delta(std::size_t instance, int target) {
    KeyRef key;
    key.kind = edit::KeyKind::Expression;
    key.instance = instance;
    key.target = target;
    return key;
  }
  // Whether `other` is the same key: time keys by frame, light keys by light
  // and exact direction, deltas by instance and target.
  bool sameKey(const KeyRef& other) const;
};

// A key's buffers outside the store: made by a track's prepare() (the
// offsets a new key starts from, per instance) or handed back by remove()
// (kept while a stroke is undone, for redo). Each buffer is [glTF vertex]
// [column] floats in the store's column layout when it was made.
struct PendingKey {
  KeyRef key;
  std::vector<std::pair<std::size_t, gpu::Buffer>> buffers;  // (instance, buffer)
  // The buffer of `instance`, or nullptr (an instance the key has none for
  // starts at 0).
  const gpu::Buffer* bufferOf(std::size_t instance) const;
  std::size_t bytes() const;
};

}  // namespace locshade::session
