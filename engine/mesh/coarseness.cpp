#include "mesh/coarseness.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace locshade::mesh {

double medianEdgeLength(const Topology& topology, std::span<const glm::dvec3> positions) {
  if (topology.edges.empty()) return 0.0;
  std::vector<double> lengths;
  lengths.reserve(topology.edges.size());
  for (const glm::uvec2& e : topology.edges)
    lengths.push_back(glm::length(positions[topology.representative[e.x]] -
                                  positions[topology.representative[e.y]]));
  const auto middle = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), middle, lengths.end());
  return *middle;
}

double longestEdge(std::span<const glm::dvec3> positions, std::span<const std::uint32_t> indices) {
  double longest = 0.0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    for (std::size_t k = 0; k < 3; ++k)
      longest = std::max(
          longest, glm::length(positions[indices[t + k]] - positions[indices[t + (k + 1) % 3]]));
  return longest;
}

double triangleCoverRadius(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const double ab = glm::length(b - a), bc = glm::length(c - b), ca = glm::length(a - c);
  const double longest = std::max({ab, bc, ca});
  // Obtuse or right (the longest edge's square at least the other two's):
  // the farthest point from every corner is the longest edge's midpoint.
  const double others = ab * ab + bc * bc + ca * ca - longest * longest;
  if (longest * longest >= others) return 0.5 * longest;
  // Acute: the circumcentre, R = abc / (4 area).
  const double twiceArea = glm::length(glm::cross(b - a, c - a));
  return twiceArea > 0.0 ? ab * bc * ca / (2.0 * twiceArea) : 0.5 * longest;
}

double coverRadius(std::span<const glm::dvec3> positions, std::span<const std::uint32_t> indices) {
  double cover = 0.0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    cover = std::max(cover, triangleCoverRadius(positions[indices[t]], positions[indices[t + 1]],
                                                positions[indices[t + 2]]));
  return cover;
}

}  // namespace locshade::mesh
