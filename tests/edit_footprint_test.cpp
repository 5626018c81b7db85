// Tests of engine/edit/footprint and engine/edit/constraints: the stroke's
// footprint against brute force over every vertex, constraint points against
// the spec's definitions on synthetic meshes, and hand-checked refinement and
// metrics.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/closest_point.hpp>

#include "edit/constraints.h"
#include "edit/fields.h"
#include "edit/footprint.h"
#include "mesh/topology.h"
#include "testing/meshes.h"

namespace locshade::edit {
namespace {

using Kind = ConstraintPoint::Kind;
using testing::append;
using testing::grid;
using testing::TestMesh;
using testing::uvSphere;

// A grid split at column `seam` into two primitives' worth of vertices: the
// seam column exists twice with bit-identical positions (a UV seam).
TestMesh seamGrid(int nx, int ny, double h, int ox, int oy, int seam) {
  TestMesh m = grid(seam, ny, h, ox, oy);
  append(m, grid(nx - seam, ny, h, ox - seam, oy));
  return m;
}

struct Surface {
  TestMesh mesh;
  mesh::Topology topology;
  explicit Surface(TestMesh m)
      : mesh(std::move(m)), topology(mesh::buildTopology(mesh.positions, mesh.indices)) {}

  PositionField positions() const { return {glm::value_ptr(mesh.positions[0]), 3}; }
  glm::dvec3 at(std::uint32_t w) const {
    return glm::dvec3(mesh.positions[topology.representative[w]]);
  }
  std::uint32_t triangleCount() const {
    return static_cast<std::uint32_t>(mesh.indices.size() / 3);
  }
  // The welded corners of the triangle in [first, end) whose centroid is
  // nearest each sample: stands in for "the triangle the sample lies on".
  std::vector<std::uint32_t> seeds(
      std::span<const glm::dvec3> samples, std::uint32_t first = 0,
      std::uint32_t end = std::numeric_limits<std::uint32_t>::max()) const {
    end = std::min(end, triangleCount());
    std::vector<std::uint32_t> out;
    for (const glm::dvec3& p : samples) {
      std::uint32_t best = first;
      double bestD = std::numeric_limits<double>::infinity();
      for (std::uint32_t t = first; t < end; ++t) {
        glm::dvec3 c(0.0);
        for (std::uint32_t k = 0; k < 3; ++k)
          c += glm::dvec3(mesh.positions[mesh.indices[3 * t + k]]);
        const double d = glm::distance(c / 3.0, p);
        if (d < bestD) bestD = d, best = t;
      }
      for (std::uint32_t k = 0; k < 3; ++k)
        out.push_back(topology.weldOf[mesh.indices[3 * best + k]]);
    }
    return out;
  }
  // Every welded vertex accepted by `keep` with d ≤ reach, ascending.
  std::vector<std::uint32_t> bruteForce(std::span<const glm::dvec3> line, double reach,
                                        const std::function<bool(std::uint32_t)>& keep) const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t w = 0; w < topology.weldedCount(); ++w) {
      if (keep(w) && distanceToPolyline(at(w), line) <= reach) out.push_back(w);
    }
    return out;
  }
};

bool always(std::uint32_t) {
  return true;
}

// Distance to a polyline by glm's closest point, independent of the engine's.
double referenceDistance(const glm::dvec3& p, std::span<const glm::dvec3> line) {
  if (line.size() == 1) return glm::distance(p, line[0]);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const glm::dvec3 q =
        line[i - 1] == line[i] ? line[i] : glm::closestPointOnLine(p, line[i - 1], line[i]);
    best = std::min(best, glm::distance(p, q));
  }
  return best;
}

