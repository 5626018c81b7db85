#include "edit/rbf.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error.h"

namespace locshade::edit {
namespace {

std::vector<glm::dvec3> randomPoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<glm::dvec3> p(n);
  for (auto& x : p) x = glm::dvec3(u(rng), u(rng), u(rng));
  return p;
}

std::vector<double> randomValues(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

double smooth(glm::dvec3 x) {
  return std::sin(3.0 * x.x) * std::cos(2.0 * x.y) + 0.3 * x.z;
}

std::vector<double> smoothValues(const std::vector<glm::dvec3>& p) {
  std::vector<double> v;
  for (const auto& x : p) v.push_back(smooth(x));
  return v;
}

// Points on the unit sphere: a stand-in for boundary points on a surface.
std::vector<glm::dvec3> spherePoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<glm::dvec3> p(n);
  for (auto& x : p) x = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
  return p;
}

void expectFinite(const RbfFit& fit) {
  for (std::size_t i = 0; i < fit.weights.size(); ++i)
    ASSERT_TRUE(std::isfinite(fit.weights[i])) << "weight #" << i;
  for (int j = 0; j < 4; ++j) {
    ASSERT_TRUE(std::isfinite(fit.poly[j])) << "poly[" << j << "]";
    ASSERT_TRUE(std::isfinite(fit.polyCentred[j])) << "polyCentred[" << j << "]";
  }
  ASSERT_TRUE(std::isfinite(fit.residual));
  ASSERT_TRUE(std::isfinite(fit.conditionEstimate));
}

// Checks f(x_i) = y_i independently of fit.residual.
void expectInterpolates(const RbfFit& fit, const std::vector<glm::dvec3>& p,
                        const std::vector<double>& y, double tol) {
  EXPECT_LE(fit.residual, tol);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double f = evaluateRbf(fit, p[i]);
    ASSERT_NEAR(f, y[i], tol) << "point #" << i;
  }
}

// The side conditions Σ w_i = 0 and Σ w_i x_i = 0 (full rank-4 basis).
void expectSideConditions(const RbfFit& fit, double tol) {
  double s = 0.0;
  glm::dvec3 m(0.0);
  for (std::size_t i = 0; i < fit.weights.size(); ++i) {
    s += fit.weights[i];
    m += fit.weights[i] * (fit.centres[i] - fit.centre);
  }
  EXPECT_NEAR(s, 0.0, tol);
  EXPECT_NEAR(glm::length(m), 0.0, tol * fit.scale);
}

TEST(EditRbf, ReproducesLinearFunctionsExactly) {
  const auto p = randomPoints(50, 1);
  const glm::dvec4 lin(0.3, 1.2, -0.7, 2.0);
  std::vector<double> y;
  for (const auto& x : p) y.push_back(lin.x + lin.y * x.x + lin.z * x.y + lin.w * x.z);
  const RbfFit fit = solveRbf(p, y);
  expectFinite(fit);
  EXPECT_EQ(fit.polynomialRank, 4);
  EXPECT_EQ(fit.method, "null-space LLT");
  for (std::size_t i = 0; i < fit.weights.size(); ++i)
    EXPECT_NEAR(fit.weights[i] * fit.scale, 0.0, 1e-9) << "weight #" << i;
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(fit.poly[j], lin[j], 1e-9) << "poly[" << j << "]";
  for (const auto& q : randomPoints(100, 2)) {
    const double expected = lin.x + lin.y * q.x + lin.z * q.y + lin.w * q.z;
    EXPECT_NEAR(evaluateRbf(fit, 3.0 * q), lin.x + 3.0 * (expected - lin.x), 1e-9);
  }
}

