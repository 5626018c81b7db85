// Tests of engine/mesh: welded topology and the BVH, checked against exact
// small cases and brute-force loops over every triangle.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "error.h"
#include "mesh/bvh.h"
#include "mesh/topology.h"
#include "scene/load.h"
#include "testing/assets.h"
#include "testing/meshes.h"

namespace locshade::mesh {
namespace {

using testing::TestMesh;
using testing::uvSphere;

// Unit cube with split normals: 4 vertices per face, 24 in all. Corner c is
// (c & 1, c >> 1 & 1, c >> 2 & 1); the +y face writes its zeros as -0.0.
constexpr int kCubeFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
TestMesh splitCube() {
  TestMesh m;
  for (int f = 0; f < 6; ++f) {
    const float zero = f == 3 ? -0.0f : 0.0f;
    for (int c : kCubeFaces[f]) {
      m.positions.emplace_back(c & 1 ? 1.0f : zero, c >> 1 & 1 ? 1.0f : zero,
                               c >> 2 & 1 ? 1.0f : zero);
    }
    const auto b = static_cast<std::uint32_t>(4 * f);
    m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
  return m;
}

glm::dvec3 corner(const TestMesh& m, std::size_t t, std::size_t k) {
  return glm::dvec3(m.positions[m.indices[3 * t + k]]);
}

double triangleArea(const TestMesh& m, std::size_t t) {
  const glm::dvec3 a = corner(m, t, 0), b = corner(m, t, 1), c = corner(m, t, 2);
  return 0.5 * glm::length(glm::cross(b - a, c - a));
}

// Checks the CSR invariants every topology must satisfy.
void expectConsistent(const Topology& t, const TestMesh& m) {
  ASSERT_EQ(t.weldOf.size(), m.positions.size());
  ASSERT_EQ(t.copyStart.size(), t.weldedCount() + 1);
  ASSERT_EQ(t.adjacencyStart.size(), t.weldedCount() + 1);
  ASSERT_EQ(t.area.size(), t.weldedCount());
  ASSERT_EQ(t.triangles.size(), m.indices.size());
  for (std::uint32_t w = 0; w < t.weldedCount(); ++w) {
    const auto copies = t.copiesOf(w);
    ASSERT_FALSE(copies.empty()) << "welded vertex " << w;
    EXPECT_EQ(copies[0], t.representative[w]) << "welded vertex " << w;
    EXPECT_TRUE(std::is_sorted(copies.begin(), copies.end())) << "welded vertex " << w;
    for (std::uint32_t v : copies) EXPECT_EQ(t.weldOf[v], w) << "vertex " << v;
    if (w > 0) {
      EXPECT_LT(t.representative[w - 1], t.representative[w]) << "welded vertex " << w;
    }
    const auto ns = t.neighbours(w);
    EXPECT_TRUE(std::adjacent_find(ns.begin(), ns.end(), std::greater_equal<>()) == ns.end())
        << "neighbours of " << w << " not strictly increasing";
    for (std::uint32_t n : ns) {
      EXPECT_NE(n, w);
      const glm::uvec2 e(std::min(n, w), std::max(n, w));
      EXPECT_TRUE(std::binary_search(
          t.edges.begin(), t.edges.end(), e,
          [](glm::uvec2 x, glm::uvec2 y) { return x.x != y.x ? x.x < y.x : x.y < y.y; }))
          << "edge " << e.x << "-" << e.y;
    }
  }
  EXPECT_EQ(t.copies.size(), m.positions.size());
  EXPECT_EQ(t.adjacency.size(), 2 * t.edges.size());
  for (std::size_t i = 0; i < t.edges.size(); ++i) {
    EXPECT_LT(t.edges[i].x, t.edges[i].y) << "edge " << i;
    if (i > 0) {
      const glm::uvec2 p = t.edges[i - 1], e = t.edges[i];
      EXPECT_TRUE(p.x < e.x || (p.x == e.x && p.y < e.y)) << "edges " << i - 1 << ", " << i;
    }
  }
  for (std::size_t i = 0; i < m.indices.size(); ++i) {
    EXPECT_EQ(t.triangles[i], t.weldOf[m.indices[i]]) << "index " << i;
  }
}

TEST(Topology, CubeWithSplitNormalsWeldsToEightVertices) {
  const TestMesh cube = splitCube();
  const Topology t = buildTopology(cube.positions, cube.indices);
  expectConsistent(t, cube);
  ASSERT_EQ(t.weldedCount(), 8u);
  // Numbered by first occurrence: corners 0, 4, 6, 2 (face 0), then 1, 3, 7, 5.
  const std::uint32_t cornerOfWeld[8] = {0, 4, 6, 2, 1, 3, 7, 5};
  for (std::uint32_t w = 0; w < 8; ++w) {
    std::vector<std::uint32_t> expected;
    for (std::uint32_t v = 0; v < 24; ++v) {
      if (kCubeFaces[v / 4][v % 4] == static_cast<int>(cornerOfWeld[w])) expected.push_back(v);
    }
    const auto copies = t.copiesOf(w);
    EXPECT_EQ(std::vector<std::uint32_t>(copies.begin(), copies.end()), expected)
        << "welded vertex " << w;
  }
  EXPECT_EQ(std::vector<std::uint32_t>(t.copiesOf(0).begin(), t.copiesOf(0).end()),
            (std::vector<std::uint32_t>{0, 8, 16}));
  // The +y face's -0.0 corners welded with the +0.0 ones (corner 2 is w 3).
  EXPECT_EQ(std::vector<std::uint32_t>(t.copiesOf(3).begin(), t.copiesOf(3).end()),
            (std::vector<std::uint32_t>{3, 12, 17}));

  // 12 box edges of length 1 and 6 face diagonals of length sqrt(2).
  ASSERT_EQ(t.edges.size(), 18u);
  int boxEdges = 0, diagonals = 0;
  for (const glm::uvec2& e : t.edges) {
    const float len =
        glm::length(cube.positions[t.representative[e.x]] - cube.positions[t.representative[e.y]]);
    if (len == 1.0f) ++boxEdges;
    if (std::abs(len - std::sqrt(2.0f)) < 1e-6f) ++diagonals;
  }
  EXPECT_EQ(boxEdges, 12);
  EXPECT_EQ(diagonals, 6);

  // Corners 0 and 7 carry every diagonal of their faces: 6 triangles, area 1;
  // the others lie in 4 triangles, area 4 * 0.5 / 3.
  double total = 0.0;
  for (std::uint32_t w = 0; w < 8; ++w) {
    const bool hub = cornerOfWeld[w] == 0 || cornerOfWeld[w] == 7;
    EXPECT_DOUBLE_EQ(t.area[w], hub ? 1.0 : 2.0 / 3.0) << "welded vertex " << w;
    EXPECT_EQ(t.neighbours(w).size(), hub ? 6u : 4u) << "welded vertex " << w;
    total += t.area[w];
  }
  EXPECT_DOUBLE_EQ(total, 6.0);
}

TEST(Topology, SeamStripClosesIntoARing) {
  // A band of 8 quads around a cylinder; column 8 repeats column 0.
  constexpr std::uint32_t n = 8;
  TestMesh m;
  for (std::uint32_t j = 0; j <= n; ++j) {
    const double phi = 2.0 * std::numbers::pi * (j % n) / n;
    for (float y : {0.0f, 1.0f}) {
      m.positions.emplace_back(std::cos(phi), y, std::sin(phi));
    }
  }
  for (std::uint32_t j = 0; j < n; ++j) {
    const std::uint32_t a = 2 * j;
    m.indices.insert(m.indices.end(), {a, a + 2, a + 3, a, a + 3, a + 1});
  }
  const Topology t = buildTopology(m.positions, m.indices);
  expectConsistent(t, m);
  ASSERT_EQ(t.weldedCount(), 2 * n);
  EXPECT_EQ(t.weldOf[2 * n], 0u);
  EXPECT_EQ(t.weldOf[2 * n + 1], 1u);
  EXPECT_EQ(std::vector<std::uint32_t>(t.copiesOf(0).begin(), t.copiesOf(0).end()),
            (std::vector<std::uint32_t>{0, 2 * n}));
  EXPECT_EQ(std::vector<std::uint32_t>(t.copiesOf(1).begin(), t.copiesOf(1).end()),
            (std::vector<std::uint32_t>{1, 2 * n + 1}));
  for (std::uint32_t w = 2; w < 2 * n; ++w) EXPECT_EQ(t.copiesOf(w).size(), 1u);
  // Bottom, top, vertical and diagonal edge per quad; the seam adds none.
  EXPECT_EQ(t.edges.size(), 4 * n);
  // The one-rings cross the seam.
  const auto n0 = t.neighbours(0), n1 = t.neighbours(1);
  EXPECT_EQ(std::vector<std::uint32_t>(n0.begin(), n0.end()),
            (std::vector<std::uint32_t>{1, 2, 3, 2 * n - 2}));
  EXPECT_EQ(std::vector<std::uint32_t>(n1.begin(), n1.end()),
            (std::vector<std::uint32_t>{0, 3, 2 * n - 2, 2 * n - 1}));
  double total = 0.0;
  for (double a : t.area) total += a;
  double expected = 0.0;
  for (std::size_t i = 0; i < m.triangleCount(); ++i) expected += triangleArea(m, i);
  EXPECT_NEAR(total, expected, 1e-12 * expected);
  EXPECT_NEAR(total, n * 2.0 * std::sin(std::numbers::pi / n), 1e-6);
}

TEST(Topology, DegenerateNonManifoldAndIsolated) {
  TestMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0},  {0, 1, 0}, {1, 0, 0}, {2, 0, 0},
                 {0, 0, 1}, {0, 0, -1}, {5, 5, 5}, {0, -1, 0}};
  m.indices = {
      0, 1, 2,  // ordinary
      0, 0, 2,  // repeated index
      1, 3, 2,  // 1 and 3 weld: degenerate in welded indices
      0, 1, 4,  // collinear: zero area, but three distinct corners
      0, 1, 5,  // with the next two and the first: edge 0-1 has 5 triangles
      0, 1, 6,  //
      0, 1, 8,  // vertex 7 is in no triangle
  };
  const Topology t = buildTopology(m.positions, m.indices);
  expectConsistent(t, m);
  ASSERT_EQ(t.weldedCount(), 8u);
  EXPECT_EQ(t.weldOf, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 4, 5, 6, 7}));
  EXPECT_EQ(std::vector<std::uint32_t>(t.triangles.begin() + 3, t.triangles.begin() + 9),
            (std::vector<std::uint32_t>{0, 0, 2, 1, 1, 2}));
  const std::vector<glm::uvec2> edges = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {0, 7},
                                         {1, 2}, {1, 3}, {1, 4}, {1, 5}, {1, 7}};
  EXPECT_EQ(t.edges, edges);
  const auto n1 = t.neighbours(1);
  EXPECT_EQ(std::vector<std::uint32_t>(n1.begin(), n1.end()),
            (std::vector<std::uint32_t>{0, 2, 3, 4, 5, 7}));
  // The isolated vertex: its own copy, no neighbours, no area.
  EXPECT_TRUE(t.neighbours(6).empty());
  EXPECT_EQ(t.copiesOf(6).size(), 1u);
  EXPECT_EQ(t.area[6], 0.0);
  // Area: four unit right triangles (0.5 each); the rest add nothing.
  const double expected[8] = {2.0 / 3.0, 2.0 / 3.0, 1.0 / 6.0, 0.0,
                              1.0 / 6.0, 1.0 / 6.0, 0.0,       1.0 / 6.0};
  for (std::uint32_t w = 0; w < 8; ++w) {
    EXPECT_DOUBLE_EQ(t.area[w], expected[w]) << "welded vertex " << w;
  }
}