// Checks the footprint's own invariants and its distances against glm.
void expectConsistent(const Footprint& fp, const Surface& s, std::span<const glm::dvec3> line) {
  ASSERT_EQ(fp.distance.size(), fp.size());
  ASSERT_EQ(fp.inC.size(), fp.size());
  ASSERT_EQ(fp.localOf.size(), fp.size());
  EXPECT_TRUE(std::is_sorted(fp.vertices.begin(), fp.vertices.end()));
  std::size_t c = 0;
  for (std::uint32_t i = 0; i < fp.size(); ++i) {
    const std::uint32_t w = fp.vertices[i];
    EXPECT_EQ(fp.localIndex(w), i);
    EXPECT_NEAR(fp.distance[i], referenceDistance(s.at(w), line), 1e-12) << "welded vertex " << w;
    EXPECT_LE(fp.distance[i], fp.reach);
    EXPECT_EQ(fp.inC[i] != 0, fp.distance[i] <= fp.radius) << "welded vertex " << w;
    c += fp.inC[i];
  }
  EXPECT_EQ(fp.cCount, c);
  for (const auto& [w, d] : fp.outside) {
    EXPECT_GT(d, fp.reach) << "welded vertex " << w;
    EXPECT_EQ(fp.localIndex(w), Footprint::kNotInD);
  }
}

