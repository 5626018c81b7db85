#include "scene/reference.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

namespace locshade::scene {
namespace {

std::size_t toIndex(int i) {
  assert(i >= 0);
  return static_cast<std::size_t>(i);
}

// Bind-pose positions and normals with the node's morph weights applied.
DeformedVertices morph(const Primitive& primitive, const std::vector<float>& weights) {
  DeformedVertices out;
  out.positions.assign(primitive.positions.begin(), primitive.positions.end());
  out.normals.assign(primitive.normals.begin(), primitive.normals.end());
  out.normals.resize(out.positions.size(), glm::dvec3(0.0));
  const std::size_t targets = std::min(weights.size(), primitive.targets.size());
  for (std::size_t t = 0; t < targets; ++t) {
    const double w = static_cast<double>(weights[t]);
    if (w == 0.0) continue;
    const MorphTarget& target = primitive.targets[t];
    for (std::size_t v = 0; v < target.positionDeltas.size(); ++v) {
      out.positions[v] += w * glm::dvec3(target.positionDeltas[v]);
    }
    for (std::size_t v = 0; v < target.normalDeltas.size(); ++v) {
      out.normals[v] += w * glm::dvec3(target.normalDeltas[v]);
    }
  }
  return out;
}

// Joint matrices world(joint j) * inverseBind[j], multiplied in double.
std::vector<glm::dmat4> jointMatricesD(const Scene& scene, const Pose& pose, int skin) {
  const Skin& s = scene.skins[toIndex(skin)];
  assert(s.inverseBind.size() == s.joints.size());
  std::vector<glm::dmat4> result(s.joints.size());
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    result[j] = glm::dmat4(pose.world[toIndex(s.joints[j])]) * glm::dmat4(s.inverseBind[j]);
  }
  return result;
}

glm::dmat4 skinMatrix(const std::vector<glm::dmat4>& joints, const glm::uvec4& index,
                      const glm::vec4& weight) {
  glm::dmat4 m(0.0);
  for (glm::length_t k = 0; k < 4; ++k) {
    if (weight[k] == 0.0f) continue;
    assert(index[k] < joints.size());
    m += static_cast<double>(weight[k]) * joints[index[k]];
  }
  return m;
}

glm::dvec3 unitOr(const glm::dvec3& v, const glm::dvec3& fallback) {
  const double len = glm::length(v);
  return len > 0.0 && std::isfinite(len) ? v / len : fallback;
}

// normalize(inverse-transpose(upper 3x3 of m) * n). The inverse transpose is
// the cofactor matrix over det, so the cofactor matrix times sign(det) gives
// the same direction and stays defined for a singular m.
glm::dvec3 transformNormal(const glm::dmat4& m, const glm::dvec3& n) {
  const glm::dvec3 c0(m[0]), c1(m[1]), c2(m[2]);
  const glm::dvec3 x = glm::cross(c1, c2);
  const glm::dvec3 y = glm::cross(c2, c0);
  const glm::dvec3 z = glm::cross(c0, c1);
  const double det = glm::dot(c0, x);
  const glm::dvec3 t = (det < 0.0 ? -1.0 : 1.0) * (n.x * x + n.y * y + n.z * z);
  return unitOr(t, unitOr(glm::dmat3(m) * n, unitOr(n, glm::dvec3(0.0, 0.0, 1.0))));
}

void transform(const glm::dmat4& m, glm::dvec3& position, glm::dvec3& normal) {
  position = glm::dvec3(m * glm::dvec4(position, 1.0));
  normal = transformNormal(m, normal);
}

}  // namespace

DeformedVertices deformReference(const Scene& scene, const Pose& pose, const Instance& instance) {
  const Primitive& primitive = scene.primitive(instance);
  const Node& node = scene.nodes[toIndex(instance.node)];
  DeformedVertices out = morph(primitive, pose.weights[toIndex(instance.node)]);

  if (isSkinnedInstance(scene, instance)) {
    assert(primitive.joints.size() == out.positions.size());
    assert(primitive.weights.size() == out.positions.size());
    const std::vector<glm::dmat4> joints = jointMatricesD(scene, pose, node.skin);
    for (std::size_t v = 0; v < out.positions.size(); ++v) {
      transform(skinMatrix(joints, primitive.joints[v], primitive.weights[v]), out.positions[v],
                out.normals[v]);
    }
  } else {
    const glm::dmat4 model(instanceMatrix(scene, pose, instance));
    for (std::size_t v = 0; v < out.positions.size(); ++v) {
      transform(model, out.positions[v], out.normals[v]);
    }
  }
  return out;
}

double Bounds::diagonal() const {
  return glm::length(max - min);
}

Bounds sceneBounds(const Scene& scene, const Pose& pose) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Bounds bounds{glm::dvec3(inf), glm::dvec3(-inf)};
  for (const Instance& instance : scene.instances) {
    for (const glm::dvec3& p : deformReference(scene, pose, instance).positions) {
      bounds.min = glm::min(bounds.min, p);
      bounds.max = glm::max(bounds.max, p);
    }
  }
  if (bounds.min.x > bounds.max.x) return {};  // no vertices
  return bounds;
}

}  // namespace locshade::scene
