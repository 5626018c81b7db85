#include "edit/constraints.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>

namespace locshade::edit {
namespace {

using Kind = ConstraintPoint::Kind;

// Lower wins in mergeConstraints.
int priority(Kind kind) {
  switch (kind) {
    case Kind::Refine:
      return 0;
    case Kind::Boundary:
      return 1;
    case Kind::KeepOuter:
      return 2;
    case Kind::KeepShade:
      return 3;
  }
  return 4;
}

bool isLit(double term, double offset, double threshold) {
  return term + offset >= threshold;
}

// Per welded vertex reads of the fields, through the representative.
struct Reader {
  const mesh::Topology& topology;
  const PositionField& positions;
  const FloatField& term;
  const FloatField& offset;
  glm::dvec3 position(std::uint32_t w) const { return positions.at(topology.representative[w]); }
  double termAt(std::uint32_t w) const { return term.at(topology.representative[w]); }
  double offsetAt(std::uint32_t w) const { return offset.at(topology.representative[w]); }
};

// A point at parameter t along the edge from a to b, with term and offset
// interpolated linearly with the same t.
struct EdgeSample {
  glm::dvec3 position;
  double term;
  double offset;
};
EdgeSample sampleEdge(const Reader& r, std::uint32_t a, std::uint32_t b, double t) {
  const glm::dvec3 pa = r.position(a);
  const double ta = r.termAt(a), oa = r.offsetAt(a);
  return {pa + t * (r.position(b) - pa), ta + t * (r.termAt(b) - ta),
          oa + t * (r.offsetAt(b) - oa)};
}

struct Candidate {
  std::uint32_t lo, hi;  // the edge, lo < hi
  ConstraintPoint point;
};

// One edge (a in D at local index la, b its neighbour at local index lb or
// kNotInD; a < b when both are in D): appends its Boundary, KeepOuter and
// KeepShade points. The caller looks lb up once (the map lookups were most
// of the extraction's time).
void edgeConstraints(const Footprint& fp, const Reader& r, std::uint32_t a, std::uint32_t la,
                     std::uint32_t b, std::uint32_t lb, double threshold, BoundaryBrush brush,
                     std::vector<Candidate>& out) {
  const bool bInD = lb != Footprint::kNotInD;
  const bool aInC = fp.inC[la] != 0, bInC = bInD && fp.inC[lb] != 0;
  const double da = fp.distance[la];
  const double db = bInD ? fp.distance[lb] : fp.outside.at(b);
  if (!std::isfinite(db)) return;  // a vertex with no valid position bounds nothing
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  bool boundary = false;
  if (aInC != bInC) {
    // Boundary constraint (eq. 5, second line): from the end in C outwards.
    const std::uint32_t c = aInC ? a : b, o = aInC ? b : a;
    const double dc = aInC ? da : db, dout = aInC ? db : da;
    const EdgeSample x = sampleEdge(r, c, o, (fp.radius - dc) / (dout - dc));
    const bool lit = isLit(x.term, x.offset, threshold);
    if (brush == BoundaryBrush::Light ? !lit : lit) {
      out.push_back({lo, hi, {x.position, threshold - x.term, Kind::Boundary}});
      boundary = true;
    }
  }
  if (!bInD && !(boundary && fp.reach == fp.radius)) {
    // eq. 5, first line: keep o_k on ∂D.
    const EdgeSample x = sampleEdge(r, a, b, (fp.reach - da) / (db - da));
    out.push_back({lo, hi, {x.position, x.offset, Kind::KeepOuter}});
  }
  if (bInD && !aInC && !bInC) {
    // eq. 5, first line: keep o_k on ∂B_k ∩ (D − C).
    const double sa = r.termAt(a) + r.offsetAt(a) - threshold;
    const double sb = r.termAt(b) + r.offsetAt(b) - threshold;
    if ((sa >= 0.0) != (sb >= 0.0)) {
      const EdgeSample x = sampleEdge(r, a, b, sa / (sa - sb));
      out.push_back({lo, hi, {x.position, x.offset, Kind::KeepShade}});
    }
  }
}

using Cell = std::array<std::int64_t, 3>;
struct CellHash {
  std::size_t operator()(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull;
    h ^= (h >> 29) ^ (static_cast<std::uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full);
    h ^= (h >> 31) ^ (static_cast<std::uint64_t>(c[2]) * 0x165667B19E3779F9ull);
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
};

// Cell indices saturate at +-2^62: a tolerance tiny beside the coordinates
// (the session refuses such radii, see kMinRadiusFraction) then merges
// neighbours of the saturated cell wrongly but never converts out of range,
// and cell + 1 in findGroup never overflows.
std::int64_t cellIndex(double coordinate, double tolerance) {
  constexpr double kLimit = 4611686018427387904.0;  // 2^62
  const double q = std::floor(coordinate / tolerance);
  return static_cast<std::int64_t>(std::clamp(q, -kLimit, kLimit));
}

Cell cellOf(const glm::dvec3& p, double tolerance) {
  assert(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  return {cellIndex(p.x, tolerance), cellIndex(p.y, tolerance), cellIndex(p.z, tolerance)};
}

// The earliest group whose first point is within tolerance of p, or -1.
std::int64_t findGroup(const std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash>& grid,
                       const std::vector<glm::dvec3>& groupAnchor, const glm::dvec3& p,
                       const Cell& cell, double tolerance) {
  std::int64_t best = -1;
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
        if (it == grid.end()) continue;
        for (const std::uint32_t g : it->second) {
          if (glm::length(p - groupAnchor[g]) <= tolerance && (best < 0 || g < best)) best = g;
        }
      }
    }
  }
  return best;
}

}  // namespace

