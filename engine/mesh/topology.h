#pragma once
// Mesh topology for editing, built once per primitive at load. glTF splits
// vertices at UV and normal seams; brushes and smoothing must cross those
// seams, so editing works on the welded graph: vertices with bit-identical
// rest positions are one welded vertex, and every copy of a welded vertex
// gets the same offset.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace locshade::mesh {

struct Topology {
  // Per glTF vertex: its welded vertex (0 .. weldedCount-1). Welded vertices
  // are numbered in order of their first glTF vertex, so the numbering is
  // deterministic.
  std::vector<std::uint32_t> weldOf;
  // Per welded vertex: its first glTF vertex (the representative).
  std::vector<std::uint32_t> representative;
  // CSR list of the glTF vertices of each welded vertex:
  // copies[copyStart[w] .. copyStart[w+1]).
  std::vector<std::uint32_t> copyStart;
  std::vector<std::uint32_t> copies;
  // Undirected edges of the welded graph, each once with a < b, sorted.
  std::vector<glm::uvec2> edges;
  // One-ring adjacency of the welded graph in CSR form, neighbours sorted:
  // neighbours of w are adjacency[adjacencyStart[w] .. adjacencyStart[w+1]).
  std::vector<std::uint32_t> adjacencyStart;
  std::vector<std::uint32_t> adjacency;
  // Per welded vertex: one third of the area of its incident triangles
  // (barycentric area, rest pose, scene units squared).
  std::vector<double> area;
  // Triangles in welded indices (3 per triangle, the primitive's order);
  // degenerate triangles (two equal welded corners) are kept here but add no
  // self-edges.
  std::vector<std::uint32_t> triangles;

  std::size_t weldedCount() const { return representative.size(); }
  std::span<const std::uint32_t> neighbours(std::uint32_t w) const {
    return {adjacency.data() + adjacencyStart[w], adjacency.data() + adjacencyStart[w + 1]};
  }
  std::span<const std::uint32_t> copiesOf(std::uint32_t w) const {
    return {copies.data() + copyStart[w], copies.data() + copyStart[w + 1]};
  }
};

// Builds the welded topology of a triangle list. positions: the rest pose,
// one per glTF vertex; indices: 3 per triangle, each < positions.size().
Topology buildTopology(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

}  // namespace locshade::mesh