TEST(EditRbf, ReproducesLinearFunctionsOnCoplanarPoints) {
  std::vector<glm::dvec3> p;
  for (const auto& x : randomPoints(40, 3)) p.emplace_back(x.x, x.y, 0.25);
  std::vector<double> y;
  for (const auto& x : p) y.push_back(1.0 - 2.0 * x.x + 0.5 * x.y);
  const RbfFit fit = solveRbf(p, y);
  EXPECT_EQ(fit.polynomialRank, 3);
  for (std::size_t i = 0; i < fit.weights.size(); ++i)
    EXPECT_NEAR(fit.weights[i] * fit.scale, 0.0, 1e-9) << "weight #" << i;
  EXPECT_NEAR(evaluateRbf(fit, {0.5, -0.25, 0.25}), 1.0 - 1.0 - 0.125, 1e-9);
  // nothing is extrapolated along the dropped normal
  EXPECT_NEAR(evaluateRbf(fit, {0.5, -0.25, 7.0}), 1.0 - 1.0 - 0.125, 1e-9);
}

class EditRbfRandom : public ::testing::TestWithParam<std::size_t> {};

TEST_P(EditRbfRandom, InterpolatesConstraints) {
  const std::size_t l = GetParam();
  const auto p = randomPoints(l, 10 + static_cast<unsigned>(l));
  const auto y = randomValues(l, 20 + static_cast<unsigned>(l));
  const RbfFit fit = solveRbf(p, y);
  expectFinite(fit);
  EXPECT_EQ(fit.polynomialRank, 4);
  EXPECT_EQ(fit.centres.size(), l);
  EXPECT_EQ(fit.mergedPoints, 0u);
  expectInterpolates(fit, p, y, 1e-8);
  expectSideConditions(fit, 1e-8);
  EXPECT_GE(fit.conditionEstimate, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Sizes, EditRbfRandom, ::testing::Values(10, 100, 1000));

TEST(EditRbf, WorldAndCentredPolynomialsAgree) {
  auto p = randomPoints(30, 4);
  for (auto& x : p) x += glm::dvec3(10.0, -4.0, 2.0);
  const RbfFit fit = solveRbf(p, randomValues(30, 5));
  for (const auto& q : randomPoints(20, 6)) {
    const glm::dvec3 x = q + glm::dvec3(10.0, -4.0, 2.0);
    const double world = fit.poly.x + fit.poly.y * x.x + fit.poly.z * x.y + fit.poly.w * x.z;
    const glm::dvec3 d = x - fit.centre;
    const double centred = fit.polyCentred.x + fit.polyCentred.y * d.x + fit.polyCentred.z * d.y +
                           fit.polyCentred.w * d.z;
    EXPECT_NEAR(world, centred, 1e-10);
  }
}

// What the GPU does: fp32 relative to the fit's centre, centres uploaded as
// centres[i] − centre computed in double. Within a few ε₃₂ · Σ|w_j| r_j of fp64.
TEST(EditRbf, CentredFp32EvaluationMatchesFp64) {
  auto p = randomPoints(300, 29);
  for (auto& x : p) x = 2.0 * x + glm::dvec3(1e4, -2e4, 5e3);
  const auto y = smoothValues(randomPoints(300, 29));
  const RbfFit fit = solveRbf(p, y);
  std::vector<glm::vec3> centres;
  for (const auto& c : fit.centres) centres.emplace_back(c - fit.centre);
  const glm::vec4 poly(fit.polyCentred);
  for (const auto& q : randomPoints(50, 30)) {
    const glm::dvec3 x = 2.0 * q + glm::dvec3(1e4, -2e4, 5e3);
    const glm::vec3 d(x - fit.centre);
    float f32 = poly.x + glm::dot(glm::vec3(poly.y, poly.z, poly.w), d);
    double bound = std::abs(poly.x) + glm::length(glm::dvec3(d)) * glm::length(glm::dvec3(poly));
    for (std::size_t i = 0; i < centres.size(); ++i) {
      const float r = glm::length(d - centres[i]);
      f32 += static_cast<float>(fit.weights[i]) * r;
      bound += std::abs(fit.weights[i]) * r;
    }
    const double f64 = evaluateRbf(fit, x);
    EXPECT_NEAR(f32, f64, 8.0 * 1.2e-7 * bound);
    EXPECT_NEAR(f32, f64, 1e-3);
  }
}

// Tilted plane through (0.2, 0.1, 0.3) with unit normal n.
struct Plane {
  glm::dvec3 origin{0.2, 0.1, 0.3};
  glm::dvec3 n = glm::normalize(glm::dvec3(1.0, 2.0, 2.0));
  glm::dvec3 e1 = glm::normalize(glm::cross(n, glm::dvec3(0.0, 0.0, 1.0)));
  glm::dvec3 e2 = glm::cross(n, e1);
};

void expectNoBlowUpOffPlane(const RbfFit& fit, const std::vector<glm::dvec3>& p,
                            const std::vector<double>& y, glm::dvec3 normal) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (double h : {0.01, -0.01}) {
      const double f = evaluateRbf(fit, p[i] + h * normal);
      ASSERT_TRUE(std::isfinite(f));
      worst = std::max(worst, std::abs(f - y[i]));
    }
  }
  // values lie in [-1.3, 1.3]; moving 1% of the extent off the plane must not
  // change f by more than a few hundredths
  EXPECT_LE(worst, 0.05);
}

