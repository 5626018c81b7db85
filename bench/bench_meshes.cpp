#include "bench_meshes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scene/load.h"

namespace locshade::bench {
namespace {

scene::Scene wrap(scene::Primitive prim, const std::string& name) {
  if (prim.baseColors.size() != prim.positions.size())
    prim.baseColors.assign(prim.positions.size(), glm::vec4(0.8f, 0.8f, 0.8f, 1.0f));
  scene::Scene s;
  s.source = name;
  scene::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(std::move(prim));
  s.meshes.push_back(std::move(mesh));
  scene::Node node;
  node.name = name;
  node.mesh = 0;
  s.nodes.push_back(node);
  s.roots = {0};
  s.instances = {scene::Instance{0, 0, 0}};
  return s;
}

// Area-weighted vertex normals of a triangle list (unit; +Y for a vertex on
// degenerate triangles only).
std::vector<glm::vec3> areaNormals(const std::vector<glm::vec3>& p,
                                   const std::vector<std::uint32_t>& idx) {
  std::vector<glm::dvec3> n(p.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::dvec3 a(p[idx[t]]), b(p[idx[t + 1]]), c(p[idx[t + 2]]);
    const glm::dvec3 f = glm::cross(b - a, c - a);
    for (std::size_t k = 0; k < 3; ++k) n[idx[t + k]] += f;
  }
  std::vector<glm::vec3> out(p.size());
  for (std::size_t v = 0; v < p.size(); ++v) {
    const double len = glm::length(n[v]);
    out[v] = len > 0.0 ? glm::vec3(n[v] / len) : glm::vec3(0.0f, 1.0f, 0.0f);
  }
  return out;
}

// One level of midpoint subdivision: a new vertex per edge (by glTF index
// pair), each triangle into four.
void subdivide(scene::Primitive& prim, bool interpolateNormals) {
  std::unordered_map<std::uint64_t, std::uint32_t> mid;
  mid.reserve(prim.indices.size());
  const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
    const auto [it, inserted] = mid.try_emplace(key, 0u);
    if (inserted) {
      it->second = static_cast<std::uint32_t>(prim.positions.size());
      // a + b is commutative in IEEE arithmetic: seam copies stay bit-identical
      prim.positions.push_back(0.5f * (prim.positions[a] + prim.positions[b]));
      prim.baseColors.push_back(0.5f * (prim.baseColors[a] + prim.baseColors[b]));
      if (interpolateNormals) {
        const glm::vec3 n = prim.normals[a] + prim.normals[b];
        const float len = glm::length(n);
        prim.normals.push_back(len > 0.0f ? n / len : prim.normals[a]);
      }
    }
    return it->second;
  };
  std::vector<std::uint32_t> out;
  out.reserve(prim.indices.size() * 4);
  for (std::size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
    const std::uint32_t a = prim.indices[t], b = prim.indices[t + 1], c = prim.indices[t + 2];
    const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.insert(out.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
  }
  prim.indices = std::move(out);
}

// Grid line i of n on a cube face, by equal angles: tan(π/4 · (2i − n) / n),
// exactly ±1 on the borders and odd in (2i − n), so the faces that share a
// border compute bit-identical points there and the topology welds them.
double coordinate(std::uint32_t i, std::uint32_t n) {
  const std::int64_t a = 2 * std::int64_t{i} - std::int64_t{n};
  if (a == std::int64_t{n} || a == -std::int64_t{n}) return a > 0 ? 1.0 : -1.0;
  const double quarter = std::acos(-1.0) / 4.0;
  return std::tan(quarter * static_cast<double>(a) / static_cast<double>(n));
}

}  // namespace

scene::Scene sphereScene(std::size_t vertices) {
  const double cells = std::sqrt(static_cast<double>(vertices) / 6.0) - 1.0;
  const auto n = static_cast<std::uint32_t>(std::max(1.0, std::round(cells)));
  scene::Primitive prim;
  const std::uint32_t row = n + 1;
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const double sign = face % 2 == 0 ? 1.0 : -1.0;
    const auto base = static_cast<std::uint32_t>(prim.positions.size());
    for (std::uint32_t j = 0; j <= n; ++j) {
      for (std::uint32_t i = 0; i <= n; ++i) {
        glm::dvec3 p(0.0);
        p[axis] = sign;
        p[(axis + 1) % 3] = sign * coordinate(i, n);
        p[(axis + 2) % 3] = coordinate(j, n);
        prim.positions.push_back(glm::vec3(glm::normalize(p)));
      }
    }
    for (std::uint32_t j = 0; j < n; ++j) {
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t v = base + j * row + i;
        prim.indices.insert(prim.indices.end(), {v, v + 1, v + row + 1, v, v + row + 1, v + row});
      }
    }
  }
  prim.normals = prim.positions;
  return wrap(std::move(prim), "sphere");
}

scene::Scene subdividedScene(const std::filesystem::path& file, std::size_t vertices,
                             SubdividedNormals normals) {
  const scene::Scene loaded = scene::load(file);
  scene::Primitive prim = loaded.primitive(loaded.instances.at(0));
  prim.joints.clear();
  prim.weights.clear();
  prim.targets.clear();
  prim.uvs.clear();
  prim.material = -1;
  if (prim.baseColors.size() != prim.positions.size())
    prim.baseColors.assign(prim.positions.size(), glm::vec4(0.8f, 0.8f, 0.8f, 1.0f));
  const bool interpolate = normals == SubdividedNormals::Interpolate;
  bool changed = false;
  while (prim.positions.size() < vertices) {
    subdivide(prim, interpolate);
    changed = true;
  }
  if (changed && !interpolate) prim.normals = areaNormals(prim.positions, prim.indices);
  return wrap(std::move(prim), file.stem().string());
}

