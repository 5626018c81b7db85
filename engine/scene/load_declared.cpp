#include "scene/load_declared.h"

#include <algorithm>

#include "scene/load_accessor.h"

namespace locshade::scene::detail {
namespace {

// An accessor's element count, its byte range and value cap checked first
// (so every count below is at most kMaxAccessorValues and sums cannot wrap).
std::uint64_t elements(const LoadContext& ctx, int index, const std::string& where) {
  checkAccessorSize(ctx, index, where);
  return ctx.model.accessors[static_cast<std::size_t>(index)].count;
}

DeclaredPrimitive declarePrimitive(const LoadContext& ctx, const tinygltf::Primitive& p,
                                   const std::string& where) {
  DeclaredPrimitive d;
  d.where = where;
  const auto position = p.attributes.find("POSITION");
  if (position == p.attributes.end()) ctx.fail(where + ".attributes", "POSITION is missing");
  const std::string field = where + ".attributes.POSITION";
  d.vertices = elements(ctx, position->second, field);
  d.position = field + " (" + item("accessors", static_cast<std::size_t>(position->second)) + ")";
  if (p.indices == -1) {
    d.indices = d.vertices;
    if (d.vertices % 3 != 0)
      ctx.fail(d.position, "count " + std::to_string(d.vertices) +
                               ": a non-indexed triangle list needs a multiple of 3 vertices (a "
                               "trailing partial triangle)");
  } else {
    d.indices = elements(ctx, p.indices, where + ".indices");
    if (d.indices % 3 != 0)
      ctx.fail(where + ".indices",
               "count " + std::to_string(d.indices) +
                   " does not make whole triangles (a trailing partial triangle)");
  }
  d.texcoords = p.attributes.count("TEXCOORD_0") > 0 || p.attributes.count("TEXCOORD_1") > 0;
  d.skinned = p.attributes.count("JOINTS_0") > 0 || p.attributes.count("WEIGHTS_0") > 0;
  for (const auto& target : p.targets) {
    d.morphPositions += target.count("POSITION");
    d.morphNormals += target.count("NORMAL");
  }
  return d;
}

// Values an accessor decodes to (count x components), checked; 0 for none.
std::uint64_t valuesOf(const LoadContext& ctx, int index, const std::string& where) {
  return index == -1 ? 0 : checkAccessorSize(ctx, index, where);
}

}  // namespace

DeclaredScene declareScene(const LoadContext& ctx, std::uint64_t imageBytes) {
  const auto& model = ctx.model;
  DeclaredScene out;
  out.imageBytes = imageBytes;
  out.nodes = model.nodes.size();
  std::vector<std::uint64_t> drawn(model.meshes.size(), 0);
  for (const auto& node : model.nodes)
    if (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) < drawn.size())
      ++drawn[static_cast<std::size_t>(node.mesh)];
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    const auto& primitives = model.meshes[m].primitives;
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      const int mode = primitives[p].mode;
      if (mode != -1 && mode != TINYGLTF_MODE_TRIANGLES) continue;  // skipped by the loader
      DeclaredPrimitive d = declarePrimitive(
          ctx, primitives[p], item("meshes", m) + ".primitives[" + std::to_string(p) + "]");
      d.instances = drawn[m];
      out.primitives.push_back(std::move(d));
    }
  }
  for (std::size_t a = 0; a < model.animations.size(); ++a) {
    const auto& samplers = model.animations[a].samplers;
    for (std::size_t s = 0; s < samplers.size(); ++s) {
      const std::string where = item("animations", a) + ".samplers[" + std::to_string(s) + "]";
      out.otherValues += valuesOf(ctx, samplers[s].input, where + ".input") +
                         valuesOf(ctx, samplers[s].output, where + ".output");
    }
  }
  for (std::size_t s = 0; s < model.skins.size(); ++s)
    out.otherValues += valuesOf(ctx, model.skins[s].inverseBindMatrices,
                                item("skins", s) + ".inverseBindMatrices");
  return out;
}

}  // namespace locshade::scene::detail

namespace locshade::scene {

std::uint64_t decodedBytes(const DeclaredScene& d) {
  // Kept per vertex: positions, normals (12 each), base colours (16),
  // TEXCOORD_0 (8), joints and weights (16 each), 12 per morph delta; 4 per
  // index. While decoding: one accessor as doubles (at most 4 components of
  // 8 bytes per vertex, 8 per index), or normals summed in double (24).
  std::uint64_t kept = 0, transient = 0;
  for (const DeclaredPrimitive& p : d.primitives) {
    const std::uint64_t perVertex = 12u + 12u + 16u + (p.texcoords ? 8u : 0u) +
                                    (p.skinned ? 32u : 0u) +
                                    12 * (p.morphPositions + p.morphNormals);
    kept += perVertex * p.vertices + 4 * p.indices;
    transient = std::max({transient, 32 * p.vertices, 8 * p.indices});
  }
  // Images: stb's buffer and the copy kept; animations and skins: floats
  // kept plus doubles while decoding; nodes: the Node records.
  return kept + transient + 2 * d.imageBytes + 12 * d.otherValues + 256 * d.nodes;
}

}  // namespace locshade::scene