TEST(Topology, NoTrianglesGivesIsolatedVertices) {
  TestMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}};
  const Topology t = buildTopology(m.positions, m.indices);
  expectConsistent(t, m);
  EXPECT_EQ(t.weldedCount(), 2u);
  EXPECT_TRUE(t.edges.empty());
  EXPECT_EQ(t.area, (std::vector<double>{0.0, 0.0}));
}

TEST(Topology, RejectsBadIndices) {
  const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::uint32_t> outOfRange = {0, 1, 3};
  const std::vector<std::uint32_t> partial = {0, 1, 2, 0};
  EXPECT_THROW(buildTopology(positions, outOfRange), locshade::Error);
  EXPECT_THROW(buildTopology(positions, partial), locshade::Error);
  EXPECT_THROW(Bvh(positions, outOfRange), locshade::Error);
  EXPECT_THROW(Bvh(positions, partial), locshade::Error);
}

TEST(Topology, SphereSeamsAndPolesWeld) {
  constexpr int rings = 12, segments = 24;
  const TestMesh m = uvSphere(rings, segments);
  const Topology t = buildTopology(m.positions, m.indices);
  expectConsistent(t, m);
  // Two poles plus the interior rows; the seam column welds away.
  const std::size_t v = static_cast<std::size_t>((rings - 1) * segments + 2);
  ASSERT_EQ(t.weldedCount(), v);
  EXPECT_EQ(t.copiesOf(0).size(), static_cast<std::size_t>(segments + 1));
  // Euler (closed, genus 0): E = V + F - 2 over the non-degenerate faces, so
  // the zero-area cap triangles added no edges.
  const std::size_t f = static_cast<std::size_t>(2 * segments * (rings - 1));
  EXPECT_EQ(t.edges.size(), v + f - 2);
  double total = 0.0, expected = 0.0;
  for (double a : t.area) total += a;
  for (std::size_t i = 0; i < m.triangleCount(); ++i) expected += triangleArea(m, i);
  EXPECT_NEAR(total, expected, 1e-12 * expected);
}