scene::Scene bentScene(const scene::Scene& base, int frames, double fps, double degrees) {
  scene::Scene s = base;
  scene::Primitive& prim = s.meshes.at(0).primitives.at(0);
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : prim.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::vec3 centre = 0.5f * (lo + hi), extent = hi - lo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  const glm::vec3 bendAxis = axis == 2 ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
  prim.joints.assign(prim.vertexCount(), glm::uvec4(0u, 1u, 0u, 0u));
  prim.weights.resize(prim.vertexCount());
  for (std::size_t v = 0; v < prim.vertexCount(); ++v) {
    const float t = (prim.positions[v][axis] - lo[axis]) / std::max(extent[axis], 1e-12f);
    const float w = glm::smoothstep(0.4f, 0.6f, t);
    prim.weights[v] = glm::vec4(1.0f - w, w, 0.0f, 0.0f);
  }
  // nodes: 0 the mesh (skinned), 1 the root joint, 2 the bend joint (child of 1)
  s.nodes.at(0).skin = 0;
  scene::Node root;
  root.name = "root";
  root.children = {2};
  scene::Node bend;
  bend.name = "bend";
  bend.parent = 1;
  bend.translation = centre;
  s.nodes.push_back(root);
  s.nodes.push_back(bend);
  s.roots = {0, 1};
  scene::Skin skin;
  skin.joints = {1, 2};
  skin.inverseBind = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), -centre)};
  s.skins = {skin};
  scene::Sampler sampler;
  sampler.components = 4;
  for (int f = 0; f < frames; ++f) {
    sampler.input.push_back(static_cast<float>(f / fps));
    const double angle = glm::radians(degrees) * std::sin(2.0 * M_PI * f / frames);
    const glm::quat q = glm::angleAxis(static_cast<float>(angle), bendAxis);
    sampler.values.insert(sampler.values.end(), {q.x, q.y, q.z, q.w});
  }
  scene::Animation anim;
  anim.name = "bend";
  anim.duration = sampler.input.back();
  anim.samplers = {sampler};
  anim.channels = {scene::Channel{0, 2, scene::Channel::Path::Rotation}};
  s.animations = {anim};
  return s;
}

scene::Scene padScene(const scene::Scene& base, std::size_t totalVertices, glm::vec3 offset) {
  scene::Scene out = base;
  scene::Primitive& prim = out.meshes[0].primitives[0];
  if (prim.vertexCount() + 64 >= totalVertices) return out;
  const scene::Scene pad = sphereScene(totalVertices - prim.vertexCount());
  const scene::Primitive& p = pad.meshes[0].primitives[0];
  const auto first = static_cast<std::uint32_t>(prim.vertexCount());
  for (std::size_t v = 0; v < p.vertexCount(); ++v) {
    prim.positions.push_back(p.positions[v] + offset);
    prim.normals.push_back(p.normals[v]);
    prim.baseColors.push_back(p.baseColors[v]);
  }
  if (!prim.uvs.empty()) prim.uvs.resize(prim.positions.size(), glm::vec2(0.0f));
  for (std::uint32_t i : p.indices) prim.indices.push_back(first + i);
  return out;
}

std::vector<glm::dvec3> meridianArc(double radius, double aspect, double term) {
  const double length = aspect * radius;
  const auto segments = static_cast<int>(std::ceil(length / radius - 1e-9));
  std::vector<glm::dvec3> out;
  const double s = std::sqrt(1.0 - term * term);
  for (int k = 0; k <= std::max(segments, 0); ++k) {
    const double theta = segments > 0 ? -0.5 * length + length * k / segments : 0.0;
    out.emplace_back(term * std::cos(theta), std::sin(theta), s * std::cos(theta));
  }
  return out;
}

double strokeRadiusGuess(std::size_t targetD, double density, double aspect) {
  const double area = double(targetD) / density;
  return std::sqrt(area / (4.0 * std::acos(-1.0) + 4.0 * aspect));
}

double searchStrokeRadius(double r0, std::size_t targetD,
                          const std::function<std::size_t(double r)>& dAt) {
  double r = r0, lo = 0.0, hi = 0.0;
  double best = r0, bestErr = INFINITY;
  for (int it = 0; it < 40; ++it) {
    const std::size_t d = dAt(r);
    const double err = std::abs(double(d) - double(targetD)) / double(targetD);
    if (err < bestErr) {
      bestErr = err;
      best = r;
    }
    if (err < 0.002) break;
    (d < targetD ? lo : hi) = r;
    r = hi > 0.0 && lo > 0.0 ? 0.5 * (lo + hi) : (hi > 0.0 ? 0.8 * r : 1.25 * r);
  }
  return best;
}

double searchFullStrokeAspect(const std::function<std::size_t(double aspect)>& extractedAt) {
  double lo = 2.0, hi = 200.0, aspect = lo;
  for (int it = 0; it < 10; ++it) {
    aspect = std::sqrt(lo * hi);
    const double l = double(extractedAt(aspect));
    if (std::abs(l - kFullStrokeL) < 60.0) break;
    (l < kFullStrokeL ? lo : hi) = aspect;
  }
  return aspect;
}

std::uint32_t nearestVertex(const scene::Scene& scene, const glm::dvec3& point) {
  const auto& positions = scene.primitive(scene.instances.at(0)).positions;
  std::uint32_t best = 0;
  double bestD = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const glm::dvec3 d = glm::dvec3(positions[v]) - point;
    const double d2 = glm::dot(d, d);
    if (d2 < bestD) {
      bestD = d2;
      best = static_cast<std::uint32_t>(v);
    }
  }
  return best;
}

}  // namespace locshade::bench
