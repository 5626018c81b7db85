#pragma once
// The fp64 CPU reference of the per-vertex work the GPU does each frame:
// morph targets, skinning, the model matrix, normals, and the shading terms
// L.N and H.N. Tests compare the GPU passes with it; the engine also uses it
// for small CPU-side needs (the scene's bounding box at frame 0).
#include <vector>

#include <glm/glm.hpp>

#include "scene/pose.h"

namespace locshade::scene {

struct DeformedVertices {
  std::vector<glm::dvec3> positions;  // world space, one per vertex
  std::vector<glm::dvec3> normals;    // world space, unit length
};

// Applies morph weights (positions and normals), then linear blend skinning
// (or the instance's model matrix when unskinned) in double precision.
// Normals are transformed by the inverse transpose and renormalised.
DeformedVertices deformReference(const Scene& scene, const Pose& pose, const Instance& instance);

// Axis-aligned bounds of every instance at `pose` (world space); zero bounds
// at the origin when the scene has no instances.
struct Bounds {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
  glm::dvec3 centre() const { return 0.5 * (min + max); }
  double diagonal() const;
};
Bounds sceneBounds(const Scene& scene, const Pose& pose);

}  // namespace locshade::scene
