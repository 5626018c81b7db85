#pragma once
// Internal to scene::load: animations (samplers decoded, channels checked).
#include <vector>

#include "scene/load_context.h"
#include "scene/scene.h"

namespace locshade::scene::detail {

// Every animation. Input times must be finite and strictly increasing (equal
// times are an error); CUBICSPLINE needs at least 2 keys and 3 output elements
// per key. Channels without a target node are skipped; a weights channel
// needs a node whose mesh has that many morph targets.
std::vector<Animation> loadAnimations(const LoadContext& ctx, const std::vector<Node>& nodes,
                                      const std::vector<Mesh>& meshes);

}  // namespace locshade::scene::detail