TEST(Footprint, segmentDistanceHandlesDegenerateSegments) {
  const glm::dvec3 a(1.0, 2.0, 3.0), p(4.0, 6.0, 3.0);
  EXPECT_DOUBLE_EQ(distanceToSegment(p, a, a), 5.0);
  const double tiny = distanceToSegment(p, a, a + glm::dvec3(1e-300, 0.0, 0.0));
  EXPECT_TRUE(std::isfinite(tiny));
  EXPECT_NEAR(tiny, 5.0, 1e-12);
  const glm::dvec3 l(-1.0, 0.0, 0.0), r(1.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(distanceToSegment({0.25, 1.0, 0.0}, l, r), 1.0);
  EXPECT_DOUBLE_EQ(distanceToSegment({3.0, 0.0, 0.0}, l, r), 2.0);
  EXPECT_DOUBLE_EQ(distanceToSegment({-4.0, 0.0, 4.0}, l, r), 5.0);
  const std::vector<glm::dvec3> repeated{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  EXPECT_DOUBLE_EQ(distanceToPolyline({0.5, 2.0, 0.0}, repeated), 2.0);
  const std::vector<glm::dvec3> point{{1, 1, 1}};
  EXPECT_DOUBLE_EQ(distanceToPolyline({1.0, 1.0, 3.0}, point), 2.0);
}

TEST(Footprint, gridEqualsBruteForceSet) {
  const Surface s(grid(80, 80, 0.05, 40, 40));
  const std::vector<glm::dvec3> line{{-0.8, -0.3, 0.0}, {0.1, 0.42, 0.0}, {0.9, 0.1, 0.0}};
  const double radius = 0.2, reach = 0.35;
  const Footprint fp =
      computeFootprint(s.topology, s.positions(), line, s.seeds(line), radius, reach);
  expectConsistent(fp, s, line);
  EXPECT_EQ(fp.vertices, s.bruteForce(line, reach, always));
  EXPECT_EQ(fp.cCount, s.bruteForce(line, radius, always).size());
}

TEST(Footprint, resultDoesNotDependOnSeedOrder) {
  const Surface s(grid(60, 60, 0.05, 30, 30));
  const std::vector<glm::dvec3> line{{-0.6, -0.2, 0.0}, {0.5, 0.3, 0.0}};
  std::vector<std::uint32_t> seeds = s.seeds(line);
  const Footprint a = computeFootprint(s.topology, s.positions(), line, seeds, 0.2, 0.3);
  std::reverse(seeds.begin(), seeds.end());
  const Footprint b = computeFootprint(s.topology, s.positions(), line, seeds, 0.2, 0.3);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.inC, b.inC);
}

TEST(Footprint, sphereEqualsBruteForceSet) {
  const Surface s(uvSphere(32, 64));
  const glm::dvec3 p0 = glm::normalize(glm::dvec3(0.3, 0.5, 0.8));
  const glm::dvec3 p1 = glm::normalize(glm::dvec3(-0.2, 0.6, 0.75));
  const std::vector<glm::dvec3> line{p0, p1};
  const Footprint fp = computeFootprint(s.topology, s.positions(), line, s.seeds(line), 0.3, 0.5);
  expectConsistent(fp, s, line);
  EXPECT_EQ(fp.vertices, s.bruteForce(line, 0.5, always));
  EXPECT_GT(fp.cCount, 20u);
}

TEST(Footprint, stopsAtDisconnectedSurface) {
  TestMesh m = grid(40, 40, 0.05, 20, 20, 0.0f);
  const auto sheetTriangles = static_cast<std::uint32_t>(m.indices.size() / 3);
  append(m, grid(40, 40, 0.05, 20, 20, 1e-3f));
  const Surface s(std::move(m));
  const std::vector<glm::dvec3> line{{-0.2, 0.01, 0.0}, {0.25, 0.03, 0.0}};
  const Footprint fp =
      computeFootprint(s.topology, s.positions(), line, s.seeds(line, 0, sheetTriangles), 0.2, 0.3);
  expectConsistent(fp, s, line);
  const auto onA = [&](std::uint32_t w) { return s.at(w).z == 0.0; };
  const auto onB = [&](std::uint32_t w) { return s.at(w).z != 0.0; };
  ASSERT_FALSE(s.bruteForce(line, 0.3, onB).empty()) << "the other sheet is within reach";
  EXPECT_EQ(fp.vertices, s.bruteForce(line, 0.3, onA));
  for (const std::uint32_t w : fp.vertices) EXPECT_EQ(s.at(w).z, 0.0) << "welded vertex " << w;
}

TEST(Footprint, crossesWeldedSeam) {
  const Surface s(seamGrid(40, 40, 0.05, 20, 20, 20));  // the seam is x = 0
  ASSERT_EQ(s.topology.weldedCount(), s.mesh.positions.size() - 41);
  const std::vector<glm::dvec3> line{{-0.3, 0.02, 0.0}, {-0.1, 0.0, 0.0}};  // left of the seam
  const std::uint32_t leftTriangles = 2 * 20 * 40;
  const Footprint fp =
      computeFootprint(s.topology, s.positions(), line, s.seeds(line, 0, leftTriangles), 0.2, 0.3);
  expectConsistent(fp, s, line);
  EXPECT_EQ(fp.vertices, s.bruteForce(line, 0.3, always));
  const auto right = std::count_if(fp.vertices.begin(), fp.vertices.end(),
                                   [&](std::uint32_t w) { return s.at(w).x > 0.0; });
  EXPECT_GT(right, 10);
}

TEST(Footprint, seedBeyondReachIsExpandedButNotMember) {
  const Surface s(grid(10, 10, 1.0, 5, 5));
  const std::uint32_t seed = 5 * 11 + 5, target = 5 * 11 + 6;  // (0, 0) and (1, 0)
  const std::vector<glm::dvec3> line{s.at(target)};
  const std::vector<std::uint32_t> seeds{seed};
  const Footprint fp = computeFootprint(s.topology, s.positions(), line, seeds, 0.5, 0.5);
  EXPECT_EQ(fp.vertices, std::vector<std::uint32_t>{target});
  EXPECT_EQ(fp.cCount, 1u);
  ASSERT_TRUE(fp.distanceOf(seed).has_value());
  EXPECT_DOUBLE_EQ(*fp.distanceOf(seed), 1.0);
  EXPECT_FALSE(fp.distanceOf(0).has_value());

  const Footprint none = computeFootprint(s.topology, s.positions(), line, {}, 0.5, 0.5);
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.visitedCount(), 0u);
}