// The first primitive of the first mesh of a bundled asset.
TestMesh firstPrimitive(const std::filesystem::path& file) {
  const scene::Scene scene = scene::load(file);
  const scene::Primitive& p = scene.meshes.at(0).primitives.at(0);
  return {p.positions, p.indices};
}

TEST(Topology, SpotHasNoSeams) {
  // spot.glb's vertices are already merged: welding changes nothing.
  const TestMesh m = firstPrimitive(testing::asset("static/spot.glb"));
  ASSERT_EQ(m.positions.size(), 2930u);
  ASSERT_EQ(m.triangleCount(), 5856u);
  const Topology t = buildTopology(m.positions, m.indices);
  expectConsistent(t, m);
  EXPECT_EQ(t.weldedCount(), 2930u);
  for (std::uint32_t v = 0; v < 2930; ++v) ASSERT_EQ(t.weldOf[v], v);
  // Closed genus-0 surface: V - E + F = 2.
  EXPECT_EQ(t.edges.size(), 2930u + 5856u - 2u);
}

TEST(Topology, CesiumManUvSeamsWeld) {
  // Counts and the first seam (vertices 7 and 3069 share a position) were
  // found with an independent script over the file's accessors.
  const TestMesh m = firstPrimitive(testing::asset("CesiumMan/CesiumMan.gltf"));
  ASSERT_EQ(m.positions.size(), 3273u);
  ASSERT_EQ(m.triangleCount(), 4672u);
  const Topology t = buildTopology(m.positions, m.indices);
  expectConsistent(t, m);
  EXPECT_EQ(t.weldedCount(), 2338u);
  EXPECT_EQ(t.weldOf[7], 7u);
  EXPECT_EQ(t.weldOf[3069], 7u);
  EXPECT_EQ(std::vector<std::uint32_t>(t.copiesOf(7).begin(), t.copiesOf(7).end()),
            (std::vector<std::uint32_t>{7, 3069}));
  EXPECT_EQ(m.positions[7], m.positions[3069]);
  // Vertices 0-6 have no other copy, so 7 is the eighth welded vertex.
  for (std::uint32_t w = 0; w < 7; ++w) EXPECT_EQ(t.copiesOf(w).size(), 1u);
  double total = 0.0, expected = 0.0;
  for (double a : t.area) total += a;
  for (std::size_t i = 0; i < m.triangleCount(); ++i) expected += triangleArea(m, i);
  EXPECT_NEAR(total, expected, 1e-12 * expected);
}