std::vector<ConstraintPoint> mergeConstraints(std::span<const ConstraintPoint> points,
                                              double tolerance) {
  assert(tolerance > 0.0);
  // group points around the first point of each group
  std::unordered_map<Cell, std::vector<std::uint32_t>, CellHash> grid;
  std::vector<glm::dvec3> anchor;
  std::vector<std::uint32_t> groupOf(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Cell cell = cellOf(points[i].position, tolerance);
    const std::int64_t g = findGroup(grid, anchor, points[i].position, cell, tolerance);
    if (g >= 0) {
      groupOf[i] = static_cast<std::uint32_t>(g);
      continue;
    }
    groupOf[i] = static_cast<std::uint32_t>(anchor.size());
    grid[cell].push_back(groupOf[i]);
    anchor.push_back(points[i].position);
  }
  // per group: the winning kind, then the mean of its points
  std::vector<int> best(anchor.size(), std::numeric_limits<int>::max());
  for (std::size_t i = 0; i < points.size(); ++i) {
    best[groupOf[i]] = std::min(best[groupOf[i]], priority(points[i].kind));
  }
  std::vector<ConstraintPoint> merged(anchor.size(), ConstraintPoint{});
  std::vector<std::size_t> count(anchor.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t g = groupOf[i];
    if (priority(points[i].kind) != best[g]) continue;
    merged[g].position += points[i].position;
    merged[g].value += points[i].value;
    merged[g].kind = points[i].kind;
    ++count[g];
  }
  for (std::size_t g = 0; g < merged.size(); ++g) {
    const auto n = static_cast<double>(count[g]);
    merged[g].position /= n;
    merged[g].value /= n;
  }
  return merged;
}

std::vector<ConstraintPoint> extractConstraints(const Footprint& footprint,
                                                const mesh::Topology& topology,
                                                const PositionField& positions,
                                                const FloatField& term, const FloatField& offset,
                                                double threshold, BoundaryBrush brush) {
  const Reader reader{topology, positions, term, offset};
  std::vector<Candidate> candidates;
  // every edge touching D once: from its end in D, or from its lower end
  for (std::uint32_t la = 0; la < footprint.size(); ++la) {
    const std::uint32_t a = footprint.vertices[la];
    for (const std::uint32_t b : topology.neighbours(a)) {
      const std::uint32_t lb = footprint.localIndex(b);
      if (b < a && lb != Footprint::kNotInD) continue;
      edgeConstraints(footprint, reader, a, la, b, lb, threshold, brush, candidates);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& l, const Candidate& r) {
                     return std::tuple(l.lo, l.hi, priority(l.point.kind)) <
                            std::tuple(r.lo, r.hi, priority(r.point.kind));
                   });
  std::vector<ConstraintPoint> points;
  points.reserve(candidates.size());
  for (const Candidate& c : candidates) points.push_back(c.point);
  return mergeConstraints(points, kConstraintMergeTolerance * footprint.radius);
}