TEST(EditRbf, CoplanarPointsInterpolateWithoutBlowUp) {
  const Plane plane;
  std::vector<glm::dvec3> p;
  for (const auto& x : randomPoints(200, 7))
    p.push_back(plane.origin + x.x * plane.e1 + x.y * plane.e2);
  const auto y = smoothValues(p);
  const RbfFit fit = solveRbf(p, y);
  expectFinite(fit);
  EXPECT_EQ(fit.polynomialRank, 3);
  expectInterpolates(fit, p, y, 1e-8);
  expectNoBlowUpOffPlane(fit, p, y, plane.n);
}

TEST(EditRbf, NearCoplanarPointsUseThePlaneBasis) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<glm::dvec3> p;
  for (int i = 0; i < 200; ++i) p.emplace_back(u(rng), u(rng), 1e-9 * u(rng));
  const auto y = smoothValues(p);
  const RbfFit fit = solveRbf(p, y);
  expectFinite(fit);
  EXPECT_EQ(fit.polynomialRank, 3);
  expectInterpolates(fit, p, y, 1e-8);
  expectNoBlowUpOffPlane(fit, p, y, {0.0, 0.0, 1.0});
  EXPECT_NEAR(fit.poly.w, 0.0, 1e-6);  // no slope along the (almost) missing axis
}

TEST(EditRbf, ThinPointSetsStayBoundedOffTheirPlane) {
  for (const double thickness : {1e-6, 1e-4, 1e-3, 1e-2, 0.1}) {
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<glm::dvec3> p;
    for (int i = 0; i < 200; ++i) p.emplace_back(u(rng), u(rng), thickness * u(rng));
    const auto y = smoothValues(p);
    const RbfFit fit = solveRbf(p, y);
    expectFinite(fit);
    // RMS thickness / scale is about thickness / 2.4: below 1e-3 the normal is dropped
    EXPECT_EQ(fit.polynomialRank, thickness < 2e-3 ? 3 : 4) << "thickness " << thickness;
    expectInterpolates(fit, p, y, 1e-8);
    expectNoBlowUpOffPlane(fit, p, y, {0.0, 0.0, 1.0});
  }
}

TEST(EditRbf, CollinearPoints) {
  const glm::dvec3 dir = glm::normalize(glm::dvec3(1.0, -1.0, 0.5));
  std::vector<glm::dvec3> p;
  for (int i = 0; i < 25; ++i) p.push_back(glm::dvec3(0.5, 0.0, -1.0) + (0.1 * i - 1.0) * dir);
  std::vector<double> y;
  for (std::size_t i = 0; i < p.size(); ++i) y.push_back(std::sin(0.4 * static_cast<double>(i)));
  const RbfFit fit = solveRbf(p, y);
  expectFinite(fit);
  EXPECT_EQ(fit.polynomialRank, 2);
  expectInterpolates(fit, p, y, 1e-8);
  const glm::dvec3 side = glm::normalize(glm::cross(dir, glm::dvec3(0.0, 0.0, 1.0)));
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_NEAR(evaluateRbf(fit, p[i] + 0.01 * side), y[i], 0.05) << "point #" << i;
}

