#include "scene/load_nodes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/type_ptr.hpp>

namespace locshade::scene::detail {

namespace {

// What every node's conversion checks its references against.
struct NodeRefs {
  const std::vector<Mesh>& meshes;
  const std::vector<Skin>& skins;
  const std::vector<int>& cameraRemap;
  std::size_t lightCount;
};

void requireSize(const LoadContext& ctx, const std::vector<double>& values, std::size_t size,
                 const std::string& where) {
  if (!values.empty() && values.size() != size) {
    ctx.fail(where,
             "has " + std::to_string(values.size()) + " values, not " + std::to_string(size));
  }
  ctx.requireFinite(values, where);
}

void loadTransform(const LoadContext& ctx, const tinygltf::Node& source, const std::string& where,
                   Node& node) {
  requireSize(ctx, source.matrix, 16, where + ".matrix");
  requireSize(ctx, source.translation, 3, where + ".translation");
  requireSize(ctx, source.rotation, 4, where + ".rotation");
  requireSize(ctx, source.scale, 3, where + ".scale");
  if (!source.matrix.empty()) {
    std::array<float, 16> m{};
    std::transform(source.matrix.begin(), source.matrix.end(), m.begin(),
                   [](double v) { return static_cast<float>(v); });
    node.matrix = glm::make_mat4(m.data());  // both column-major
  }
  const auto& t = source.translation;
  if (!t.empty()) node.translation = glm::vec3(t[0], t[1], t[2]);
  const auto& s = source.scale;
  if (!s.empty()) node.scale = glm::vec3(s[0], s[1], s[2]);
  const auto& r = source.rotation;
  if (!r.empty()) {
    const glm::dquat q(r[3], r[0], r[1], r[2]);  // glTF stores x, y, z, w
    const double length = glm::length(q);
    if (!(length > 0.0) || !std::isfinite(length))
      ctx.fail(where + ".rotation", "is not a rotation");
    node.rotation = glm::quat(q / length);
  }
}

int loadLightRef(const LoadContext& ctx, const tinygltf::Node& source, const std::string& where,
                 std::size_t lightCount) {
  const auto it = source.extensions.find("KHR_lights_punctual");
  if (it == source.extensions.end()) return -1;
  const std::string field = where + ".extensions.KHR_lights_punctual.light";
  const tinygltf::Value& ext = it->second;
  if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsInt()) {
    ctx.fail(field, "is missing or not an integer");
  }
  return static_cast<int>(ctx.ref(ext.Get("light").GetNumberAsInt(), lightCount, field, "lights"));
}

void loadWeights(const LoadContext& ctx, const tinygltf::Node& source, const std::string& where,
                 const NodeRefs& refs, Node& node) {
  if (source.weights.empty()) return;
  ctx.requireFinite(source.weights, where + ".weights");
  const std::size_t targets =
      node.mesh < 0 ? 0 : refs.meshes[static_cast<std::size_t>(node.mesh)].defaultWeights.size();
  if (source.weights.size() != targets) {
    ctx.fail(where + ".weights", std::to_string(source.weights.size()) + " weights for " +
                                     std::to_string(targets) + " morph targets of its mesh");
  }
  node.weights.resize(source.weights.size());
  for (std::size_t i = 0; i < source.weights.size(); ++i) {
    node.weights[i] = static_cast<float>(source.weights[i]);
  }
}

// The largest JOINTS_0 value of `mesh` plus one (0 when not skinned).
std::size_t jointsUsed(const Mesh& mesh) {
  std::size_t used = 0;
  for (const auto& p : mesh.primitives) {
    for (const auto& j : p.joints) {
      const auto top = std::max(std::max(j.x, j.y), std::max(j.z, j.w));
      used = std::max(used, static_cast<std::size_t>(top) + 1);
    }
  }
  return used;
}

void checkSkinning(const LoadContext& ctx, const std::string& where, const NodeRefs& refs,
                   const Node& node) {
  if (node.mesh < 0) return;
  const std::size_t used = jointsUsed(refs.meshes[static_cast<std::size_t>(node.mesh)]);
  if (used == 0) return;
  if (node.skin < 0)
    ctx.fail(where, "instantiates skinned mesh " + std::to_string(node.mesh) + " without a skin");
  const std::size_t joints = refs.skins[static_cast<std::size_t>(node.skin)].joints.size();
  if (used > joints) {
    ctx.fail(where, "mesh " + std::to_string(node.mesh) + " uses joint " +
                        std::to_string(used - 1) + " but skin " + std::to_string(node.skin) +
                        " has " + std::to_string(joints) + " joints");
  }
}

Node loadNode(const LoadContext& ctx, std::size_t index, const NodeRefs& refs) {
  const auto& source = ctx.model.nodes[index];
  const std::string where = item("nodes", index);
  Node node;
  node.name = source.name;
  if (source.mesh != -1) {
    node.mesh =
        static_cast<int>(ctx.ref(source.mesh, refs.meshes.size(), where + ".mesh", "meshes"));
  }
  if (source.skin != -1) {
    node.skin = static_cast<int>(ctx.ref(source.skin, refs.skins.size(), where + ".skin", "skins"));
  }
  if (source.camera != -1) {
    const std::size_t c =
        ctx.ref(source.camera, refs.cameraRemap.size(), where + ".camera", "cameras");
    node.camera = refs.cameraRemap[c];
  }
  node.light = loadLightRef(ctx, source, where, refs.lightCount);
  loadTransform(ctx, source, where, node);
  loadWeights(ctx, source, where, refs, node);
  checkSkinning(ctx, where, refs, node);
  return node;
}

void linkChildren(const LoadContext& ctx, std::vector<Node>& nodes) {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = item("nodes", i) + ".children";
    for (const int child : ctx.model.nodes[i].children) {
      const std::size_t c = ctx.ref(child, nodes.size(), where, "nodes");
      if (c == i) ctx.fail(where, "node " + std::to_string(i) + " is its own child");
      if (nodes[c].parent != -1) {
        ctx.fail(where, "node " + std::to_string(c) + " has two parents: nodes " +
                            std::to_string(nodes[c].parent) + " and " + std::to_string(i));
      }
      nodes[c].parent = static_cast<int>(i);
      nodes[i].children.push_back(child);
    }
  }
}

