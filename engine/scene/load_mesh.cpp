#include "scene/load_mesh.h"

#include <cmath>
#include <optional>

#include "scene/load_accessor.h"

namespace locshade::scene::detail {

namespace {

constexpr glm::vec3 kFallbackNormal{0.0f, 0.0f, 1.0f};

// What a primitive's conversion needs besides the primitive itself.
struct PrimitiveInput {
  const tinygltf::Primitive& source;
  std::string where;  // "meshes[0].primitives[1]"
  const std::vector<Material>& materials;
  const std::vector<BaseColorTexture>& textures;
};

std::optional<int> attribute(const std::map<std::string, int>& attributes,
                             const std::string& name) {
  const auto it = attributes.find(name);
  if (it == attributes.end()) return std::nullopt;
  return it->second;
}

template <int N>
std::vector<glm::vec<N, float>> toVectors(const AccessorValues& a) {
  std::vector<glm::vec<N, float>> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    for (int c = 0; c < N; ++c) {
      out[i][c] = static_cast<float>(
          a.values[i * static_cast<std::size_t>(N) + static_cast<std::size_t>(c)]);
    }
  }
  return out;
}

// Reads a per-vertex attribute whose count must equal the vertex count.
template <int N>
std::vector<glm::vec<N, float>> readVertexAttribute(const LoadContext& ctx, int accessor,
                                                    const std::string& where, int type,
                                                    ComponentRule rule, std::size_t vertices) {
  const AccessorValues values = readAccessor(ctx, accessor, where, type, rule);
  if (values.count != vertices) {
    ctx.fail(where, "count " + std::to_string(values.count) + " differs from the " +
                        std::to_string(vertices) + " vertices of POSITION");
  }
  return toVectors<N>(values);
}

std::vector<std::uint32_t> readIndices(const LoadContext& ctx, const tinygltf::Primitive& p,
                                       const std::string& where, std::size_t vertices) {
  std::vector<std::uint32_t> indices;
  if (p.indices == -1) {
    indices.resize(vertices);  // non-indexed: vertices 0..n-1 in order
    for (std::size_t i = 0; i < vertices; ++i) indices[i] = static_cast<std::uint32_t>(i);
  } else {
    const auto values = readAccessor(ctx, p.indices, where + ".indices", TINYGLTF_TYPE_SCALAR,
                                     ComponentRule::Index);
    indices.resize(values.count);
    for (std::size_t i = 0; i < values.count; ++i) {
      if (values.values[i] >= static_cast<double>(vertices)) {
        ctx.fail(where + ".indices",
                 "index " + std::to_string(i) + " is " + number(values.values[i]) +
                     ", not below the vertex count " + std::to_string(vertices));
      }
      indices[i] = static_cast<std::uint32_t>(values.values[i]);
    }
  }
  if (indices.size() % 3 != 0) {
    ctx.fail(where, std::to_string(indices.size()) +
                        " indices do not make whole triangles (a trailing partial triangle)");
  }
  return indices;
}

void normalizeOrFallback(std::vector<glm::vec3>& normals) {
  for (auto& n : normals) {
    const float length = glm::length(n);
    n = length > 0.0f && std::isfinite(length) ? n / length : kFallbackNormal;
  }
}

// Area-weighted vertex normals: each triangle adds its unnormalised face
// normal (twice its area) to its three corners.
std::vector<glm::vec3> computeNormals(const std::vector<glm::vec3>& positions,
                                      const std::vector<std::uint32_t>& indices) {
  std::vector<glm::dvec3> sums(positions.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::dvec3 a = positions[indices[t]], b = positions[indices[t + 1]],
                     c = positions[indices[t + 2]];
    const glm::dvec3 face = glm::cross(b - a, c - a);
    for (std::size_t k = 0; k < 3; ++k) sums[indices[t + k]] += face;
  }
  std::vector<glm::vec3> normals(positions.size());
  for (std::size_t i = 0; i < sums.size(); ++i) normals[i] = glm::vec3(sums[i]);
  normalizeOrFallback(normals);
  return normals;
}

void loadNormals(const LoadContext& ctx, const PrimitiveInput& in, Primitive& out) {
  const auto normal = attribute(in.source.attributes, "NORMAL");
  if (!normal) {
    out.normals = computeNormals(out.positions, out.indices);
    out.normalsComputed = true;
    return;
  }
  out.normals = readVertexAttribute<3>(ctx, *normal, in.where + ".attributes.NORMAL",
                                       TINYGLTF_TYPE_VEC3, ComponentRule::Float, out.vertexCount());
  normalizeOrFallback(out.normals);
}

std::vector<glm::vec2> readTexcoords(const LoadContext& ctx, const PrimitiveInput& in, int set,
                                     std::size_t vertices) {
  const std::string name = "TEXCOORD_" + std::to_string(set);
  const auto accessor = attribute(in.source.attributes, name);
  if (!accessor) return {};
  return readVertexAttribute<2>(ctx, *accessor, in.where + ".attributes." + name,
                                TINYGLTF_TYPE_VEC2, ComponentRule::FloatOrUnorm, vertices);
}

void loadBaseColors(const LoadContext& ctx, const PrimitiveInput& in, Primitive& out) {
  glm::vec4 factor(1.0f);
  const BaseColorTexture* texture = nullptr;
  if (out.material >= 0) {
    const auto m = static_cast<std::size_t>(out.material);
    factor = in.materials[m].baseColorFactor;
    if (in.textures[m].image) texture = &in.textures[m];
  }
  std::vector<glm::vec2> uvs;
  if (texture) {
    uvs = texture->texCoord == 0 ? out.uvs
                                 : readTexcoords(ctx, in, texture->texCoord, out.vertexCount());
  }
  out.baseColors.assign(out.vertexCount(), factor);
  if (uvs.empty()) return;  // no texture, or no coordinates to sample it at
  for (std::size_t i = 0; i < uvs.size(); ++i) {
    out.baseColors[i] = factor * sampleTexture(*texture, uvs[i]);
  }
}

void renormalizeWeights(const LoadContext& ctx, const std::string& where,
                        std::vector<glm::vec4>& weights) {
  for (std::size_t i = 0; i < weights.size(); ++i) {
    glm::vec4& w = weights[i];
    if (w.x < 0.0f || w.y < 0.0f || w.z < 0.0f || w.w < 0.0f) {
      ctx.fail(where, "vertex " + std::to_string(i) + " has a negative weight");
    }
    // In double: finite weights near FLT_MAX sum to inf in float, and w / inf
    // would zero them all (tests/scene_hostile_test.cpp, ...NearFloatMax...).
    const glm::dvec4 d(w);
    const double sum = d.x + d.y + d.z + d.w;
    w = sum > 0.0 ? glm::vec4(d / sum) : glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  }
}

void loadSkinAttributes(const LoadContext& ctx, const PrimitiveInput& in, Primitive& out) {
  const auto joints = attribute(in.source.attributes, "JOINTS_0");
  const auto weights = attribute(in.source.attributes, "WEIGHTS_0");
  if (!joints && !weights) return;
  if (!joints || !weights)
    ctx.fail(in.where + ".attributes", "JOINTS_0 and WEIGHTS_0 come in pairs");
  const auto jointValues =
      readVertexAttribute<4>(ctx, *joints, in.where + ".attributes.JOINTS_0", TINYGLTF_TYPE_VEC4,
                             ComponentRule::Joint, out.vertexCount());
  out.joints.resize(jointValues.size());
  for (std::size_t i = 0; i < jointValues.size(); ++i) out.joints[i] = glm::uvec4(jointValues[i]);
  const std::string where = in.where + ".attributes.WEIGHTS_0";
  out.weights = readVertexAttribute<4>(ctx, *weights, where, TINYGLTF_TYPE_VEC4,
                                       ComponentRule::FloatOrUnorm, out.vertexCount());
  renormalizeWeights(ctx, where, out.weights);
}

void loadTargets(const LoadContext& ctx, const PrimitiveInput& in, Primitive& out) {
  for (std::size_t t = 0; t < in.source.targets.size(); ++t) {
    const auto& target = in.source.targets[t];
    const std::string where = in.where + ".targets[" + std::to_string(t) + "].";
    MorphTarget morph;
    if (const auto position = attribute(target, "POSITION")) {
      morph.positionDeltas =
          readVertexAttribute<3>(ctx, *position, where + "POSITION", TINYGLTF_TYPE_VEC3,
                                 ComponentRule::Float, out.vertexCount());
    }
    if (const auto normal = attribute(target, "NORMAL")) {
      morph.normalDeltas =
          readVertexAttribute<3>(ctx, *normal, where + "NORMAL", TINYGLTF_TYPE_VEC3,
                                 ComponentRule::Float, out.vertexCount());
    }
    out.targets.push_back(std::move(morph));  // TANGENT and other deltas are ignored
  }
}

bool isTriangles(const LoadContext& ctx, const PrimitiveInput& in) {
  const int mode = in.source.mode;
  if (mode < -1 || mode > TINYGLTF_MODE_TRIANGLE_FAN) {
    ctx.fail(in.where + ".mode", std::to_string(mode) + " is not a primitive mode");
  }
  return mode == -1 || mode == TINYGLTF_MODE_TRIANGLES;
}

Primitive loadPrimitive(const LoadContext& ctx, const PrimitiveInput& in) {
  Primitive out;
  const auto position = attribute(in.source.attributes, "POSITION");
  if (!position) ctx.fail(in.where + ".attributes", "POSITION is missing");
  const auto values = readAccessor(ctx, *position, in.where + ".attributes.POSITION",
                                   TINYGLTF_TYPE_VEC3, ComponentRule::Float);
  if (values.count == 0) ctx.fail(in.where + ".attributes.POSITION", "has no vertices");
  out.positions = toVectors<3>(values);
  if (in.source.material != -1) {
    out.material = static_cast<int>(
        ctx.ref(in.source.material, in.materials.size(), in.where + ".material", "materials"));
  }
  out.indices = readIndices(ctx, in.source, in.where, out.vertexCount());
  loadNormals(ctx, in, out);
  out.uvs = readTexcoords(ctx, in, 0, out.vertexCount());
  loadBaseColors(ctx, in, out);
  loadSkinAttributes(ctx, in, out);
  loadTargets(ctx, in, out);
  return out;
}

// One morph weight per target, the same count in every primitive.
void loadDefaultWeights(const LoadContext& ctx, const tinygltf::Mesh& source,
                        const std::string& where, Mesh& mesh) {
  const std::size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
  for (const auto& p : mesh.primitives) {
    if (p.targets.size() != targets) {
      ctx.fail(where, "primitives have different numbers of morph targets");
    }
  }
  if (!source.weights.empty() && source.weights.size() != targets) {
    ctx.fail(where + ".weights", std::to_string(source.weights.size()) + " weights for " +
                                     std::to_string(targets) + " morph targets");
  }
  ctx.requireFinite(source.weights, where + ".weights");
  mesh.defaultWeights.assign(targets, 0.0f);
  for (std::size_t i = 0; i < source.weights.size(); ++i) {
    mesh.defaultWeights[i] = static_cast<float>(source.weights[i]);
  }
  // extras.targetNames (the convention three.js, Blender and FBX2glTF write):
  // kept only when it is an array of one string per target, else ignored, as
  // those readers do; it names the targets for expression keys.
  // (tinygltf's Value::Get asserts an object: check before asking.)
  if (!source.extras.IsObject() || !source.extras.Has("targetNames")) return;
  const tinygltf::Value& names = source.extras.Get("targetNames");
  if (names.IsArray() && names.ArrayLen() == targets) {
    std::vector<std::string> read;
    for (std::size_t i = 0; i < targets; ++i) {
      const tinygltf::Value& name = names.Get(static_cast<int>(i));
      if (!name.IsString()) return;
      read.push_back(name.Get<std::string>());
    }
    mesh.targetNames = std::move(read);
  }
}

}  // namespace

