#pragma once
// Internal to scene::load: nodes, the default scene's roots and instances,
// skins, cameras and KHR_lights_punctual lights.
#include <vector>

#include "scene/load_context.h"
#include "scene/scene.h"

namespace locshade::scene::detail {

// Every perspective camera; `remap` gets, per glTF camera, its index in the
// result or -1 for a skipped orthographic camera.
std::vector<Camera> loadCameras(const LoadContext& ctx, std::vector<int>& remap);

// Every KHR_lights_punctual light.
std::vector<Light> loadLights(const LoadContext& ctx);

// Every skin: joints (valid, distinct nodes) and inverse bind matrices.
std::vector<Skin> loadSkins(const LoadContext& ctx);

// Every node with its references, transform and morph weights checked, and
// parents filled in. Each node has at most one parent, is not its own child
// and the graph has no cycles. A node whose mesh is skinned needs a skin
// whose joint list covers every JOINTS_0 value.
std::vector<Node> loadNodes(const LoadContext& ctx, const std::vector<Mesh>& meshes,
                            const std::vector<Skin>& skins, const std::vector<int>& cameraRemap,
                            std::size_t lightCount);

// Root nodes of the default scene (`scene`, else scene 0, else every node
// without a parent). Checks every scene's node list.
std::vector<int> loadRoots(const LoadContext& ctx, const std::vector<Node>& nodes);

// Triangle primitives reachable from `roots`, depth-first, without recursion.
std::vector<Instance> collectInstances(const std::vector<Node>& nodes,
                                       const std::vector<int>& roots,
                                       const std::vector<Mesh>& meshes);

}  // namespace locshade::scene::detail