TEST(EditRbf, SinglePointIsAConstant) {
  const std::vector<glm::dvec3> p{{1.0, 2.0, 3.0}};
  const std::vector<double> y{0.7};
  const RbfFit fit = solveRbf(p, y);
  EXPECT_EQ(fit.polynomialRank, 1);
  EXPECT_EQ(fit.residual, 0.0);
  EXPECT_DOUBLE_EQ(evaluateRbf(fit, {1.0, 2.0, 3.0}), 0.7);
  EXPECT_DOUBLE_EQ(evaluateRbf(fit, {-50.0, 8.0, 1e3}), 0.7);
}

TEST(EditRbf, TwoPointsAreLinearAlongTheirLine) {
  const std::vector<glm::dvec3> p{{0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}};
  const std::vector<double> y{1.0, 3.0};
  const RbfFit fit = solveRbf(p, y);
  EXPECT_EQ(fit.polynomialRank, 2);
  expectInterpolates(fit, p, y, 1e-12);
  EXPECT_NEAR(evaluateRbf(fit, {1.0, 0.0, 0.0}), 2.0, 1e-12);
  EXPECT_NEAR(evaluateRbf(fit, {1.0, 5.0, -5.0}), 2.0, 1e-12);
}

TEST(EditRbf, ThreePointsAreLinearOnTheirPlane) {
  const std::vector<glm::dvec3> p{{0.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, {0.0, 1.0, 1.0}};
  const std::vector<double> y{0.0, 1.0, 2.0};
  const RbfFit fit = solveRbf(p, y);
  EXPECT_EQ(fit.polynomialRank, 3);
  expectInterpolates(fit, p, y, 1e-12);
  EXPECT_NEAR(evaluateRbf(fit, {0.5, 0.5, 1.0}), 1.5, 1e-12);
  EXPECT_NEAR(evaluateRbf(fit, {0.5, 0.5, -3.0}), 1.5, 1e-12);
}

TEST(EditRbf, FourPointsInterpolateLinearly) {
  const std::vector<glm::dvec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<double> y{0.0, 1.0, 2.0, 3.0};
  const RbfFit fit = solveRbf(p, y);
  EXPECT_EQ(fit.polynomialRank, 4);
  expectInterpolates(fit, p, y, 1e-12);
  EXPECT_NEAR(evaluateRbf(fit, {1.0, 1.0, 1.0}), 6.0, 1e-12);
}

TEST(EditRbf, DuplicatesWithEqualValuesAreMerged) {
  auto p = randomPoints(40, 9);
  auto y = randomValues(40, 10);
  p.push_back(p[5]);  // exact duplicate
  y.push_back(y[5]);
  p.push_back(p[7] + glm::dvec3(1e-12, 0.0, 0.0));  // near duplicate
  y.push_back(y[7]);
  const RbfFit fit = solveRbf(p, y);
  expectFinite(fit);
  EXPECT_EQ(fit.mergedPoints, 2u);
  EXPECT_EQ(fit.centres.size(), 40u);
  expectInterpolates(fit, p, y, 1e-8);
}

TEST(EditRbf, DuplicatesWithConflictingValuesThrow) {
  auto p = randomPoints(40, 11);
  auto y = randomValues(40, 12);
  p.push_back(p[3]);
  y.push_back(y[3] + 0.5);
  try {
    solveRbf(p, y);
    FAIL() << "expected locshade::Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("points 3 and 40"), std::string::npos) << what;
    EXPECT_NE(what.find("conflicting values"), std::string::npos) << what;
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput);
  }
}

TEST(EditRbf, ConflictingDuplicatesWithRegularisationAverage) {
  auto p = randomPoints(40, 11);
  auto y = randomValues(40, 12);
  p.push_back(p[3]);
  y.push_back(y[3] + 0.5);
  const RbfFit fit = solveRbf(p, y, RbfSolver::NullSpace, 1e-3);
  expectFinite(fit);
  EXPECT_EQ(fit.regularisation, 1e-3);
  EXPECT_EQ(fit.mergedPoints, 0u);
  // least squares between the two values: f lands near their mean
  EXPECT_NEAR(evaluateRbf(fit, p[3]), y[3] + 0.25, 0.01);
  EXPECT_NEAR(fit.residual, 0.25, 0.01);
}