TEST(Footprint, visitedCountIsIndependentOfMeshSize) {
  const Surface big(grid(400, 400, 0.05, 200, 200));
  const Surface small(grid(40, 40, 0.05, 20, 20));
  const std::vector<glm::dvec3> line{{-0.2, 0.01, 0.0}, {0.25, 0.13, 0.0}};
  const Footprint a =
      computeFootprint(big.topology, big.positions(), line, big.seeds(line), 0.2, 0.35);
  const Footprint b =
      computeFootprint(small.topology, small.positions(), line, small.seeds(line), 0.2, 0.35);
  EXPECT_EQ(a.visitedCount(), b.visitedCount());
  EXPECT_EQ(a.size(), b.size());
  EXPECT_EQ(a.cCount, b.cCount);
  EXPECT_LT(b.visitedCount(), small.topology.weldedCount() / 4);
  std::set<std::tuple<double, double>> pa, pb;
  for (const std::uint32_t w : a.vertices) pa.emplace(big.at(w).x, big.at(w).y);
  for (const std::uint32_t w : b.vertices) pb.emplace(small.at(w).x, small.at(w).y);
  EXPECT_EQ(pa, pb);
}

// --- constraints -----------------------------------------------------------

// A per-glTF-vertex field from a function of the position.
std::vector<float> fieldOf(const Surface& s, const std::function<double(glm::dvec3)>& f) {
  std::vector<float> out;
  for (const glm::vec3& p : s.mesh.positions) out.push_back(static_cast<float>(f(glm::dvec3(p))));
  return out;
}
FloatField view(const std::vector<float>& v) {
  return {v.data(), 1, 0};
}

std::vector<ConstraintPoint> ofKind(const std::vector<ConstraintPoint>& points, Kind kind) {
  std::vector<ConstraintPoint> out;
  for (const ConstraintPoint& p : points) {
    if (p.kind == kind) out.push_back(p);
  }
  return out;
}

// Welded edges with exactly one end within `inner` and the other beyond it.
std::size_t crossingEdges(const Surface& s, std::span<const glm::dvec3> line, double level) {
  std::size_t n = 0;
  for (const glm::uvec2& e : s.topology.edges) {
    const bool a = distanceToPolyline(s.at(e.x), line) <= level;
    const bool b = distanceToPolyline(s.at(e.y), line) <= level;
    n += a != b ? 1 : 0;
  }
  return n;
}

// The smallest distance between two of the points.
double closestPair(const std::vector<ConstraintPoint>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      best = std::min(best, glm::distance(points[i].position, points[j].position));
    }
  }
  return best;
}

TEST(Constraints, crossingsLieAtRadiusAndReach) {
  const Surface s(grid(80, 80, 0.05, 40, 40));
  // The line runs past the grid on both sides, so d is linear along every
  // edge that crosses ∂C or ∂D and the crossing is exact.
  const std::vector<glm::dvec3> line{{-3.0, 0.013, 0.0}, {3.0, 0.013, 0.0}};
  const double radius = 0.2371, band = 0.2;
  const std::vector<glm::dvec3> seedAt{{0.0, 0.013, 0.0}};
  const Footprint fp =
      computeFootprint(s.topology, s.positions(), line, s.seeds(seedAt), radius, radius + band);
  const auto offsetOf = [](glm::dvec3 p) { return 0.05 + 0.01 * p.x + 0.02 * p.y; };
  const std::vector<float> term = fieldOf(s, [](glm::dvec3) { return 0.3; });
  const std::vector<float> offset = fieldOf(s, offsetOf);
  const auto points = extractConstraints(fp, s.topology, s.positions(), view(term), view(offset),
                                         0.5, BoundaryBrush::Light);
  const auto boundary = ofKind(points, Kind::Boundary);
  const auto outer = ofKind(points, Kind::KeepOuter);
  EXPECT_EQ(boundary.size(), crossingEdges(s, line, radius));  // all of ∂C is dark
  EXPECT_EQ(outer.size(), crossingEdges(s, line, radius + band));
  EXPECT_TRUE(ofKind(points, Kind::KeepShade).empty());
  EXPECT_EQ(boundary.size() + outer.size(), points.size());
  for (const ConstraintPoint& p : boundary) {
    EXPECT_NEAR(distanceToPolyline(p.position, line), radius, 1e-9);
    EXPECT_NEAR(p.value, 0.5 - static_cast<double>(0.3f), 1e-12);
  }
  for (const ConstraintPoint& p : outer) {
    EXPECT_NEAR(distanceToPolyline(p.position, line), radius + band, 1e-9);
    EXPECT_NEAR(p.value, offsetOf(p.position), 1e-7);  // o_k(x), float-rounded field
  }
  EXPECT_GT(closestPair(points), kConstraintMergeTolerance * radius);
}