// With one parent per node, a cycle is a parent chain that returns to itself.
// Each chain is walked once (iteratively), so this is linear in the nodes.
void rejectCycles(const LoadContext& ctx, const std::vector<Node>& nodes) {
  enum : unsigned char { kUnseen, kOnPath, kDone };
  std::vector<unsigned char> state(nodes.size(), kUnseen);
  std::vector<std::size_t> path;
  for (std::size_t start = 0; start < nodes.size(); ++start) {
    int at = static_cast<int>(start);
    path.clear();
    while (at != -1 && state[static_cast<std::size_t>(at)] == kUnseen) {
      state[static_cast<std::size_t>(at)] = kOnPath;
      path.push_back(static_cast<std::size_t>(at));
      at = nodes[static_cast<std::size_t>(at)].parent;
    }
    if (at != -1 && state[static_cast<std::size_t>(at)] == kOnPath) {
      ctx.fail(item("nodes", static_cast<std::size_t>(at)), "is part of a cycle of children");
    }
    for (const std::size_t n : path) state[n] = kDone;
  }
}

std::vector<int> sceneRoots(const LoadContext& ctx, std::size_t s, const std::vector<Node>& nodes) {
  const std::string where = item("scenes", s) + ".nodes";
  std::vector<int> roots;
  std::vector<bool> seen(nodes.size(), false);
  for (const int n : ctx.model.scenes[s].nodes) {
    const std::size_t i = ctx.ref(n, nodes.size(), where, "nodes");
    if (nodes[i].parent != -1) {
      ctx.fail(where, "node " + std::to_string(i) + " is not a root (its parent is node " +
                          std::to_string(nodes[i].parent) + ")");
    }
    if (seen[i]) ctx.fail(where, "node " + std::to_string(i) + " is listed twice");
    seen[i] = true;
    roots.push_back(n);
  }
  return roots;
}

}  // namespace

std::vector<Node> loadNodes(const LoadContext& ctx, const std::vector<Mesh>& meshes,
                            const std::vector<Skin>& skins, const std::vector<int>& cameraRemap,
                            std::size_t lightCount) {
  const NodeRefs refs{meshes, skins, cameraRemap, lightCount};
  std::vector<Node> nodes;
  nodes.reserve(ctx.model.nodes.size());
  for (std::size_t i = 0; i < ctx.model.nodes.size(); ++i) nodes.push_back(loadNode(ctx, i, refs));
  linkChildren(ctx, nodes);
  rejectCycles(ctx, nodes);
  return nodes;
}

std::vector<int> loadRoots(const LoadContext& ctx, const std::vector<Node>& nodes) {
  const auto& scenes = ctx.model.scenes;
  std::vector<std::vector<int>> all;
  for (std::size_t s = 0; s < scenes.size(); ++s) all.push_back(sceneRoots(ctx, s, nodes));
  if (ctx.model.defaultScene != -1) {
    return all[ctx.ref(ctx.model.defaultScene, scenes.size(), "scene", "scenes")];
  }
  if (!all.empty()) return all[0];
  std::vector<int> roots;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].parent == -1) roots.push_back(static_cast<int>(i));
  }
  return roots;
}

std::vector<Instance> collectInstances(const std::vector<Node>& nodes,
                                       const std::vector<int>& roots,
                                       const std::vector<Mesh>& meshes) {
  std::vector<Instance> instances;
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const Node& node = nodes[static_cast<std::size_t>(n)];
    if (node.mesh >= 0) {
      const auto& mesh = meshes[static_cast<std::size_t>(node.mesh)];
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        instances.push_back({n, node.mesh, static_cast<int>(p)});
      }
    }
    stack.insert(stack.end(), node.children.rbegin(), node.children.rend());  // first child next
  }
  return instances;
}

}  // namespace locshade::scene::detail