TEST(EditRbf, RegularisedFitMissesByLambdaTimesWeight) {
  const auto p = randomPoints(60, 13);
  const auto y = randomValues(60, 14);
  const double lambda = 0.05;
  const RbfFit fit = solveRbf(p, y, RbfSolver::NullSpace, lambda);
  expectFinite(fit);
  const RbfFit exact = solveRbf(p, y);
  EXPECT_GT(fit.residual, 1e-3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // (A − λI)w + Pc = y in normalised units: f(x_i) = y_i + λ w_i scale
    EXPECT_NEAR(evaluateRbf(fit, p[i]), y[i] + lambda * fit.weights[i] * fit.scale, 1e-10);
  }
  double sumFit = 0.0, sumExact = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sumFit += std::abs(fit.weights[i]);
    sumExact += std::abs(exact.weights[i]);
  }
  EXPECT_LT(sumFit, sumExact);  // smoother
}

TEST(EditRbf, PointsCloseTogetherStayDistinct) {
  auto p = randomPoints(50, 15);
  p.push_back(p[0] + glm::dvec3(1e-7, 0.0, 0.0));
  p.push_back(p[1] + glm::dvec3(0.0, -1e-7, 1e-7));
  const auto y = smoothValues(p);
  const RbfFit fit = solveRbf(p, y);
  expectFinite(fit);
  EXPECT_EQ(fit.mergedPoints, 0u);
  EXPECT_EQ(fit.centres.size(), 52u);
  expectInterpolates(fit, p, y, 1e-8);
}

TEST(EditRbf, InvariantUnderTranslationAndScale) {
  const auto p = randomPoints(100, 16);
  const auto y = randomValues(100, 17);
  const auto queries = randomPoints(50, 18);
  const RbfFit base = solveRbf(p, y);
  struct Transform {
    double scale;
    glm::dvec3 offset;
  };
  for (const Transform t :
       {Transform{1.0, glm::dvec3(1e5, -1e5, 1e5)}, Transform{1e-4, glm::dvec3(0.0)},
        Transform{1e4, glm::dvec3(0.0)}, Transform{1e-4, glm::dvec3(3.0, 1.0, 2.0)}}) {
    std::vector<glm::dvec3> moved;
    for (const auto& x : p) moved.push_back(t.scale * x + t.offset);
    const RbfFit fit = solveRbf(moved, y);
    expectFinite(fit);
    EXPECT_LE(fit.residual, 1e-8);
    EXPECT_NEAR(fit.conditionEstimate / base.conditionEstimate, 1.0, 1e-6);
    for (std::size_t i = 0; i < p.size(); ++i)
      ASSERT_NEAR(fit.weights[i] * t.scale, base.weights[i],
                  1e-8 * std::max(1.0, std::abs(base.weights[i])))
          << "weight #" << i << " scale " << t.scale;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const double f0 = evaluateRbf(base, queries[i]);
      const double f1 = evaluateRbf(fit, t.scale * queries[i] + t.offset);
      ASSERT_NEAR(f1, f0, 1e-8 * std::max(1.0, std::abs(f0)))
          << "query #" << i << " scale " << t.scale;
    }
  }
}

TEST(EditRbf, SolversAgreeOnAWellPosedCase) {
  const auto p = randomPoints(80, 19);
  const auto y = randomValues(80, 20);
  const RbfFit ns = solveRbf(p, y, RbfSolver::NullSpace);
  const RbfFit lu = solveRbf(p, y, RbfSolver::FullPivLU);
  const RbfFit qr = solveRbf(p, y, RbfSolver::ColPivQR);
  EXPECT_EQ(lu.method, "saddle FullPivLU");
  EXPECT_EQ(qr.method, "saddle ColPivHouseholderQR");
  for (const RbfFit* fit : {&ns, &lu, &qr}) {
    expectFinite(*fit);
    expectInterpolates(*fit, p, y, 1e-9);
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(lu.weights[i], ns.weights[i], 1e-8 * std::max(1.0, std::abs(ns.weights[i])));
    EXPECT_NEAR(qr.weights[i], ns.weights[i], 1e-8 * std::max(1.0, std::abs(ns.weights[i])));
  }
  for (const auto& q : randomPoints(50, 21)) {
    EXPECT_NEAR(evaluateRbf(lu, q), evaluateRbf(ns, q), 1e-9);
    EXPECT_NEAR(evaluateRbf(qr, q), evaluateRbf(ns, q), 1e-9);
  }
}

