#pragma once
// The footprint of a stroke (paper section 4; stroke-log spec, "Distance and
// footprint"): the vertices D that a stroke may change, their distance d to
// the stroke's centreline, and the painted area C ⊆ D.
//
// d(v) is the Euclidean distance from vertex v to the centreline polyline
// (its segments, not its sample points). D grows from the seed vertices along
// the edges of the welded graph and takes in every vertex it reaches with
// d ≤ reach (inclusive); C is the part of D with d ≤ radius (inclusive).
// Seeds are expanded from even when they are beyond reach themselves (the
// triangle a sample lies on may have no corner within reach), but only
// vertices with d ≤ reach are members.
//
// Cost: O(V · S) time and memory for the V vertices examined (D and the ring
// of vertices just outside it) and the S segments of the centreline; nothing
// is sized by the mesh. Scratch is hash maps, allocated per call.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include "edit/fields.h"
#include "mesh/topology.h"

namespace locshade::edit {

// Distance from p to the segment [a, b]; a degenerate segment (a == b, or so
// short that its squared length underflows) is the point a.
double distanceToSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b);

// Distance from p to the polyline through points (at least one; one point is
// a point distance). A NaN coordinate gives +inf or NaN, never a member.
double distanceToPolyline(const glm::dvec3& p, std::span<const glm::dvec3> points);

struct Footprint {
  static constexpr std::uint32_t kNotInD = std::numeric_limits<std::uint32_t>::max();

  double radius = 0.0;  // C: d ≤ radius
  double reach = 0.0;   // D: d ≤ reach (radius + band, or radius)

  // D: welded vertex ids, ascending. Local index i is vertices[i]; distance
  // and inC are per local index.
  std::vector<std::uint32_t> vertices;
  std::vector<double> distance;
  std::vector<std::uint8_t> inC;  // 1 when distance[i] ≤ radius
  std::size_t cCount = 0;         // number of vertices in C
  // Welded id → local index, for the members of D.
  std::unordered_map<std::uint32_t, std::uint32_t> localOf;
  // Every vertex examined but not in D (the welded neighbours of D, and seeds
  // beyond reach) with its d (> reach, or NaN): the outer end of each edge
  // that crosses ∂D.
  std::unordered_map<std::uint32_t, double> outside;

  std::size_t size() const { return vertices.size(); }
  // Vertices whose d was computed: |D| plus the ring just outside it.
  std::size_t visitedCount() const { return vertices.size() + outside.size(); }
  // The local index of welded vertex w, or kNotInD.
  std::uint32_t localIndex(std::uint32_t w) const {
    const auto it = localOf.find(w);
    return it == localOf.end() ? kNotInD : it->second;
  }
  // d of w if it was examined (a member of D or a vertex just outside it).
  std::optional<double> distanceOf(std::uint32_t w) const;
};

// topology: the welded graph of the primitive. positions: posed, world space
// at the stroke's frame, per glTF vertex. centreline: the stroke's samples in
// painting order, world space (at least one point). seedWelded: welded ids of
// the vertices of the triangles the samples lie on (duplicates are fine; each
// < topology.weldedCount()). radius > 0 and reach ≥ radius, world units.
Footprint computeFootprint(const mesh::Topology& topology, const PositionField& positions,
                           std::span<const glm::dvec3> centreline,
                           std::span<const std::uint32_t> seedWelded, double radius, double reach);

}  // namespace locshade::edit
