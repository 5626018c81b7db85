#pragma once
// A bounding volume hierarchy over one posed triangle mesh, for resolving
// stroke samples: ray casts (screen samples) and closest-point queries (world
// samples). Built once from posed positions (O(T log T): 20-40 ms for 100k
// triangles here) and refitted to the positions of other frames (O(T), about
// 2 ms); O(log T) typical query.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace locshade::mesh {

struct SurfacePoint {
  std::uint32_t triangle = 0;   // index of the triangle (indices[3t .. 3t+2])
  glm::dvec3 barycentric{0.0};  // weights of the triangle's three corners, sum 1
  glm::dvec3 position{0.0};     // the point, same space as the BVH's positions
  double distance = 0.0;        // ray parameter t, or distance to the query point
};

class Bvh {
 public:
  // positions: one per vertex (any space; queries use the same space);
  // indices: 3 per triangle. Degenerate (zero-area) triangles are skipped.
  Bvh(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);

  // Nearest hit of the ray origin + t * direction, t > 0 (direction need not
  // be unit; distance is t in its units). Both faces count. Hits at t <= 1e-12
  // are ignored, so a ray leaving the surface misses the triangle it starts
  // on. nullopt: no hit, or a zero direction.
  std::optional<SurfacePoint> raycast(glm::dvec3 origin, glm::dvec3 direction) const;
  // The closest point of the surface to `point` (point-to-triangle distance).
  // nullopt only when no triangle has area. For both queries, equal
  // distances go to the lowest triangle index.
  std::optional<SurfacePoint> closestPoint(glm::dvec3 point) const;

  std::size_t nodeCount() const { return nodes_.size(); }

  // Whether `positions` are, bit for bit, the positions the tree is fitted
  // to (a rigid instance whose matrix did not change between frames).
  bool fittedTo(std::span<const glm::vec3> positions) const;
  // Fits the boxes to new positions of the same vertices, keeping the tree's
  // triangles and their order: O(T) instead of a build's O(T log T). Queries
  // then answer exactly what a tree built on `positions` answers (the same
  // triangles, each tested the same way, boxes as conservative, the same
  // tie rule); only their speed depends on how far the positions moved from
  // those of the build. Returns false, changing nothing, when `positions`
  // has another size or the triangles with a finite non-zero area are not
  // those of the build (a build skips the others): build a new Bvh then.
  bool refit(std::span<const glm::vec3> positions);

 private:
  struct Node {
    glm::vec3 lo, hi;
    std::uint32_t first;  // leaf: first triangle in order_; inner: right child
    std::uint32_t count;  // leaf: triangle count; inner: 0
  };
  std::vector<glm::vec3> input_;  // the positions fitted to, as given
  std::vector<glm::dvec3> positions_;
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace locshade::mesh