TEST(EditRbf, SaddleSolversHandleCoplanarPoints) {
  const Plane plane;
  std::vector<glm::dvec3> p;
  for (const auto& x : randomPoints(50, 22))
    p.push_back(plane.origin + x.x * plane.e1 + x.y * plane.e2);
  const auto y = smoothValues(p);
  const RbfFit ns = solveRbf(p, y);
  for (RbfSolver s : {RbfSolver::FullPivLU, RbfSolver::ColPivQR}) {
    const RbfFit fit = solveRbf(p, y, s);
    EXPECT_EQ(fit.polynomialRank, 3);
    expectInterpolates(fit, p, y, 1e-9);
    EXPECT_NEAR(evaluateRbf(fit, plane.origin + 0.01 * plane.n),
                evaluateRbf(ns, plane.origin + 0.01 * plane.n), 1e-9);
  }
}

TEST(EditRbf, LargeDenseAndGreedy) {
  const auto p = spherePoints(3000, 23);
  const auto y = smoothValues(p);
  const RbfFit dense = solveRbf(p, y);
  expectFinite(dense);
  EXPECT_EQ(dense.polynomialRank, 4);
  expectInterpolates(dense, p, y, 1e-8);

  // points filling a surface at 1e-4 need most centres; the incremental
  // factor gets there without refitting
  const RbfFit greedy = solveRbfGreedy(p, y, 1e-4);
  expectFinite(greedy);
  EXPECT_LE(greedy.residual, 1e-4);
  EXPECT_EQ(greedy.method.rfind("greedy null-space incremental LLT", 0), 0u) << greedy.method;
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_NEAR(evaluateRbf(greedy, p[i]), y[i], 1e-4) << "point #" << i;

  // the refitting path switches to one dense solve instead
  RbfGreedyOptions refit;
  refit.incremental = false;
  const RbfFit slow = solveRbfGreedy(p, y, 1e-4, refit);
  EXPECT_LE(slow.residual, 1e-4);
  EXPECT_EQ(slow.method.rfind("greedy, then dense null-space LLT", 0), 0u) << slow.method;
}

// Closed loops on the unit sphere, like the boundaries of painted regions.
std::vector<glm::dvec3> boundaryLoops(std::size_t n, int loops, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> radius(0.2, 0.9);
  std::vector<glm::dvec3> p;
  for (int k = 0; k < loops; ++k) {
    const glm::dvec3 c = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    const double r = radius(rng);
    const glm::dvec3 e1 = glm::normalize(glm::cross(c, glm::dvec3(0.3, 0.5, 0.8)));
    const glm::dvec3 e2 = glm::cross(c, e1);
    const std::size_t m = k == loops - 1 ? n - p.size() : n / static_cast<std::size_t>(loops);
    for (std::size_t i = 0; i < m; ++i) {
      const double t = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(m);
      const double w = r * (1.0 + 0.2 * std::sin(5.0 * t));
      p.push_back(glm::normalize(c + w * (std::cos(t) * e1 + std::sin(t) * e2)));
    }
  }
  return p;
}

TEST(EditRbf, GreedyOnBoundaryCurvesUsesFewerCentres) {
  const auto p = boundaryLoops(3000, 6, 3);
  const auto y = smoothValues(p);
  const RbfFit fit = solveRbfGreedy(p, y, 1e-3);
  expectFinite(fit);
  EXPECT_LE(fit.residual, 1e-3);
  EXPECT_LT(fit.centres.size(), 1500u);
  EXPECT_EQ(fit.method.rfind("greedy null-space incremental LLT", 0), 0u) << fit.method;
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_NEAR(evaluateRbf(fit, p[i]), y[i], 1e-3) << "point #" << i;
  // the refitting path reaches the same tolerance
  RbfGreedyOptions refit;
  refit.incremental = false;
  const RbfFit slow = solveRbfGreedy(p, y, 1e-3, refit);
  EXPECT_LE(slow.residual, 1e-3);
  EXPECT_EQ(slow.method.rfind("greedy null-space LLT", 0), 0u) << slow.method;
}

