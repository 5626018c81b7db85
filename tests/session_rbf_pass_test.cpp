// session::RbfPass (shaders/rbf_eval.comp) against its fp64 CPU twin
// edit::evaluateRbf, across the uniform-buffer chunk boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "edit/rbf.h"
#include "gpu/buffer.h"
#include "session/rbf_pass.h"
#include "shaders/layout.h"
#include "testing/gpu.h"

namespace locshade {
namespace {

constexpr double kEps32 = std::numeric_limits<float>::epsilon();

struct Case {
  edit::RbfFit fit;
  std::vector<glm::vec3> points;  // the positions buffer (model = identity)
};

// A fit with `centres` random centres around `origin` (radius 1) and random
// weights, and `count` random points around it.
Case randomCase(std::size_t centres, std::size_t count, glm::dvec3 origin, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Case c;
  c.fit.centre = origin;
  for (std::size_t i = 0; i < centres; ++i) {
    c.fit.centres.push_back(origin + glm::dvec3(u(rng), u(rng), u(rng)));
    c.fit.weights.push_back(0.1 * u(rng));
  }
  c.fit.polyCentred = glm::dvec4(0.3, 0.2, -0.1, 0.05);
  for (std::size_t i = 0; i < count; ++i)
    c.points.emplace_back(origin + 1.5 * glm::dvec3(u(rng), u(rng), u(rng)));
  return c;
}

// Runs the pass on every point and compares each with evaluateRbf in fp64.
// Tolerance: the fp32 recursive-summation bound γ_{n+8}·Σ|w_i|·r_i (n
// centres, 8 more roundings for the distance, the tail and the chunk
// additions), plus 4 ε₃₂ |P| for the tail, plus the rounding of the inputs
// (points and centres stored in fp32 relative to the origin: one ε₃₂·|u| of
// position error moves each term by |w_i|·ε₃₂·|u|).
class RbfPassTest : public testing::GpuTest {
 protected:
  void expectMatchesReference(const Case& c, double* worstRatio = nullptr) {
    const std::size_t n = c.points.size();
    gpu::Buffer positions(context(), 12 * n, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "positions");
    positions.write(c.points.data(), 12 * n);
    // every other entry writes, and writes index i + 1 from vertex i, so an
    // entry written from the wrong vertex or an untouched one is seen
    std::vector<glm::uvec2> targets;
    for (std::uint32_t i = 0; i + 1 < n; i += 2) targets.emplace_back(i + 1, i);
    gpu::Buffer out(context(), 4 * n, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "out");
    std::vector<float> sentinel(n, -7.0f);
    out.write(std::span<const float>(sentinel));
    session::RbfPass pass(context());
    pass.evaluate(positions, glm::dmat4(1.0), c.fit, targets, out, 1, 0);
    const auto res = out.as<float>();
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i % 2 == 0) {
        EXPECT_EQ(res[i], -7.0f) << "entry " << i << " is not a target but was written";
        continue;
      }
      const glm::dvec3 x(c.points[i - 1]);
      const double ref = edit::evaluateRbf(c.fit, x);
      double absSum = 0.0, weightSum = 0.0;
      for (std::size_t j = 0; j < c.fit.centres.size(); ++j) {
        absSum += std::abs(c.fit.weights[j]) * glm::length(x - c.fit.centres[j]);
        weightSum += std::abs(c.fit.weights[j]);
      }
      const double tail =
          std::abs(c.fit.polyCentred.x) +
          glm::length(glm::dvec3(c.fit.polyCentred.y, c.fit.polyCentred.z, c.fit.polyCentred.w)) *
              glm::length(x - c.fit.centre);
      const double m = static_cast<double>(c.fit.centres.size()) + 8.0;
      const double inputs =
          4.0 * kEps32 * (weightSum + 1.0) * (glm::length(x - c.fit.centre) + 2.0);
      const double tol = m * kEps32 / (1.0 - m * kEps32) * absSum + 4.0 * kEps32 * tail + inputs;
      const double err = std::abs(double(res[i]) - ref);
      EXPECT_LE(err, tol) << "point " << i - 1 << " of " << n << ", " << c.fit.centres.size()
                          << " centres";
      worst = std::max(worst, err / tol);
    }
    if (worstRatio) *worstRatio = worst;
  }
};

TEST_F(RbfPassTest, MatchesFp64AcrossChunkBoundaries) {
  const std::size_t per = gpu::layout::kRbfCentresPerChunk;
  for (std::size_t centres : {std::size_t{1}, std::size_t{7}, per - 1, per, per + 1, 2 * per + 3}) {
    SCOPED_TRACE(centres);
    expectMatchesReference(randomCase(centres, 301, glm::dvec3(0.0), 11u + unsigned(centres)));
  }
}

// Far from the origin the centres and points are uploaded relative to the
// fit's centre, so the error stays that of a fit at the origin.
TEST_F(RbfPassTest, FarFromTheOriginKeepsPrecision) {
  double ratio = 0.0;
  expectMatchesReference(randomCase(300, 513, glm::dvec3(1e5, -2e5, 3e4), 5u), &ratio);
  EXPECT_LT(ratio, 1.0);
}

TEST_F(RbfPassTest, IsBitIdenticalRunToRun) {
  const Case c = randomCase(2 * gpu::layout::kRbfCentresPerChunk + 5, 777, glm::dvec3(0.5), 3u);
  const std::size_t n = c.points.size();
  gpu::Buffer positions(context(), 12 * n, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "positions");
  positions.write(c.points.data(), 12 * n);
  std::vector<glm::uvec2> targets;
  for (std::uint32_t i = 0; i < n; ++i) targets.emplace_back(i, i);
  session::RbfPass pass(context());
  std::vector<float> first;
  for (int run = 0; run < 3; ++run) {
    gpu::Buffer out(context(), 4 * n, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "out");
    pass.evaluate(positions, glm::dmat4(1.0), c.fit, targets, out, 1, 0);
    const auto res = out.as<float>();
    if (run == 0)
      first.assign(res.begin(), res.end());
    else
      EXPECT_TRUE(std::equal(first.begin(), first.end(), res.begin())) << "run " << run;
  }
}

// One column of several: the others are left alone.
TEST_F(RbfPassTest, WritesOnlyItsColumn) {
  const Case c = randomCase(1500, 64, glm::dvec3(0.0), 9u);
  const std::size_t n = c.points.size();
  gpu::Buffer positions(context(), 12 * n, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "positions");
  positions.write(c.points.data(), 12 * n);
  std::vector<glm::uvec2> targets;
  for (std::uint32_t i = 0; i < n; ++i) targets.emplace_back(i, i);
  gpu::Buffer out(context(), 4 * 3 * n, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "out");
  std::vector<float> init(3 * n, 2.5f);
  out.write(std::span<const float>(init));
  session::RbfPass(context()).evaluate(positions, glm::dmat4(1.0), c.fit, targets, out, 3, 1);
  const auto res = out.as<float>();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(res[3 * i], 2.5f);
    EXPECT_EQ(res[3 * i + 2], 2.5f);
    EXPECT_NEAR(res[3 * i + 1], edit::evaluateRbf(c.fit, glm::dvec3(c.points[i])), 1e-4);
  }
}

}  // namespace
}  // namespace locshade