TEST(Topology, LeePerrySmithUvSeamsWeld) {
  const TestMesh m = firstPrimitive(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  ASSERT_EQ(m.positions.size(), 9279u);
  const Topology t = buildTopology(m.positions, m.indices);
  expectConsistent(t, m);
  EXPECT_EQ(t.weldedCount(), 8844u);
  EXPECT_EQ(std::vector<std::uint32_t>(t.copiesOf(33).begin(), t.copiesOf(33).end()),
            (std::vector<std::uint32_t>{33, 196}));
}

// Brute-force references, written independently of the BVH's routines.
struct Reference {
  std::optional<std::uint32_t> triangle;
  double distance = 0.0;
};

Reference bruteRaycast(const TestMesh& m, glm::dvec3 o, glm::dvec3 d) {
  Reference best;
  best.distance = INFINITY;
  for (std::uint32_t t = 0; t < m.triangleCount(); ++t) {
    const glm::dvec3 a = corner(m, t, 0), b = corner(m, t, 1), c = corner(m, t, 2);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double denom = glm::dot(n, d);
    if (glm::length(n) == 0.0 || denom == 0.0) continue;
    const double s = glm::dot(n, a - o) / denom;
    if (!(s > 1e-12)) continue;
    const glm::dvec3 p = o + s * d;
    const bool inside = glm::dot(glm::cross(b - a, p - a), n) >= 0.0 &&
                        glm::dot(glm::cross(c - b, p - b), n) >= 0.0 &&
                        glm::dot(glm::cross(a - c, p - c), n) >= 0.0;
    if (inside && s < best.distance) best = {t, s};
  }
  return best;
}

double segmentDistance(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b) {
  const double s = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
  return glm::length(p - (a + s * (b - a)));
}

Reference bruteClosest(const TestMesh& m, glm::dvec3 p) {
  Reference best;
  best.distance = INFINITY;
  for (std::uint32_t t = 0; t < m.triangleCount(); ++t) {
    const glm::dvec3 a = corner(m, t, 0), b = corner(m, t, 1), c = corner(m, t, 2);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    if (glm::length(n) == 0.0) continue;
    const glm::dvec3 u = glm::normalize(n);
    const glm::dvec3 q = p - glm::dot(p - a, u) * u;  // projection onto the plane
    double d = 0.0;
    if (glm::dot(glm::cross(b - a, q - a), n) >= 0.0 &&
        glm::dot(glm::cross(c - b, q - b), n) >= 0.0 &&
        glm::dot(glm::cross(a - c, q - c), n) >= 0.0) {
      d = std::abs(glm::dot(p - a, u));
    } else {
      d = std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
    }
    if (d < best.distance) best = {t, d};
  }
  return best;
}

// The hit lies on its triangle at the reported weights and distance.
void expectOnTriangle(const TestMesh& m, const SurfacePoint& hit, double tolerance) {
  const glm::dvec3 w = hit.barycentric;
  EXPECT_NEAR(w.x + w.y + w.z, 1.0, 1e-12);
  EXPECT_GE(std::min({w.x, w.y, w.z}), -1e-12);
  const glm::dvec3 p = w.x * corner(m, hit.triangle, 0) + w.y * corner(m, hit.triangle, 1) +
                       w.z * corner(m, hit.triangle, 2);
  EXPECT_NEAR(glm::length(p - hit.position), 0.0, tolerance);
  EXPECT_GT(triangleArea(m, hit.triangle), 0.0) << "triangle " << hit.triangle;
}

glm::dvec3 randomIn(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  const double x = u(rng), y = u(rng), z = u(rng);
  return {x, y, z};
}

void expectMatchesBruteForce(const TestMesh& m, int queries, unsigned seed) {
  const Bvh bvh(m.positions, m.indices);
  ASSERT_GT(bvh.nodeCount(), 1u);
  // Queries are made around the unit sphere, then mapped onto the mesh's
  // bounding sphere.
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : m.positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = 0.5 * glm::length(hi - lo);
  const double tolerance = 1e-12 * std::max(1.0, radius);
  std::mt19937 rng(seed);
  int hits = 0, misses = 0;
  for (int q = 0; q < queries; ++q) {
    // Rays from a shell around the mesh at points near it (some miss), and
    // rays from inside it.
    const bool inside = q % 4 == 0;
    const glm::dvec3 o =
        inside ? randomIn(rng, -0.3, 0.3) : 3.0 * glm::normalize(randomIn(rng, -1, 1));
    const glm::dvec3 target = randomIn(rng, -1.2, 1.2);
    const glm::dvec3 origin = centre + radius * o;
    const glm::dvec3 d = radius * (target - (inside ? glm::dvec3(0.0) : o));
    const std::optional<SurfacePoint> hit = bvh.raycast(origin, d);
    const Reference ref = bruteRaycast(m, origin, d);
    ASSERT_EQ(hit.has_value(), ref.triangle.has_value()) << "ray " << q;
    if (!hit) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_TRUE(hit->triangle == *ref.triangle ||
                std::abs(hit->distance - ref.distance) <= tolerance)
        << "ray " << q << ": triangle " << hit->triangle << " at " << hit->distance
        << ", brute force " << *ref.triangle << " at " << ref.distance;
    EXPECT_NEAR(hit->distance, ref.distance, tolerance) << "ray " << q;
    EXPECT_NEAR(glm::length(origin + hit->distance * d - hit->position), 0.0, tolerance)
        << "ray " << q;
    expectOnTriangle(m, *hit, tolerance);
  }
  EXPECT_GT(hits, queries / 4);
  EXPECT_GT(misses, 0);
  for (int q = 0; q < queries; ++q) {
    const glm::dvec3 p = centre + radius * randomIn(rng, -2.0, 2.0);
    const std::optional<SurfacePoint> hit = bvh.closestPoint(p);
    const Reference ref = bruteClosest(m, p);
    ASSERT_TRUE(hit.has_value()) << "point " << q;
    EXPECT_TRUE(hit->triangle == *ref.triangle ||
                std::abs(hit->distance - ref.distance) <= tolerance)
        << "point " << q << ": triangle " << hit->triangle << " at " << hit->distance
        << ", brute force " << *ref.triangle << " at " << ref.distance;
    EXPECT_NEAR(hit->distance, ref.distance, tolerance) << "point " << q;
    EXPECT_NEAR(glm::length(p - hit->position), hit->distance, tolerance) << "point " << q;
    expectOnTriangle(m, *hit, tolerance);
  }
}

TEST(Bvh, SphereMatchesBruteForce) {
  expectMatchesBruteForce(uvSphere(32, 64), 1000, 7);
}

TEST(Bvh, SpotMatchesBruteForce) {
  expectMatchesBruteForce(firstPrimitive(testing::asset("static/spot.glb")), 500, 3);
}

TEST(Bvh, MissesAndRaysLeavingTheSurface) {
  const TestMesh m = uvSphere(16, 32);
  const Bvh bvh(m.positions, m.indices);
  EXPECT_FALSE(bvh.raycast({0, 5, 5}, {0, 0, -1}).has_value());  // passes above
  EXPECT_FALSE(bvh.raycast({0, 0, 5}, {0, 0, 1}).has_value());   // points away
  EXPECT_FALSE(bvh.raycast({0, 0, 5}, {0, 0, 0}).has_value());   // no direction
  // From the centre both faces count: the back faces are hit from inside.
  const auto inside = bvh.raycast({0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(inside.has_value());
  EXPECT_GT(inside->distance, 0.95);
  EXPECT_LE(inside->distance, 1.0);
  // A ray leaving a triangle's centroid along its outward normal hits nothing.
  const std::uint32_t t = 100;
  const glm::dvec3 a = corner(m, t, 0), b = corner(m, t, 1), c = corner(m, t, 2);
  glm::dvec3 n = glm::cross(b - a, c - a);
  if (glm::dot(n, a) < 0.0) n = -n;
  EXPECT_FALSE(bvh.raycast((a + b + c) / 3.0, n).has_value());
}

TEST(Bvh, DistanceIsInUnitsOfTheDirection) {
  const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  const Bvh bvh(positions, indices);
  const auto hit = bvh.raycast({0.25, 0.5, 1.0}, {0, 0, -2});
  ASSERT_TRUE(hit.has_value());
  EXPECT_DOUBLE_EQ(hit->distance, 0.5);
  EXPECT_DOUBLE_EQ(hit->barycentric.x, 0.25);
  EXPECT_DOUBLE_EQ(hit->barycentric.y, 0.25);
  EXPECT_DOUBLE_EQ(hit->barycentric.z, 0.5);
  const auto closest = bvh.closestPoint({2, 0, 0});
  ASSERT_TRUE(closest.has_value());
  EXPECT_EQ(closest->barycentric, glm::dvec3(0, 1, 0));
  EXPECT_EQ(closest->distance, 1.0);
}

TEST(Bvh, SkipsDegenerateTriangles) {
  TestMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0},  {0, 1, 0}, {1, 0, 0}, {2, 0, 0},
                 {0, 0, 1}, {0, 0, -1}, {5, 5, 5}, {0, -1, 0}};
  m.indices = {0, 1, 2, 0, 0, 2, 1, 3, 2, 0, 1, 4, 0, 1, 5, 0, 1, 6, 0, 1, 8};
  const Bvh bvh(m.positions, m.indices);
  const auto hit = bvh.raycast({0.25, 0.25, 1}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->triangle, 0u);
  // Nearest is the collinear triangle 3's corner (2, 0, 0), but it has no
  // area; the four triangles at (1, 0, 0) tie and the lowest index wins.
  const auto closest = bvh.closestPoint({3, 0, 0});
  ASSERT_TRUE(closest.has_value());
  EXPECT_EQ(closest->triangle, 0u);
  EXPECT_EQ(closest->distance, 2.0);
  EXPECT_EQ(closest->barycentric, glm::dvec3(0, 1, 0));

  // Only degenerate triangles: an empty hierarchy that finds nothing.
  const std::vector<std::uint32_t> flat = {0, 0, 2, 1, 3, 2, 0, 1, 4};
  const Bvh empty(m.positions, flat);
  EXPECT_EQ(empty.nodeCount(), 0u);
  EXPECT_FALSE(empty.raycast({0.25, 0.25, 1}, {0, 0, -1}).has_value());
  EXPECT_FALSE(empty.closestPoint({0, 0, 0}).has_value());
}

TEST(Bvh, TiesGoToTheLowestTriangle) {
  // The sphere twice over: every query ties between triangle t and t + T.
  TestMesh m = uvSphere(16, 32);
  const std::size_t count = m.triangleCount();
  const std::vector<std::uint32_t> once = m.indices;
  m.indices.insert(m.indices.end(), once.begin(), once.end());
  const Bvh bvh(m.positions, m.indices);
  std::mt19937 rng(11);
  for (int q = 0; q < 300; ++q) {
    const glm::dvec3 p = randomIn(rng, -2.0, 2.0);
    const auto closest = bvh.closestPoint(p);
    ASSERT_TRUE(closest.has_value());
    EXPECT_LT(closest->triangle, count) << "point " << q;
    const auto hit = bvh.raycast(3.0 * glm::normalize(p), -p);
    ASSERT_TRUE(hit.has_value());
    EXPECT_LT(hit->triangle, count) << "ray " << q;
  }
}

// Binning converted (centroid - lo) * bins / extent to an int in float: a
// denormal extent made the scale inf and the product NaN or inf (undefined
// to convert; in Release, INT_MIN indexed the bins), as did centroids of
// coordinates near the float range (3e38 + 3e38 overflows).
TEST(Bvh, BuildsOverDenormalExtentsAndCoordinatesNearTheFloatRange) {
  TestMesh tiny;
  const float d = std::numeric_limits<float>::denorm_min();
  for (int k = 0; k < 64; ++k) {
    const float x = static_cast<float>(k) * d;
    const auto first = static_cast<std::uint32_t>(tiny.positions.size());
    tiny.positions.insert(tiny.positions.end(), {{x, 0, 0}, {x, 1, 0}, {x, 0, 1}});
    tiny.indices.insert(tiny.indices.end(), {first, first + 1, first + 2});
  }
  const Bvh denormal(tiny.positions, tiny.indices);
  const auto hit = denormal.raycast({1, 0.2, 0.2}, {-1, 0, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->triangle, 0u);  // all 64 at distance 1 in double: the lowest index

  TestMesh far;
  constexpr float kFar = 3e38f;
  for (int k = 0; k < 64; ++k) {
    const float x = k % 2 ? kFar : static_cast<float>(k);
    const auto first = static_cast<std::uint32_t>(far.positions.size());
    far.positions.insert(far.positions.end(), {{x, 0, 0}, {x, 1, 0}, {x, 0, 1}});
    far.indices.insert(far.indices.end(), {first, first + 1, first + 2});
  }
  const Bvh wide(far.positions, far.indices);
  const auto near = wide.raycast({-1, 0.2, 0.2}, {1, 0, 0});
  ASSERT_TRUE(near.has_value());
  EXPECT_EQ(near->triangle, 0u);
}

// The sphere bent and stretched: every vertex moves, none coincide.
std::vector<glm::vec3> deformed(const std::vector<glm::vec3>& rest, double amount) {
  std::vector<glm::vec3> out;
  for (const glm::vec3& p : rest) {
    const double a = amount * p.y;  // twist about y, growing with height
    const glm::dvec3 q(std::cos(a) * p.x - std::sin(a) * p.z, 1.5 * p.y + 0.3 * p.x * p.x,
                       std::sin(a) * p.x + std::cos(a) * p.z);
    out.push_back(glm::vec3(q + glm::dvec3(2.0, -1.0, 0.5)));
  }
  return out;
}

void expectSameHit(const std::optional<SurfacePoint>& a, const std::optional<SurfacePoint>& b,
                   int q) {
  ASSERT_EQ(a.has_value(), b.has_value()) << "query " << q;
  if (!a) return;
  EXPECT_EQ(a->triangle, b->triangle) << "query " << q;
  EXPECT_EQ(a->barycentric, b->barycentric) << "query " << q;
  EXPECT_EQ(a->position, b->position) << "query " << q;
  EXPECT_EQ(a->distance, b->distance) << "query " << q;
}

TEST(Bvh, RefittedAnswersAsBuiltOnTheNewPositions) {
  const TestMesh m = uvSphere(24, 48);
  Bvh refitted(m.positions, m.indices);
  EXPECT_TRUE(refitted.fittedTo(m.positions));
  for (const double amount : {0.3, 2.5}) {  // a mild pose, and one far from the build's
    const std::vector<glm::vec3> moved = deformed(m.positions, amount);
    EXPECT_FALSE(refitted.fittedTo(moved));
    ASSERT_TRUE(refitted.refit(moved));
    EXPECT_TRUE(refitted.fittedTo(moved));
    const Bvh built(moved, m.indices);
    std::mt19937 rng(5);
    for (int q = 0; q < 500; ++q) {
      const glm::dvec3 p = glm::dvec3(2.0, -1.0, 0.5) + randomIn(rng, -2.5, 2.5);
      expectSameHit(refitted.closestPoint(p), built.closestPoint(p), q);
      const glm::dvec3 origin =
          glm::dvec3(2.0, -1.0, 0.5) + 4.0 * glm::normalize(randomIn(rng, -1, 1));
      const glm::dvec3 d = glm::dvec3(2.0, -1.0, 0.5) + randomIn(rng, -1.0, 1.0) - origin;
      expectSameHit(refitted.raycast(origin, d), built.raycast(origin, d), q);
    }
  }
}

TEST(Bvh, RefitRefusesAnotherSetOfTrianglesWithArea) {
  const TestMesh m = uvSphere(8, 16);
  Bvh bvh(m.positions, m.indices);
  const std::size_t nodes = bvh.nodeCount();
  std::vector<glm::vec3> collapsed = m.positions;
  // triangle 40 loses its area: a build would skip it
  collapsed[m.indices[3 * 40 + 1]] = collapsed[m.indices[3 * 40]];
  EXPECT_FALSE(bvh.refit(collapsed));
  std::vector<glm::vec3> fewer(m.positions.begin(), m.positions.end() - 1);
  EXPECT_FALSE(bvh.refit(fewer));
  // unchanged by the refusals
  EXPECT_TRUE(bvh.fittedTo(m.positions));
  EXPECT_EQ(bvh.nodeCount(), nodes);
}

}  // namespace
}  // namespace locshade::mesh
