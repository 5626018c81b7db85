#pragma once
// Meshes for the stroke benchmark, generated in memory (nothing large is
// committed): a cube sphere of about N vertices, or an open-licensed glTF
// (assets/static/spot.glb) refined by midpoint subdivision until it has at
// least N vertices. Each comes as a one-instance scene::Scene.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace locshade::bench {

// A unit sphere (centre 0, radius 1) from the six faces of a cube, each an
// n × n grid mapped by equal angles, n chosen so that 6 (n + 1)² is closest to
// `vertices`. Face borders are duplicated glTF vertices with bit-identical
// positions (the topology welds them, like UV seams). Normals = positions.
scene::Scene sphereScene(std::size_t vertices);

// The first primitive of `file`, midpoint-subdivided (each triangle into 4)
// until it has at least `vertices` glTF vertices (none when it already has),
// with area-weighted normals recomputed after subdividing. Seam copies stay
// bit-identical, so welding still joins them.
scene::Scene subdividedScene(const std::filesystem::path& file, std::size_t vertices);

// `base` (one primitive) with a second, disconnected cube sphere appended
// to the same primitive at `offset`, so that the primitive has about
// `totalVertices` glTF vertices (unchanged when it has that many already).
// The base's vertex and triangle indices, and its welded numbering, stay as
// they were: a stroke on the base part covers exactly the same region.
scene::Scene padScene(const scene::Scene& base, std::size_t totalVertices, glm::vec3 offset);

// The glTF vertex of instance 0 nearest to `point` (rest pose, linear scan).
std::uint32_t nearestVertex(const scene::Scene& scene, const glm::dvec3& point);

}  // namespace locshade::bench
