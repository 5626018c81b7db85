// Tests of engine/edit/refine (the local correction on top of a stroke's
// first fit): the invariants its header promises, on a grid with a stroke
// whose first fit leaves vertices wrong on both sides of ∂C, for both
// brushes, with no first fit at all (the correction does the whole stroke)
// and with a keep point next to a wrong vertex.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "edit/constraints.h"
#include "edit/fields.h"
#include "edit/footprint.h"
#include "edit/rbf.h"
#include "edit/refine.h"
#include "mesh/topology.h"
#include "testing/meshes.h"

namespace locshade::edit {
namespace {

using Kind = ConstraintPoint::Kind;
constexpr double kThreshold = 0.5;

// A (n + 1)² grid of spacing h centred on the origin in z = 0, with a
// shading term that crosses the threshold inside the stroke's band (so D − C
// holds lit and dark vertices and KeepShade points) and an old offset.
struct Scene {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;
  std::vector<float> term, oldOffset;
  mesh::Topology topology;

  Scene(int n, double h) {
    testing::TestMesh plane = testing::grid(n, n, h, n / 2, n / 2);
    positions = std::move(plane.positions);
    indices = std::move(plane.indices);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double x = (i - n / 2) * h, y = (j - n / 2) * h;  // vertex j·(n + 1) + i
        term.push_back(
            static_cast<float>(0.42 + 0.1 * std::sin(12.0 * y) + 0.05 * std::sin(9.0 * x)));
        oldOffset.push_back(static_cast<float>(0.03 * std::cos(7.0 * x + 3.0 * y)));
      }
    topology = mesh::buildTopology(positions, indices);
  }
  PositionField pos() const { return {&positions[0].x, 3, false, glm::dmat4(1.0)}; }
  FloatField termField() const { return {term.data(), 1, 0}; }
  FloatField old() const { return {oldOffset.data(), 1, 0}; }
  glm::dvec3 at(std::uint32_t welded) const {
    return glm::dvec3(positions[topology.representative[welded]]);
  }
};

// A vertical stroke through the middle: radius 0.12, band 0.12.
Footprint strokeFootprint(const Scene& s) {
  const std::vector<glm::dvec3> line{{0.0, -0.3, 0.0}, {0.0, 0.3, 0.0}};
  std::vector<std::uint32_t> seeds;
  for (std::uint32_t w = 0; w < s.topology.weldedCount(); ++w)
    if (glm::length(s.at(w) - line[0]) < 0.02) seeds.push_back(w);
  return computeFootprint(s.topology, s.pos(), line, seeds, 0.12, 0.24);
}

// The first fit at D (the stroke's RBF, stored as fp32), plus `noise` of
// amplitude `amplitude` so that it leaves vertices wrong on both sides.
std::vector<double> firstFit(const Scene& s, const Footprint& fp,
                             const std::vector<ConstraintPoint>& points, double amplitude) {
  std::vector<glm::dvec3> xs;
  std::vector<double> ys;
  for (const ConstraintPoint& p : points) xs.push_back(p.position), ys.push_back(p.value);
  const RbfFit fit = solveRbfGreedy(xs, ys, 1e-3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-amplitude, amplitude);
  std::vector<double> f0(fp.size());
  for (std::size_t i = 0; i < fp.size(); ++i)
    f0[i] = static_cast<float>(evaluateRbf(fit, s.at(fp.vertices[i])) + noise(rng));
  return f0;
}

bool wantLit(const Scene& s, const Footprint& fp, std::size_t i, BoundaryBrush brush) {
  const std::uint32_t v = s.topology.representative[fp.vertices[i]];
  if (fp.inC[i]) return brush == BoundaryBrush::Light;
  return s.term[v] + s.oldOffset[v] >= kThreshold;
}

// Every invariant of the header's list, with index and values on failure.
void expectInvariants(const Scene& s, const Footprint& fp, const std::vector<ConstraintPoint>& cps,
                      const std::vector<double>& f0, const LocalCorrection& c,
                      BoundaryBrush brush) {
  ASSERT_EQ(c.values.size(), c.targets.size());
  ASSERT_EQ(c.siteVertices.size(), c.vertexSites);
  ASSERT_EQ(c.centres.size(), c.vertexSites + c.pins);
  EXPECT_EQ(c.wrongAfter, 0u);
  EXPECT_TRUE(std::is_sorted(c.targets.begin(), c.targets.end()));
  EXPECT_EQ(std::adjacent_find(c.targets.begin(), c.targets.end()), c.targets.end());
  std::vector<double> g(fp.size(), 0.0);
  for (std::size_t k = 0; k < c.targets.size(); ++k) {
    const std::uint32_t i = c.targets[k];
    ASSERT_LT(i, fp.size()) << "target " << k << " outside D";
    // the recorded value is the fp64 twin's, bit for bit
    ASSERT_EQ(c.values[k], evaluateCorrection(c, s.at(fp.vertices[i]))) << "target " << k;
    g[i] = c.values[k];
  }
  for (std::size_t i = 0; i < fp.size(); ++i) {
    const double term = s.term[s.topology.representative[fp.vertices[i]]];
    const double slack = term + f0[i] + g[i] - kThreshold;
    // every vertex of D ends in its intended state
    ASSERT_EQ(slack >= 0.0, wantLit(s, fp, i, brush))
        << "vertex " << i << ": slack " << slack << ", f0 " << f0[i] << ", g " << g[i];
    // and a vertex that is no target keeps f₀ exactly
    if (!std::binary_search(c.targets.begin(), c.targets.end(), static_cast<std::uint32_t>(i))) {
      ASSERT_EQ(evaluateCorrection(c, s.at(fp.vertices[i])), 0.0) << "vertex " << i;
    }
  }
  for (const std::uint32_t i : c.siteVertices) {
    const double term = s.term[s.topology.representative[fp.vertices[i]]];
    const double slack = term + f0[i] + g[i] - kThreshold;
    const double side = wantLit(s, fp, i, brush) ? 1.0 : -1.0;
    // every vertex site ends `margin` past the threshold on its side
    EXPECT_NEAR(side * slack, kRefineMargin, 1e-9) << "site vertex " << i;
  }
  for (std::size_t j = c.vertexSites; j < c.centres.size(); ++j)
    EXPECT_NEAR(evaluateCorrection(c, c.centres[j]), 0.0, 1e-9) << "pin " << j;
  // a keep point within ρ of a vertex site and not within kPinGap·ρ of any
  // is one of the pins: the keep constraint holds there
  for (const ConstraintPoint& p : cps) {
    if (p.kind != Kind::KeepOuter && p.kind != Kind::KeepShade) continue;
    double nearest = INFINITY;
    for (const std::uint32_t i : c.siteVertices)
      nearest = std::min(nearest, glm::length(p.position - s.at(fp.vertices[i])));
    double nearestPin = INFINITY;
    for (std::size_t j = c.vertexSites; j < c.centres.size(); ++j)
      nearestPin = std::min(nearestPin, glm::length(p.position - c.centres[j]));
    // (one merged into a pin a hair away is as good as pinned)
    const double tolerance = nearestPin > 0.0 && nearestPin < 1e-3 * c.support ? 1e-6 : 1e-9;
    if (nearest < c.support && nearest >= kPinGap * c.support) {
      EXPECT_NEAR(evaluateCorrection(c, p.position), 0.0, tolerance)
          << "keep point " << (&p - cps.data()) << " near a site";
    }
  }
}

struct Case {
  Scene scene{100, 0.01};
  Footprint fp;
  std::vector<ConstraintPoint> points;
  explicit Case(BoundaryBrush brush) : fp(strokeFootprint(scene)) {
    points = extractConstraints(fp, scene.topology, scene.pos(), scene.termField(), scene.old(),
                                kThreshold, brush);
  }
  LocalCorrection correct(const std::vector<double>& f0, BoundaryBrush brush) const {
    return fitLocalCorrection(fp, scene.topology, scene.pos(), scene.termField(), scene.old(), f0,
                              points, kThreshold, brush);
  }
};

TEST(LocalRefine, firstFitWithErrorsEndsRightLightBrush) {
  const Case k(BoundaryBrush::Light);
  ASSERT_GT(k.fp.cCount, 100u);
  const std::vector<double> f0 = firstFit(k.scene, k.fp, k.points, 0.03);
  const LocalCorrection c = k.correct(f0, BoundaryBrush::Light);
  EXPECT_GT(c.wrongBefore, 10u);
  EXPECT_GT(c.pins, 0u);
  expectInvariants(k.scene, k.fp, k.points, f0, c, BoundaryBrush::Light);
  // local: far fewer vertices change than D holds
  EXPECT_LT(c.targets.size(), k.fp.size() / 2);
}

TEST(LocalRefine, firstFitWithErrorsEndsRightDarkBrush) {
  const Case k(BoundaryBrush::Dark);
  const std::vector<double> f0 = firstFit(k.scene, k.fp, k.points, 0.03);
  const LocalCorrection c = k.correct(f0, BoundaryBrush::Dark);
  EXPECT_GT(c.wrongBefore, 10u);
  expectInvariants(k.scene, k.fp, k.points, f0, c, BoundaryBrush::Dark);
}

TEST(LocalRefine, noFirstFitCorrectsTheWholeStroke) {
  // f₀ = o_k: nothing painted yet, so every vertex of C in the wrong state
  // is a site (a large, dense correction)
  const Case k(BoundaryBrush::Light);
  std::vector<double> f0(k.fp.size());
  for (std::size_t i = 0; i < k.fp.size(); ++i)
    f0[i] = k.scene.oldOffset[k.scene.topology.representative[k.fp.vertices[i]]];
  const LocalCorrection c = k.correct(f0, BoundaryBrush::Light);
  EXPECT_GT(c.wrongBefore, 500u);
  expectInvariants(k.scene, k.fp, k.points, f0, c, BoundaryBrush::Light);
}

TEST(LocalRefine, nothingWrongGivesNoCorrection) {
  const Case k(BoundaryBrush::Light);
  std::vector<double> f0(k.fp.size());
  for (std::size_t i = 0; i < k.fp.size(); ++i) {
    const std::uint32_t v = k.scene.topology.representative[k.fp.vertices[i]];
    // C lit by a wide margin, D − C as before
    f0[i] = k.fp.inC[i] ? 1.0 : k.scene.oldOffset[v];
  }
  const LocalCorrection c = k.correct(f0, BoundaryBrush::Light);
  EXPECT_EQ(c.wrongBefore, 0u);
  EXPECT_TRUE(c.centres.empty());
  EXPECT_TRUE(c.targets.empty());
  EXPECT_EQ(evaluateCorrection(c, glm::dvec3(0.0)), 0.0);
}

TEST(LocalRefine, isDeterministic) {
  const Case k(BoundaryBrush::Light);
  const std::vector<double> f0 = firstFit(k.scene, k.fp, k.points, 0.03);
  const LocalCorrection a = k.correct(f0, BoundaryBrush::Light);
  const LocalCorrection b = k.correct(f0, BoundaryBrush::Light);
  ASSERT_EQ(a.centres.size(), b.centres.size());
  for (std::size_t j = 0; j < a.centres.size(); ++j) {
    EXPECT_EQ(a.centres[j], b.centres[j]) << "centre " << j;
    EXPECT_EQ(a.weights[j], b.weights[j]) << "centre " << j;
  }
  EXPECT_EQ(a.targets, b.targets);
  EXPECT_EQ(a.values, b.values);
}

TEST(LocalRefine, keepPointNextToAWrongVertexIsRelaxed) {
  const Case k(BoundaryBrush::Light);
  const std::vector<double> f0 = firstFit(k.scene, k.fp, k.points, 0.03);
  const LocalCorrection plain = k.correct(f0, BoundaryBrush::Light);
  ASSERT_GT(plain.vertexSites, 0u);
  // a keep point a hair from the first vertex site: pinning both would make
  // a steep dipole, so the vertex wins and the solve stays well posed
  std::vector<ConstraintPoint> points = k.points;
  const glm::dvec3 x = k.scene.at(k.fp.vertices[plain.siteVertices[0]]);
  points.push_back({x + glm::dvec3(1e-6, 0.0, 0.0), 0.0, Kind::KeepShade});
  const LocalCorrection c =
      fitLocalCorrection(k.fp, k.scene.topology, k.scene.pos(), k.scene.termField(), k.scene.old(),
                         f0, points, kThreshold, BoundaryBrush::Light);
  EXPECT_GT(c.relaxedPins, plain.relaxedPins);
  expectInvariants(k.scene, k.fp, points, f0, c, BoundaryBrush::Light);
}

TEST(LocalRefine, refinedOffsetsWriteEveryCopyOfEachTarget) {
  const Case k(BoundaryBrush::Light);
  const std::vector<double> f0 = firstFit(k.scene, k.fp, k.points, 0.03);
  const LocalCorrection c = k.correct(f0, BoundaryBrush::Light);
  const RefinedOffsets w = refinedOffsets(k.fp, k.scene.topology, f0, c);
  ASSERT_EQ(w.copies.size(), w.values.size());
  std::size_t n = 0;
  for (std::size_t t = 0; t < c.targets.size(); ++t) {
    const std::uint32_t i = c.targets[t];
    for (const std::uint32_t copy : k.scene.topology.copiesOf(k.fp.vertices[i])) {
      ASSERT_LT(n, w.copies.size());
      EXPECT_EQ(w.copies[n], copy) << "entry " << n;
      EXPECT_EQ(w.values[n], static_cast<float>(f0[i] + c.values[t])) << "entry " << n;
      ++n;
    }
  }
  EXPECT_EQ(n, w.copies.size());
  // as stored (fp32), every target still ends in its intended state
  for (std::size_t t = 0, e = 0; t < c.targets.size(); ++t) {
    const std::uint32_t i = c.targets[t];
    const double term = k.scene.term[k.scene.topology.representative[k.fp.vertices[i]]];
    EXPECT_EQ(term + double(w.values[e]) >= kThreshold,
              wantLit(k.scene, k.fp, i, BoundaryBrush::Light))
        << "target " << t;
    e += k.scene.topology.copiesOf(k.fp.vertices[i]).size();
  }
}

TEST(LocalRefine, wendlandIsCompactAndDecreasing) {
  EXPECT_EQ(wendland(0.0), 1.0);
  EXPECT_EQ(wendland(1.0), 0.0);
  EXPECT_EQ(wendland(3.0), 0.0);
  for (double s = 0.0; s < 1.0; s += 0.01) EXPECT_GT(wendland(s), wendland(s + 0.01)) << s;
  // C²: value and slope vanish at the support's edge
  EXPECT_LT(wendland(0.999) / 1e-6, 1.0);
}

}  // namespace
}  // namespace locshade::edit
