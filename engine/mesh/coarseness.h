#pragma once
// How fine a mesh is for a brush. An edit is per vertex, as in the paper:
// offsets live at the vertices and the raster pass interpolates them across
// each triangle, so a surface point follows a stroke only when the corners
// of its triangle are painted. These measure what that means for a radius.
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "mesh/topology.h"

namespace locshade::mesh {

// The median length of the welded graph's edges (Topology::edges), with
// `positions` one per glTF vertex (any pose, scene units); 0 without edges.
double medianEdgeLength(const Topology& topology, std::span<const glm::dvec3> positions);

// The longest edge of any triangle (3 indices per triangle into
// `positions`): a stroke through any point of a triangle reaches its three
// corners with a radius this long.
double longestEdge(std::span<const glm::dvec3> positions, std::span<const std::uint32_t> indices);

// The smallest radius within which every point of the surface has a vertex:
// the largest over the triangles of the farthest a point of the triangle
// lies from its nearest corner (the circumradius of an acute triangle, half
// the longest edge of a right or obtuse one). A brush smaller than this can
// land where no vertex is within reach ("the painted area holds no vertex").
double coverRadius(std::span<const glm::dvec3> positions, std::span<const std::uint32_t> indices);

// The same for one triangle.
double triangleCoverRadius(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

}  // namespace locshade::mesh
