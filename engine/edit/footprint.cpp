#include "edit/footprint.h"

#include <algorithm>
#include <cassert>
#include <utility>

namespace locshade::edit {

double distanceToSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  double t = 0.0;
  // length2 > 0 but tiny can make the ratio overflow; the clamp absorbs it.
  if (length2 > 0.0) t = std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0);
  return glm::length(p - a - t * ab);
}

double distanceToPolyline(const glm::dvec3& p, std::span<const glm::dvec3> points) {
  assert(!points.empty());
  if (points.size() == 1) return glm::length(p - points[0]);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < points.size(); ++i) {
    best = std::min(best, distanceToSegment(p, points[i - 1], points[i]));
  }
  return best;
}

std::optional<double> Footprint::distanceOf(std::uint32_t w) const {
  const std::uint32_t i = localIndex(w);
  if (i != kNotInD) return distance[i];
  const auto it = outside.find(w);
  if (it != outside.end()) return it->second;
  return std::nullopt;
}

namespace {

// Depth-first growth from the seeds: every vertex reached gets its d once;
// members (d ≤ reach) and seeds are expanded. Returns d of every vertex
// examined, members and not.
std::unordered_map<std::uint32_t, double> grow(const mesh::Topology& topology,
                                               const PositionField& positions,
                                               std::span<const glm::dvec3> centreline,
                                               std::span<const std::uint32_t> seeds, double reach) {
  std::unordered_map<std::uint32_t, double> examined;
  std::vector<std::uint32_t> stack;
  // d of w if this is its first visit, else nothing.
  const auto visit = [&](std::uint32_t w) -> const double* {
    const auto [it, inserted] = examined.try_emplace(w, 0.0);
    if (!inserted) return nullptr;
    it->second = distanceToPolyline(positions.at(topology.representative[w]), centreline);
    return &it->second;
  };
  for (const std::uint32_t s : seeds) {
    assert(s < topology.weldedCount());
    if (visit(s)) stack.push_back(s);
  }
  while (!stack.empty()) {
    const std::uint32_t w = stack.back();
    stack.pop_back();
    for (const std::uint32_t n : topology.neighbours(w)) {
      const double* d = visit(n);
      if (d && *d <= reach) stack.push_back(n);
    }
  }
  return examined;
}

}  // namespace

Footprint computeFootprint(const mesh::Topology& topology, const PositionField& positions,
                           std::span<const glm::dvec3> centreline,
                           std::span<const std::uint32_t> seedWelded, double radius, double reach) {
  assert(!centreline.empty());
  assert(radius > 0.0 && reach >= radius);
  Footprint fp;
  fp.radius = radius;
  fp.reach = reach;
  const std::unordered_map<std::uint32_t, double> examined =
      grow(topology, positions, centreline, seedWelded, reach);

  // Split off the members, in ascending welded order (deterministic); the
  // rest (a ring, far fewer) go to a fresh map instead of being erased from
  // this one member by member.
  std::vector<std::pair<std::uint32_t, double>> members;
  members.reserve(examined.size());
  std::size_t outsideCount = 0;
  for (const auto& [w, d] : examined) {
    if (d <= reach)
      members.emplace_back(w, d);
    else
      ++outsideCount;
  }
  fp.outside.reserve(outsideCount);
  for (const auto& [w, d] : examined)
    if (!(d <= reach)) fp.outside.emplace(w, d);
  std::sort(members.begin(), members.end());
  fp.vertices.reserve(members.size());
  fp.distance.reserve(members.size());
  fp.inC.reserve(members.size());
  fp.localOf.reserve(members.size());
  for (const auto& [w, d] : members) {
    fp.localOf.emplace(w, static_cast<std::uint32_t>(fp.vertices.size()));
    fp.vertices.push_back(w);
    fp.distance.push_back(d);
    const bool c = d <= radius;
    fp.inC.push_back(c ? 1 : 0);
    fp.cCount += c ? 1 : 0;
  }
  return fp;
}

}  // namespace locshade::edit
