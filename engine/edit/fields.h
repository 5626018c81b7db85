#pragma once
// Read-only views of per-vertex data that lives in host-mapped GPU buffers
// (posed positions, shading terms, offsets). The stroke code reads only the
// vertices it visits through these, so a stroke never copies a whole buffer.
// Both are indexed by glTF vertex; a welded vertex w is read through
// mesh::Topology::representative[w].
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace locshade::edit {

// One float per glTF vertex v, at data[v * stride + offset]. A field with no
// data reads as 0 everywhere (a keyframe with no offsets yet).
struct FloatField {
  const float* data = nullptr;
  std::size_t stride = 1;  // floats from one vertex's value to the next
  std::size_t offset = 0;  // floats from data to vertex 0's value
  double at(std::uint32_t gltfVertex) const {
    return data ? static_cast<double>(data[gltfVertex * stride + offset]) : 0.0;
  }
};

// World-space positions at the stroke's frame: x, y, z of glTF vertex v at
// data[v * stride + 0..2]. stride 3 is a packed vec3 array, 4 a std430 vec3
// or vec4 array.
// When `transformed`, each position is mapped by `transform` (a rigid
// instance's rest positions and its node's world matrix).
struct PositionField {
  const float* data = nullptr;
  std::size_t stride = 3;
  bool transformed = false;
  glm::dmat4 transform{1.0};
  glm::dvec3 at(std::uint32_t gltfVertex) const {
    const float* p = data + gltfVertex * stride;
    const glm::dvec3 v(p[0], p[1], p[2]);
    return transformed ? glm::dvec3(transform * glm::dvec4(v, 1.0)) : v;
  }
};

}  // namespace locshade::edit