TEST(Constraints, lightAndDarkSelectOppositeHalves) {
  const Surface s(grid(60, 60, 0.05, 30, 30));
  const std::vector<glm::dvec3> line{{0.0123, 0.0071, 0.0}};
  const double radius = 0.5, band = 0.25;
  const Footprint fp =
      computeFootprint(s.topology, s.positions(), line, s.seeds(line), radius, radius + band);
  const std::vector<float> term = fieldOf(s, [](glm::dvec3 p) { return 0.5 + 0.3 * p.x; });
  const FloatField zero{};
  const auto light = extractConstraints(fp, s.topology, s.positions(), view(term), zero, 0.5,
                                        BoundaryBrush::Light);
  const auto dark =
      extractConstraints(fp, s.topology, s.positions(), view(term), zero, 0.5, BoundaryBrush::Dark);
  const auto bl = ofKind(light, Kind::Boundary), bd = ofKind(dark, Kind::Boundary);
  EXPECT_EQ(bl.size() + bd.size(), crossingEdges(s, line, radius));
  EXPECT_GT(bl.size(), 10u);
  EXPECT_GT(bd.size(), 10u);
  for (const ConstraintPoint& p : bl) {
    EXPECT_LT(p.position.x, 1e-9);
    EXPECT_GT(p.value, 0.0);
    EXPECT_NEAR(p.value, -0.3 * p.position.x, 1e-7);
  }
  for (const ConstraintPoint& p : bd) {
    EXPECT_GT(p.position.x, -1e-9);
    EXPECT_LE(p.value, 0.0);
    EXPECT_NEAR(p.value, -0.3 * p.position.x, 1e-7);
  }
  // Keep points do not depend on the brush.
  EXPECT_EQ(ofKind(light, Kind::KeepOuter).size(), ofKind(dark, Kind::KeepOuter).size());
  // ∂B_k is the column x = 0, whose vertices are exactly at the threshold
  // (lit): every crossing in D − C is at one of them, each merged to one point.
  std::size_t expected = 0;
  for (std::uint32_t i = 0; i < fp.size(); ++i) {
    const std::uint32_t w = fp.vertices[i];
    if (fp.inC[i] || s.at(w).x != 0.0) continue;
    for (const std::uint32_t n : s.topology.neighbours(w)) {
      const std::uint32_t ln = fp.localIndex(n);
      if (ln != Footprint::kNotInD && !fp.inC[ln] && s.at(n).x < 0.0) {
        ++expected;
        break;
      }
    }
  }
  const auto shade = ofKind(light, Kind::KeepShade);
  EXPECT_GT(expected, 4u);
  EXPECT_EQ(shade.size(), expected);
  for (const ConstraintPoint& p : shade) {
    EXPECT_NEAR(p.position.x, 0.0, 1e-12);
    EXPECT_EQ(p.value, 0.0);
    const double d = distanceToPolyline(p.position, line);
    EXPECT_GT(d, radius);
    EXPECT_LE(d, radius + band);
  }
  EXPECT_GT(closestPair(light), kConstraintMergeTolerance * radius);
}

