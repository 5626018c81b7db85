// Tests of engine/edit/constraint_correction (the fine half of a two-scale
// fit): a coarse greedy RBF of rough values along curves, corrected so that
// the sum interpolates every point; the correction's evaluation at many
// points against its fp64 loop; its support; merged points; and the median
// edge length it is scaled by.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "edit/constraint_correction.h"
#include "edit/footprint.h"
#include "edit/rbf.h"
#include "mesh/topology.h"
#include "testing/meshes.h"

namespace locshade::edit {
namespace {

// Three parallel curves on a wavy sheet, points about `spacing` apart, with
// values that vary at the scale of the spacing (as the term does along a
// scanned face's boundary): rough for a global RBF at few centres.
struct Curves {
  std::vector<glm::dvec3> x;
  std::vector<double> y;
  Curves(double spacing, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-0.02, 0.02);
    for (int c = 0; c < 3; ++c)
      for (double t = 0.0; t <= 1.0; t += spacing) {
        const double u = 0.3 * c;
        x.emplace_back(t, u, 0.05 * std::sin(6.0 * t + u));
        y.push_back(0.2 * std::cos(3.0 * t) + 0.1 * u + noise(rng));
      }
  }
};

std::vector<double> residualsOf(const RbfFit& fit, const Curves& c) {
  std::vector<double> r = evaluateRbf(fit, c.x);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = c.y[i] - r[i];
  return r;
}

TEST(ConstraintCorrection, CoarseFitPlusCorrectionInterpolatesEveryPoint) {
  const Curves c(0.01, 3);
  const RbfFit coarse = solveRbfGreedy(c.x, c.y, 1e-2);
  const std::vector<double> r = residualsOf(coarse, c);
  double coarseMax = 0.0;
  for (double v : r) coarseMax = std::max(coarseMax, std::abs(v));
  ASSERT_GT(coarseMax, 1e-3);  // the coarse fit alone misses some points
  ASSERT_LT(coarse.centres.size(), c.x.size());
  const ConstraintCorrection g = fitConstraintCorrection(c.x, r, 0.03);
  EXPECT_EQ(g.centres.size(), c.x.size());
  EXPECT_EQ(g.merged, 0u);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const double total = evaluateRbf(coarse, c.x[i]) + evaluateCorrection(g, c.x[i]);
    EXPECT_NEAR(total, c.y[i], 1e-10) << "point " << i;
  }
  EXPECT_LT(g.residual, 1e-10);
  // the correction is the size of the residuals it absorbs, not a spike
  double gMax = 0.0;
  for (double t = 0.0; t <= 1.0; t += 0.001)
    gMax =
        std::max(gMax, std::abs(evaluateCorrection(g, {t, 0.3, 0.05 * std::sin(6.0 * t + 0.3)})));
  EXPECT_LT(gMax, 4.0 * coarseMax);
}

TEST(ConstraintCorrection, ValuesAtManyPointsAreTheLoopsBitForBit) {
  const Curves c(0.02, 5);
  const RbfFit coarse = solveRbfGreedy(c.x, c.y, 1e-2);
  const ConstraintCorrection g = fitConstraintCorrection(c.x, residualsOf(coarse, c), 0.05);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  std::vector<glm::dvec3> x;
  for (int i = 0; i < 4000; ++i) x.emplace_back(u(rng), u(rng), 0.1 * u(rng));
  const CorrectionValues at = correctionAt(g, x);
  ASSERT_FALSE(at.indices.empty());
  std::size_t k = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double expected = evaluateCorrection(g, x[i]);
    if (k < at.indices.size() && at.indices[k] == i) {
      EXPECT_EQ(at.values[k], expected) << "point " << i;
      ++k;
    } else {
      // left out: farther than the support from every centre
      EXPECT_EQ(expected, 0.0) << "point " << i;
      for (const glm::dvec3& centre : g.centres)
        EXPECT_GE(glm::length(x[i] - centre), g.support) << "point " << i;
    }
  }
  EXPECT_EQ(k, at.indices.size());
}

TEST(ConstraintCorrection, PointsCloserThanTheMergeDistanceShareACentre) {
  const std::vector<glm::dvec3> x{{0, 0, 0}, {1e-5, 0, 0}, {0.5, 0, 0}, {0.5, 2e-5, 0}};
  const std::vector<double> r{0.01, 0.0100001, -0.02, -0.02};
  const ConstraintCorrection g = fitConstraintCorrection(x, r, 0.1);  // merge at 1e-4
  EXPECT_EQ(g.centres.size(), 2u);
  EXPECT_EQ(g.merged, 2u);
  EXPECT_NEAR(evaluateCorrection(g, x[0]), 0.01, 1e-12);
  EXPECT_NEAR(evaluateCorrection(g, x[2]), -0.02, 1e-12);
  // the residual counts the merged points too: 1e-7 left at point 1
  EXPECT_GT(g.residual, 5e-8);
  EXPECT_LT(g.residual, 1e-6);
}

TEST(ConstraintCorrection, MedianEdgeLengthOfAGrid) {
  const testing::TestMesh plane = testing::grid(20, 20, 0.05, 10, 10);
  const mesh::Topology topo = mesh::buildTopology(plane.positions, plane.indices);
  const PositionField pos{&plane.positions[0].x, 3, false, glm::dmat4(1.0)};
  const std::vector<glm::dvec3> line{{0, 0, 0}};
  const std::vector<std::uint32_t> seeds{topo.weldOf[10 * 21 + 10]};
  const Footprint fp = computeFootprint(topo, pos, line, seeds, 0.3, 0.4);
  // the grid's edges are 0.05 along the axes and 0.05·√2 along the diagonals
  const double h = medianEdgeLength(fp, topo, pos, 1);
  EXPECT_TRUE(std::abs(h - 0.05) < 1e-6 || std::abs(h - 0.05 * std::sqrt(2.0)) < 1e-6) << h;
}

}  // namespace
}  // namespace locshade::edit
