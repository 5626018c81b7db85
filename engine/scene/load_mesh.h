#pragma once
// Internal to scene::load: materials and meshes (triangle primitives with
// normals, base colours, skin attributes and morph targets).
#include <vector>

#include "scene/load_context.h"
#include "scene/load_image.h"
#include "scene/scene.h"

namespace locshade::scene::detail {

// Every material: name and (finite) baseColorFactor.
std::vector<Material> loadMaterials(const LoadContext& ctx);

// Every mesh, keeping only triangle primitives. `textures` has one entry per
// material (loadBaseColorTextures).
std::vector<Mesh> loadMeshes(const LoadContext& ctx, const std::vector<Material>& materials,
                             const std::vector<BaseColorTexture>& textures);

}  // namespace locshade::scene::detail