TEST(Constraints, bandZeroGivesNoDuplicateKeepPoints) {
  const Surface s(grid(60, 60, 0.05, 30, 30));
  const std::vector<glm::dvec3> line{{0.0123, 0.0071, 0.0}, {0.2, 0.1, 0.0}};
  const double radius = 0.4;
  const Footprint fp =
      computeFootprint(s.topology, s.positions(), line, s.seeds(line), radius, radius);
  const std::vector<float> term = fieldOf(s, [](glm::dvec3 p) { return 0.5 + 0.3 * p.x; });
  const std::vector<float> offset = fieldOf(s, [](glm::dvec3 p) { return 0.001 * p.y; });
  const auto points = extractConstraints(fp, s.topology, s.positions(), view(term), view(offset),
                                         0.5, BoundaryBrush::Light);
  const auto boundary = ofKind(points, Kind::Boundary), outer = ofKind(points, Kind::KeepOuter);
  EXPECT_TRUE(ofKind(points, Kind::KeepShade).empty());  // D − C is empty
  // each crossing of ∂C = ∂D gives one point (a constraint where it is dark,
  // a keep point where it is already lit); crossings closer than the merge
  // tolerance (a vertex 2e-8 outside ∂C here) are one point
  const double tol = kConstraintMergeTolerance * radius;
  EXPECT_LE(boundary.size() + outer.size(), crossingEdges(s, line, radius));
  for (const glm::uvec2& e : s.topology.edges) {
    const double da = distanceToPolyline(s.at(e.x), line);
    const double db = distanceToPolyline(s.at(e.y), line);
    if ((da <= radius) == (db <= radius)) continue;
    const glm::dvec3 x = s.at(e.x) + (radius - da) / (db - da) * (s.at(e.y) - s.at(e.x));
    std::size_t near = 0;
    for (const ConstraintPoint& p : points) near += glm::distance(p.position, x) <= tol ? 1u : 0u;
    EXPECT_EQ(near, 1u) << "edge " << e.x << "-" << e.y;
  }
  EXPECT_GT(boundary.size(), 10u);
  EXPECT_GT(outer.size(), 10u);
  for (const ConstraintPoint& p : outer) {
    EXPECT_GT(p.position.x, -0.01);
    EXPECT_NEAR(distanceToPolyline(p.position, line), radius, 0.01);
  }
  EXPECT_GT(closestPair(points), kConstraintMergeTolerance * radius);
}

TEST(Constraints, outputIsDeterministicAndSortedByEdge) {
  const Surface s(uvSphere(24, 48));
  const std::vector<glm::dvec3> line{glm::normalize(glm::dvec3(0.2, 0.3, 0.9)),
                                     glm::normalize(glm::dvec3(-0.3, 0.1, 0.9))};
  std::vector<std::uint32_t> seeds = s.seeds(line);
  const std::vector<float> term = fieldOf(s, [](glm::dvec3 p) { return p.x; });
  const std::vector<float> offset = fieldOf(s, [](glm::dvec3 p) { return 0.1 * p.y; });
  const auto run = [&] {
    const Footprint fp = computeFootprint(s.topology, s.positions(), line, seeds, 0.25, 0.45);
    return extractConstraints(fp, s.topology, s.positions(), view(term), view(offset), 0.1,
                              BoundaryBrush::Dark);
  };
  const auto a = run();
  std::reverse(seeds.begin(), seeds.end());
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_FALSE(ofKind(a, Kind::Boundary).empty());
  EXPECT_FALSE(ofKind(a, Kind::KeepOuter).empty());
  EXPECT_FALSE(ofKind(a, Kind::KeepShade).empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << "point " << i;
    EXPECT_EQ(a[i].value, b[i].value) << "point " << i;
    EXPECT_EQ(a[i].kind, b[i].kind) << "point " << i;
  }
}

