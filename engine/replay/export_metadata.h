#pragma once
// The metadata of an export (docs/export-metadata.md): what the offset
// attributes mean and everything locshade shaded the shot with (keyframes,
// columns, camera and lights per frame, the toon model), so that another
// player reproduces the engine's frames. Every export format attaches it the
// same way.
#include <nlohmann/json.hpp>

#include "session/offset_store.h"
#include "session/shot.h"

namespace locshade::replay {

// extras.locshade for `shot` with the offsets of `store` (version 1). Camera and
// lights are given per frame of the shot (0 .. frameCount-1) as locshade
// resolved them, with runs of equal values reduced to their first and last
// frame; `defaultScene` is the glTF scene the shot was shaded in.
nlohmann::json exportMetadata(const session::Shot& shot, const session::OffsetStore& store,
                              int defaultScene);

// Attaches `locshade` to `gltf` where every known reader finds it: the root's
// extras.locshade, and extras.locshade of every scene (three.js exposes a
// scene's extras as userData, Blender as the scene's custom properties,
// trimesh as scene.metadata; the root's only three.js, through
// parser.json). asset.generator becomes locshade's; the input's generator is
// kept as asset.extras.source_generator (the first one: a re-export keeps
// it). Extras that are not objects are kept under "original".
void attachMetadata(nlohmann::json& gltf, const nlohmann::json& locshade);

// The default scene of a glTF document as scene::load picks it: `scene`,
// else 0; -1 when it has no scenes.
int defaultSceneIndex(const nlohmann::json& gltf);

}  // namespace locshade::replay
