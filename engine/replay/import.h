#pragma once
// Reading an edited-scene export back (docs/export-metadata.md): the
// per-keyframe offsets it carries, as the Editor laid them out.
#include <optional>
#include <utility>
#include <vector>

#include "edit/keyframes.h"
#include "scene/scene.h"
#include "session/offset_store.h"

namespace locshade::replay {

struct ImportedOffsets {
  double fps = 24.0;
  int animation = -1;                    // -1: the rest pose
  std::vector<int> keyframes;            // ascending frames
  std::vector<edit::ColumnKey> columns;  // (light, channel), the store's column order
  // Light-direction keys, in the store's order; empty without.
  std::vector<session::KeyRef> lightKeys;
  // Per instance of the scene, per key: vertexCount * columns.size() floats
  // laid out [glTF vertex][column] (Editor::keyframeOffsets): the keyframes,
  // then the light keys, then the instance's expression deltas; empty when
  // the instance carries no offsets.
  std::vector<std::vector<std::vector<float>>> offsets;
  // Per instance, the morph target of each of its expression deltas.
  std::vector<std::vector<int>> deltaTargets;
};

// The offsets of `scene`, loaded by scene::load from an export; nullopt when
// the file has no extras.locshade (the root's, else the default scene's).
// Re-reads scene.source through the loader's containment gate. Throws
// locshade::Error naming the file and field when extras.locshade or an
// offset attribute is malformed (wrong type or count, a missing attribute, a
// non-finite value).
std::optional<ImportedOffsets> readEditedOffsets(const scene::Scene& scene);

}  // namespace locshade::replay