TEST(Constraints, mergeAveragesEqualKindsAndPriorityWins) {
  const double tol = 1e-6;
  const std::vector<ConstraintPoint> in{
      {{-1e-10, 0.0, 0.0}, 1.0, Kind::Boundary},  // straddles a cell boundary with the next
      {{1e-9, 0.0, 0.0}, 2.0, Kind::Boundary},
      {{0.0, 1e-9, 0.0}, 5.0, Kind::KeepOuter},  // loses to the boundary points
      {{1.0, 0.0, 0.0}, 3.0, Kind::KeepShade},
      {{1.0, 0.0, 1e-8}, 4.0, Kind::KeepOuter},  // beats KeepShade
      {{2.0, 0.0, 0.0}, 8.0, Kind::Boundary},
      {{2.0, 0.0, 0.0}, 7.0, Kind::Refine},      // beats Boundary
      {{2.001, 0.0, 0.0}, 9.0, Kind::Boundary},  // far enough to stay
  };
  const auto out = mergeConstraints(in, tol);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].kind, Kind::Boundary);
  EXPECT_DOUBLE_EQ(out[0].value, 1.5);
  EXPECT_NEAR(out[0].position.x, 0.45e-9, 1e-18);
  EXPECT_EQ(out[0].position.y, 0.0);
  EXPECT_EQ(out[1].kind, Kind::KeepOuter);
  EXPECT_EQ(out[1].value, 4.0);
  EXPECT_EQ(out[1].position, glm::dvec3(1.0, 0.0, 1e-8));
  EXPECT_EQ(out[2].kind, Kind::Refine);
  EXPECT_EQ(out[2].value, 7.0);
  EXPECT_EQ(out[3].kind, Kind::Boundary);
  EXPECT_EQ(out[3].value, 9.0);
  EXPECT_TRUE(mergeConstraints({}, tol).empty());
}

// --- refinement and metrics: a 5×5 grid of unit cells --------------------
//
// Point stroke at the centre (0, 0), radius 1, reach 1.5: C is the centre and
// its four axial neighbours (d = 1, inclusive), D − C the four diagonal
// neighbours (d = √2). All nine are interior vertices of area 1.
struct HandCase {
  Surface s{grid(4, 4, 1.0, 2, 2)};
  std::vector<glm::dvec3> line{{0.0, 0.0, 0.0}};
  Footprint fp = computeFootprint(s.topology, s.positions(), line, s.seeds(line), 1.0, 1.5);
  std::uint32_t welded(int x, int y) const {
    return s.topology.weldOf[static_cast<std::uint32_t>((y + 2) * 5 + x + 2)];
  }
  // newOffset per local index from a function of the grid coordinates.
  std::vector<double> perLocal(const std::function<double(int, int)>& f) const {
    std::vector<double> out;
    for (const std::uint32_t w : fp.vertices) {
      out.push_back(f(static_cast<int>(s.at(w).x), static_cast<int>(s.at(w).y)));
    }
    return out;
  }
  std::vector<float> perVertex(const std::function<double(int, int)>& f) const {
    return fieldOf(s,
                   [&](glm::dvec3 p) { return f(static_cast<int>(p.x), static_cast<int>(p.y)); });
  }
};