std::vector<Material> loadMaterials(const LoadContext& ctx) {
  std::vector<Material> out;
  for (std::size_t i = 0; i < ctx.model.materials.size(); ++i) {
    const auto& m = ctx.model.materials[i];
    const auto& factor = m.pbrMetallicRoughness.baseColorFactor;
    const std::string where = item("materials", i) + ".pbrMetallicRoughness.baseColorFactor";
    if (factor.size() != 4)
      ctx.fail(where, "has " + std::to_string(factor.size()) + " values, not 4");
    ctx.requireFinite(factor, where);
    Material material;
    material.name = m.name;
    material.baseColorFactor = glm::vec4(factor[0], factor[1], factor[2], factor[3]);
    material.doubleSided = m.doubleSided;
    out.push_back(std::move(material));
  }
  return out;
}

std::vector<Mesh> loadMeshes(const LoadContext& ctx, const std::vector<Material>& materials,
                             const std::vector<BaseColorTexture>& textures) {
  std::vector<Mesh> out;
  for (std::size_t m = 0; m < ctx.model.meshes.size(); ++m) {
    const auto& source = ctx.model.meshes[m];
    Mesh mesh;
    mesh.name = source.name;
    for (std::size_t p = 0; p < source.primitives.size(); ++p) {
      const PrimitiveInput in{source.primitives[p],
                              item("meshes", m) + ".primitives[" + std::to_string(p) + "]",
                              materials, textures};
      if (isTriangles(ctx, in)) mesh.primitives.push_back(loadPrimitive(ctx, in));
    }
    loadDefaultWeights(ctx, source, item("meshes", m), mesh);
    out.push_back(std::move(mesh));
  }
  return out;
}

}  // namespace locshade::scene::detail