// The anchor basis on hard inputs: coplanar, collinear and near-coplanar
// points (reduced polynomial bases), a shift far from the origin, points
// 1e-7 apart, and a regularised fit. Greedy at tolerance 0 takes every point
// and must agree with the dense orthogonal solve.
TEST(EditRbf, IncrementalGreedyMatchesDenseOnHardSets) {
  struct Set {
    const char* name;
    std::vector<glm::dvec3> p;
    double lambda;
  };
  std::vector<Set> sets;
  {
    auto p = randomPoints(200, 31);
    for (auto& q : p) q.z = 0.0;
    sets.push_back({"coplanar", p, 0.0});
  }
  {
    auto p = randomPoints(150, 32);
    for (auto& q : p) q = glm::dvec3(q.x, 2.0 * q.x, -q.x);
    sets.push_back({"collinear", p, 0.0});
  }
  {
    auto p = randomPoints(200, 33);
    for (auto& q : p) q.z *= 1e-9;
    sets.push_back({"z extent 1e-9", p, 0.0});
  }
  {
    auto p = randomPoints(200, 34);
    for (auto& q : p) q += glm::dvec3(1e5, -3e5, 2e4);
    sets.push_back({"shifted 1e5", p, 0.0});
  }
  {
    auto p = randomPoints(100, 35);
    const auto extra = p;
    for (const auto& q : extra) p.push_back(q + glm::dvec3(1e-7, 0.0, 0.0));
    sets.push_back({"pairs 1e-7 apart", p, 0.0});
  }
  sets.push_back({"regularised", randomPoints(200, 36), 1e-3});
  for (const Set& set : sets) {
    SCOPED_TRACE(set.name);
    const auto y = smoothValues(set.p);
    RbfGreedyOptions options;
    options.initialCentres = 16;
    options.fit.regularisation = set.lambda;
    const RbfFit greedy = solveRbfGreedy(set.p, y, 0.0, options);
    RbfOptions dense;
    dense.regularisation = set.lambda;
    const RbfFit reference = solveRbf(set.p, y, dense);
    expectFinite(greedy);
    EXPECT_EQ(greedy.polynomialRank, reference.polynomialRank);
    if (set.lambda == 0.0) {
      EXPECT_LE(greedy.residual, 1e-6);
    }
    for (const auto& q : randomPoints(40, 37)) {
      const glm::dvec3 x = set.p[0] + q * 0.5;
      EXPECT_NEAR(evaluateRbf(greedy, x), evaluateRbf(reference, x), 1e-5) << greedy.method;
    }
  }
}

TEST(EditRbf, GreedyWithZeroToleranceMatchesDense) {
  const auto p = randomPoints(300, 24);
  const auto y = randomValues(300, 25);
  RbfGreedyOptions options;
  options.initialCentres = 40;
  const RbfFit greedy = solveRbfGreedy(p, y, 0.0, options);
  const RbfFit dense = solveRbf(p, y);
  EXPECT_EQ(greedy.centres.size(), 300u);
  expectInterpolates(greedy, p, y, 1e-8);
  for (const auto& q : randomPoints(30, 26))
    EXPECT_NEAR(evaluateRbf(greedy, q), evaluateRbf(dense, q), 1e-8);
}

