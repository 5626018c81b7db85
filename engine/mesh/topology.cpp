#include "mesh/topology.h"

#include <algorithm>
#include <array>
#include <bit>
#include <limits>
#include <string>

#include "error.h"

namespace locshade::mesh {
namespace {

using Key = std::array<std::uint32_t, 3>;
constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

// The float's bit pattern, with -0.0 folded onto +0.0 so both weld.
std::uint32_t bitsOf(float f) {
  return f == 0.0f ? 0u : std::bit_cast<std::uint32_t>(f);
}

Key keyOf(const glm::vec3& p) {
  return {bitsOf(p.x), bitsOf(p.y), bitsOf(p.z)};
}

std::uint64_t hashOf(const Key& k) {
  std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
  h ^= (h >> 29) ^ (k[1] * 0xC2B2AE3D27D4EB4Full);
  h ^= (h >> 31) ^ (k[2] * 0x165667B19E3779F9ull);
  h ^= h >> 32;
  return h * 0xD6E8FEB86659FD93ull;
}

void checkInput(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
  if (positions.size() >= kEmpty) {
    throw Error("topology: " + std::to_string(positions.size()) +
                " vertices exceed the 32-bit index range");
  }
  if (indices.size() % 3 != 0) {
    throw Error("topology: " + std::to_string(indices.size()) +
                " indices is not a whole number of triangles");
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= positions.size()) {
      throw Error("topology: indices[" + std::to_string(i) + "] = " + std::to_string(indices[i]) +
                  " is out of range (" + std::to_string(positions.size()) + " vertices)");
    }
  }
}

// Fills weldOf and representative: an open-addressing table keyed on the
// position's bit pattern, so equal positions meet in O(1) expected time.
void weld(std::span<const glm::vec3> positions, Topology& t) {
  std::size_t capacity = 16;
  while (capacity < 2 * positions.size()) capacity *= 2;
  const std::size_t mask = capacity - 1;
  std::vector<std::uint32_t> table(capacity, kEmpty);
  std::vector<Key> keys;  // per welded vertex
  t.weldOf.resize(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Key key = keyOf(positions[v]);
    std::size_t slot = static_cast<std::size_t>(hashOf(key)) & mask;
    while (table[slot] != kEmpty && keys[table[slot]] != key) slot = (slot + 1) & mask;
    if (table[slot] == kEmpty) {
      table[slot] = static_cast<std::uint32_t>(keys.size());
      keys.push_back(key);
      t.representative.push_back(static_cast<std::uint32_t>(v));
    }
    t.weldOf[v] = table[slot];
  }
}

// Counting sort of the glTF vertices by welded vertex (stable: copies of a
// welded vertex are listed in increasing glTF index, representative first).
void buildCopies(Topology& t) {
  const std::size_t n = t.weldedCount();
  t.copyStart.assign(n + 1, 0);
  for (std::uint32_t w : t.weldOf) ++t.copyStart[w + 1];
  for (std::size_t w = 0; w < n; ++w) t.copyStart[w + 1] += t.copyStart[w];
  std::vector<std::uint32_t> cursor(t.copyStart.begin(), t.copyStart.end() - 1);
  t.copies.resize(t.weldOf.size());
  for (std::size_t v = 0; v < t.weldOf.size(); ++v) {
    t.copies[cursor[t.weldOf[v]]++] = static_cast<std::uint32_t>(v);
  }
}

// Stable counting sort of `in` by component `c` (keys < n) into `out`.
void countingSort(const std::vector<glm::uvec2>& in, int c, std::size_t n,
                  std::vector<glm::uvec2>& out) {
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const glm::uvec2& e : in) ++start[e[c] + 1];
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  out.resize(in.size());
  for (const glm::uvec2& e : in) out[start[e[c]]++] = e;
}

// Unique sorted edges in O(V + T): two counting-sort passes (by b, then
// stably by a) order the triangle sides lexicographically; then deduplicate.
void buildEdges(Topology& t) {
  std::vector<glm::uvec2> sides;
  sides.reserve(t.triangles.size());
  for (std::size_t i = 0; i < t.triangles.size(); i += 3) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = t.triangles[i + k];
      const std::uint32_t b = t.triangles[i + (k + 1) % 3];
      if (a != b) sides.emplace_back(std::min(a, b), std::max(a, b));  // no self-edges
    }
  }
  std::vector<glm::uvec2> byB;
  countingSort(sides, 1, t.weldedCount(), byB);
  countingSort(byB, 0, t.weldedCount(), sides);
  t.edges.clear();
  for (const glm::uvec2& e : sides) {
    if (t.edges.empty() || t.edges.back() != e) t.edges.push_back(e);
  }
}

// CSR one-ring from the sorted edges. Walking the edges in order appends, for
// each vertex w, first its neighbours below w (from earlier blocks, in
// increasing order) and then those above (its own block), so every list ends
// up sorted without a sort.
void buildAdjacency(Topology& t) {
  const std::size_t n = t.weldedCount();
  t.adjacencyStart.assign(n + 1, 0);
  for (const glm::uvec2& e : t.edges) {
    ++t.adjacencyStart[e.x + 1];
    ++t.adjacencyStart[e.y + 1];
  }
  for (std::size_t w = 0; w < n; ++w) t.adjacencyStart[w + 1] += t.adjacencyStart[w];
  std::vector<std::uint32_t> cursor(t.adjacencyStart.begin(), t.adjacencyStart.end() - 1);
  t.adjacency.resize(2 * t.edges.size());
  for (const glm::uvec2& e : t.edges) {
    t.adjacency[cursor[e.x]++] = e.y;
    t.adjacency[cursor[e.y]++] = e.x;
  }
}

// Barycentric area: each triangle gives a third of its area to each corner.
void buildAreas(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                Topology& t) {
  t.area.assign(t.weldedCount(), 0.0);
  for (std::size_t i = 0; i < indices.size(); i += 3) {
    const glm::dvec3 p0(positions[indices[i]]);
    const glm::dvec3 p1(positions[indices[i + 1]]);
    const glm::dvec3 p2(positions[indices[i + 2]]);
    const double third = glm::length(glm::cross(p1 - p0, p2 - p0)) / 6.0;
    for (std::size_t k = 0; k < 3; ++k) t.area[t.triangles[i + k]] += third;
  }
}

}  // namespace

Topology buildTopology(std::span<const glm::vec3> positions,
                       std::span<const std::uint32_t> indices) {
  checkInput(positions, indices);
  Topology t;
  weld(positions, t);
  buildCopies(t);
  t.triangles.resize(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) t.triangles[i] = t.weldOf[indices[i]];
  buildEdges(t);
  buildAdjacency(t);
  buildAreas(positions, indices, t);
  return t;
}

}  // namespace locshade::mesh