TEST(Refinement, handCheckedLightBrush) {
  const HandCase h;
  ASSERT_EQ(h.fp.size(), 9u);
  ASSERT_EQ(h.fp.cCount, 5u);
  const std::vector<float> term = h.perVertex([](int, int) { return 0.3; });
  const auto oldOf = [](int x, int y) { return x == -1 && y != 0 ? 0.3 : 0.0; };
  const auto newOf = [](int x, int y) {
    if (x == 0 && y == 0) return 0.3;    // C, lit: fine
    if (y == 0) return 0.25;             // C, lit: fine
    if (x == 0) return 0.1;              // C, still dark: wrong
    if (x == 1 && y == 1) return 0.25;   // D − C, was dark, now lit
    if (x == -1 && y == -1) return 0.1;  // D − C, was lit (old 0.3), now dark
    return x == -1 ? 0.3 : 0.0;          // D − C, unchanged
  };
  const std::vector<float> oldOffset = h.perVertex(oldOf);
  const std::vector<double> newLocal = h.perLocal(newOf);
  const auto points = refinementPoints(h.fp, h.s.topology, h.s.positions(), view(term),
                                       view(oldOffset), newLocal, 0.5, BoundaryBrush::Light);
  const double t = static_cast<double>(0.3f);
  ASSERT_EQ(points.size(), 4u);
  const std::vector<std::pair<glm::dvec3, double>> expected{
      {{-1, -1, 0}, 0.5 - t + kRefineMargin},  // restore lit
      {{0, -1, 0}, 0.5 - t + kRefineMargin},   // light it
      {{0, 1, 0}, 0.5 - t + kRefineMargin},
      {{1, 1, 0}, 0.5 - t - kRefineMargin}};  // restore dark
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].position, expected[i].first) << "point " << i;
    EXPECT_DOUBLE_EQ(points[i].value, expected[i].second) << "point " << i;
    EXPECT_EQ(points[i].kind, Kind::Refine);
  }
  const std::vector<float> newVertex = h.perVertex(newOf);
  const auto viaField =
      refinementPoints(h.fp, h.s.topology, h.s.positions(), view(term), view(oldOffset),
                       view(newVertex), 0.5, BoundaryBrush::Light);
  ASSERT_EQ(viaField.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_EQ(viaField[i].position, points[i].position);

  const RegionMetrics m = regionMetrics(h.fp, h.s.topology, view(term), view(oldOffset), newLocal,
                                        0.5, BoundaryBrush::Light);
  EXPECT_EQ(m.wrongInC, 2u);
  EXPECT_EQ(m.changedOutsideC, 2u);
  EXPECT_DOUBLE_EQ(m.fracCOk, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.regionError, 4.0 / 5.0);
  const RegionMetrics mf = regionMetrics(h.fp, h.s.topology, view(term), view(oldOffset),
                                         view(newVertex), 0.5, BoundaryBrush::Light);
  EXPECT_EQ(mf.wrongInC, m.wrongInC);
  EXPECT_EQ(mf.changedOutsideC, m.changedOutsideC);
  EXPECT_DOUBLE_EQ(mf.fracCOk, m.fracCOk);
}

TEST(Refinement, handCheckedDarkBrush) {
  const HandCase h;
  const std::vector<float> term = h.perVertex([](int, int) { return 0.7; });
  const FloatField zero{};
  const auto newOf = [](int x, int y) {
    if (x == -1 && y == 0) return -0.1;    // C, still lit: wrong
    if (x == -1 && y == -1) return -0.25;  // D − C, was lit, now dark
    return std::abs(x) + std::abs(y) <= 1 ? -0.25 : 0.0;
  };
  const std::vector<double> newLocal = h.perLocal(newOf);
  const auto points = refinementPoints(h.fp, h.s.topology, h.s.positions(), view(term), zero,
                                       newLocal, 0.5, BoundaryBrush::Dark, 0.05);
  const double t = static_cast<double>(0.7f);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].position, glm::dvec3(-1, -1, 0));
  EXPECT_DOUBLE_EQ(points[0].value, 0.5 - t + 0.05);  // restore lit
  EXPECT_EQ(points[1].position, glm::dvec3(-1, 0, 0));
  EXPECT_DOUBLE_EQ(points[1].value, 0.5 - t - 0.05);  // darken
  const RegionMetrics m =
      regionMetrics(h.fp, h.s.topology, view(term), zero, newLocal, 0.5, BoundaryBrush::Dark);
  EXPECT_EQ(m.wrongInC, 1u);
  EXPECT_EQ(m.changedOutsideC, 1u);
  EXPECT_DOUBLE_EQ(m.fracCOk, 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.regionError, 2.0 / 5.0);
  // a perfect edit
  const RegionMetrics ok = regionMetrics(
      h.fp, h.s.topology, view(term), zero,
      h.perLocal([](int x, int y) { return std::abs(x) + std::abs(y) <= 1 ? -0.3 : 0.0; }), 0.5,
      BoundaryBrush::Dark);
  EXPECT_EQ(ok.fracCOk, 1.0);
  EXPECT_EQ(ok.regionError, 0.0);
}

}  // namespace
}  // namespace locshade::edit