std::vector<ConstraintPoint> refinementPoints(const Footprint& footprint,
                                              const mesh::Topology& topology,
                                              const PositionField& positions,
                                              const FloatField& term, const FloatField& oldOffset,
                                              std::span<const double> newOffset, double threshold,
                                              BoundaryBrush brush, double margin) {
  assert(newOffset.size() == footprint.size());
  const Reader reader{topology, positions, term, oldOffset};
  std::vector<ConstraintPoint> points;
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    const std::uint32_t w = footprint.vertices[i];
    const double t = reader.termAt(w);
    const bool lit = isLit(t, newOffset[i], threshold);
    bool wantLit = false;
    if (footprint.inC[i] != 0) {
      wantLit = brush == BoundaryBrush::Light;
    } else {
      wantLit = isLit(t, reader.offsetAt(w), threshold);
    }
    if (lit == wantLit) continue;
    const double value = threshold - t + (wantLit ? margin : -margin);
    points.push_back({reader.position(w), value, Kind::Refine});
  }
  return points;
}

namespace {

std::vector<double> gather(const Footprint& footprint, const mesh::Topology& topology,
                           const FloatField& field) {
  std::vector<double> values(footprint.size());
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    values[i] = field.at(topology.representative[footprint.vertices[i]]);
  }
  return values;
}

}  // namespace

std::vector<ConstraintPoint> refinementPoints(const Footprint& footprint,
                                              const mesh::Topology& topology,
                                              const PositionField& positions,
                                              const FloatField& term, const FloatField& oldOffset,
                                              const FloatField& newOffset, double threshold,
                                              BoundaryBrush brush, double margin) {
  return refinementPoints(footprint, topology, positions, term, oldOffset,
                          gather(footprint, topology, newOffset), threshold, brush, margin);
}

RegionMetrics regionMetrics(const Footprint& footprint, const mesh::Topology& topology,
                            const FloatField& term, const FloatField& oldOffset,
                            std::span<const double> newOffset, double threshold,
                            BoundaryBrush brush) {
  assert(newOffset.size() == footprint.size());
  RegionMetrics m;
  double areaC = 0.0, areaCOk = 0.0, areaWrong = 0.0;
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    const std::uint32_t w = footprint.vertices[i];
    const std::uint32_t v = topology.representative[w];
    const double t = term.at(v), area = topology.area[w];
    const bool lit = isLit(t, newOffset[i], threshold);
    if (footprint.inC[i] != 0) {
      const bool ok = lit == (brush == BoundaryBrush::Light);
      areaC += area;
      (ok ? areaCOk : areaWrong) += area;
      m.wrongInC += ok ? 0 : 1;
    } else if (lit != isLit(t, oldOffset.at(v), threshold)) {
      areaWrong += area;
      ++m.changedOutsideC;
    }
  }
  if (areaC > 0.0) {
    m.fracCOk = areaCOk / areaC;
    m.regionError = areaWrong / areaC;
  } else {
    m.fracCOk = m.wrongInC == 0 ? 1.0 : 0.0;
    m.regionError =
        m.wrongInC + m.changedOutsideC == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  }
  return m;
}

RegionMetrics regionMetrics(const Footprint& footprint, const mesh::Topology& topology,
                            const FloatField& term, const FloatField& oldOffset,
                            const FloatField& newOffset, double threshold, BoundaryBrush brush) {
  return regionMetrics(footprint, topology, term, oldOffset, gather(footprint, topology, newOffset),
                       threshold, brush);
}

}  // namespace locshade::edit