TEST(EditRbf, GreedyRespectsTheCentreCap) {
  const auto p = randomPoints(400, 27);
  const auto y = randomValues(400, 28);
  RbfGreedyOptions options;
  options.initialCentres = 50;
  options.maxCentres = 120;
  const RbfFit fit = solveRbfGreedy(p, y, 1e-6, options);
  expectFinite(fit);
  EXPECT_EQ(fit.centres.size(), 120u);
  EXPECT_GT(fit.residual, 1e-6);  // random values need every centre: the cap stopped it
  for (std::size_t i = 0; i < fit.sourceIndex.size(); ++i)
    EXPECT_NEAR(evaluateRbf(fit, p[fit.sourceIndex[i]]), y[fit.sourceIndex[i]], 1e-8);
}

TEST(EditRbf, RejectsBadInput) {
  const std::vector<glm::dvec3> p{{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(solveRbf(p, std::vector<double>{1.0}), Error);
  EXPECT_THROW(solveRbf(std::vector<glm::dvec3>{}, std::vector<double>{}), Error);
  EXPECT_THROW(solveRbf(p, std::vector<double>{1.0, std::nan("")}), Error);
  const std::vector<glm::dvec3> inf{{0, 0, 0}, {INFINITY, 0, 0}};
  EXPECT_THROW(solveRbf(inf, std::vector<double>{1.0, 2.0}), Error);
  EXPECT_THROW(solveRbf(p, std::vector<double>{1.0, 2.0}, RbfSolver::NullSpace, -1.0), Error);
  EXPECT_THROW(solveRbfGreedy(p, std::vector<double>{1.0, 2.0}, -1.0), Error);
}

}  // namespace
}  // namespace locshade::edit

namespace locshade::edit {
namespace {

// The batched evaluation (vectorised, two threads) is the scalar one, bit
// for bit, on batches below and above the threading threshold and of sizes
// not a multiple of its block.
TEST(EditRbf, BatchedEvaluationIsBitIdenticalToScalar) {
  for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{2001}}) {
    const auto p = randomPoints(300, 41);
    const RbfFit fit = solveRbf(p, smoothValues(p));
    const auto q = randomPoints(n, 42);
    const std::vector<double> batched = evaluateRbf(fit, q);
    ASSERT_EQ(batched.size(), n);
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_EQ(batched[i], evaluateRbf(fit, q[i])) << "point " << i << " of " << n;
  }
}

}  // namespace
}  // namespace locshade::edit

namespace locshade::edit {
namespace {

// Refinement's path: more points join a greedy fit, which continues from its
// centres and must then meet every old and new point within the tolerance.
TEST(EditRbf, GreedyExtendMeetsOldAndNewPoints) {
  const auto p = boundaryLoops(1500, 5, 8);
  const auto y = smoothValues(p);
  RbfGreedySolver solver(p, y, 1e-3);
  const std::size_t before = solver.fit().centres.size();
  EXPECT_LE(solver.fit().residual, 1e-3);
  // points off the curves with values off the smooth function (as refinement
  // pushes vertices past the threshold)
  std::vector<glm::dvec3> extra;
  std::vector<double> extraY;
  for (const auto& q : randomPoints(60, 9)) {
    extra.push_back(glm::normalize(q + glm::dvec3(0.0, 0.0, 1e-3)));
    extraY.push_back(smoothValues({extra.back()})[0] + 0.02);
  }
  ASSERT_TRUE(solver.extend(extra, extraY));
  const RbfFit& fit = solver.fit();
  expectFinite(fit);
  EXPECT_GT(fit.centres.size(), before);
  EXPECT_LE(fit.residual, 1e-3);
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_NEAR(evaluateRbf(fit, p[i]), y[i], 1e-3) << "old point " << i;
  for (std::size_t i = 0; i < extra.size(); ++i)
    ASSERT_NEAR(evaluateRbf(fit, extra[i]), extraY[i], 1e-3) << "new point " << i;

  // a point on top of one the fit has would need merging: refused, unchanged
  const std::size_t centres = fit.centres.size();
  EXPECT_FALSE(solver.extend(std::vector<glm::dvec3>{p[3]}, std::vector<double>{5.0}));
  EXPECT_EQ(solver.fit().centres.size(), centres);
  EXPECT_THROW(solver.extend(std::vector<glm::dvec3>{glm::dvec3(NAN)}, std::vector<double>{0.0}),
               Error);
}

}  // namespace
}  // namespace locshade::edit
