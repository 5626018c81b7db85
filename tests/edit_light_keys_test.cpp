// The light-key blend's weights (edit/light_keys.h), in fp64: one-hot at
// every key, in [0, 1] and summing to 1 everywhere, continuous along fine
// sweeps, and the stress layouts (keys 1e-4 rad apart, opposite
// keys, a direction exactly between three keys, 64 keys).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "edit/light_keys.h"

namespace locshade::edit {
namespace {

glm::dvec3 onCircle(double angle) {  // a key-light orbit: one great circle
  return {std::sin(angle), 0.0, -std::cos(angle)};
}

std::vector<glm::dvec3> fibonacciSphere(int n) {
  std::vector<glm::dvec3> keys;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - y * y);
    keys.push_back({r * std::cos(golden * i), y, r * std::sin(golden * i)});
  }
  return keys;
}

void expectOneHotAtEachKey(const std::vector<glm::dvec3>& keys) {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::vector<double> w = lightKeyWeights(keys, keys[k]);
    for (std::size_t j = 0; j < keys.size(); ++j)
      ASSERT_EQ(w[j], j == k ? 1.0 : 0.0) << "at key " << k << ", weight of key " << j;
  }
}

void expectPartitionOfUnity(const std::vector<double>& w) {
  double sum = 0.0;
  for (double x : w) {
    ASSERT_TRUE(std::isfinite(x));
    ASSERT_GE(x, 0.0);
    ASSERT_LE(x, 1.0);
    sum += x;
  }
  ASSERT_NEAR(sum, 1.0, 1e-14);
}

// The largest change of any weight between consecutive directions of a sweep
// from a to b (a great-circle arc) in `steps` steps.
double largestStep(const std::vector<glm::dvec3>& keys, glm::dvec3 a, glm::dvec3 b, int steps) {
  const double angle = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
  const glm::dvec3 axis = glm::normalize(b - a * glm::dot(a, b));
  std::vector<double> previous;
  double largest = 0.0;
  for (int s = 0; s <= steps; ++s) {
    const double t = angle * s / steps;
    const glm::dvec3 d = std::cos(t) * a + std::sin(t) * axis;
    std::vector<double> w = lightKeyWeights(keys, d);
    expectPartitionOfUnity(w);
    if (!previous.empty())
      for (std::size_t k = 0; k < w.size(); ++k)
        largest = std::max(largest, std::abs(w[k] - previous[k]));
    previous = std::move(w);
  }
  return largest;
}

// The bound on a weight's slope along an arc, in 1 / rad: p / (smallest
// angle between two keys). Between two keys θ apart, at the midpoint,
// |dw/dθ| = p / θ exactly (w = 1 / (1 + (a / b)^p), a + b = θ); the sweeps
// below stay under twice that.
double slopeBound(double minAngle) {
  return 2.0 * kLightKeyPower / minAngle;
}

TEST(LightKeys, OneHotAtEachKeyOfEveryLayout) {
  expectOneHotAtEachKey({onCircle(0.0)});
  expectOneHotAtEachKey({onCircle(0.0), onCircle(M_PI_2), onCircle(M_PI), onCircle(1.5 * M_PI)});
  expectOneHotAtEachKey({onCircle(0.3), onCircle(0.3 + 1e-4)});
  expectOneHotAtEachKey({{1, 0, 0}, {-1, 0, 0}});
  expectOneHotAtEachKey(fibonacciSphere(64));
}

TEST(LightKeys, WeightsArePartitionOfUnityEverywhere) {
  std::mt19937 random(15);
  std::normal_distribution<double> normal;
  const std::vector<glm::dvec3> keys = fibonacciSphere(64);
  for (int i = 0; i < 10000; ++i) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(normal(random), normal(random), normal(random)));
    expectPartitionOfUnity(lightKeyWeights(keys, d));
  }
  EXPECT_TRUE(lightKeyWeights({}, {0, 0, 1}).empty());
}

// The light orbiting in the plane of four keys 90° apart (the sample's
// layout), swept over 360° in steps of 1e-4 rad: no jump above the bound,
// and midway between two keys the two share alike while the far keys get
// little (1.4 % each with p = 4).
TEST(LightKeys, FourKeyOrbitIsContinuousAndLocal) {
  const std::vector<glm::dvec3> keys = {onCircle(0.0), onCircle(M_PI_2), onCircle(M_PI),
                                        onCircle(1.5 * M_PI)};
  const double step = 1e-4;
  for (int quarter = 0; quarter < 4; ++quarter) {
    const double jump =
        largestStep(keys, onCircle(quarter * M_PI_2), onCircle((quarter + 1) * M_PI_2),
                    static_cast<int>(M_PI_2 / step));
    EXPECT_LE(jump, slopeBound(M_PI_2) * step) << "quarter " << quarter;
  }
  const std::vector<double> mid = lightKeyWeights(keys, onCircle(M_PI_4));
  EXPECT_NEAR(mid[0], mid[1], 1e-15);
  EXPECT_NEAR(mid[2], mid[3], 1e-15);
  EXPECT_NEAR(mid[2], 0.0142, 5e-4);
}

// Keys 1e-4 rad apart: the blend between them is still continuous at full
// precision (swept in 1e-7 rad steps), and a direction farther away than
// both sees them almost as one key split evenly.
TEST(LightKeys, KeysATenThousandthOfARadianApart) {
  const std::vector<glm::dvec3> keys = {onCircle(0.3), onCircle(0.3 + 1e-4), onCircle(2.0)};
  const double step = 1e-7;
  const double jump = largestStep(keys, onCircle(0.3), onCircle(0.3 + 1e-4), 1000);
  EXPECT_LE(jump, slopeBound(1e-4) * step);
  const std::vector<double> mid = lightKeyWeights(keys, onCircle(0.3 + 5e-5));
  EXPECT_NEAR(mid[0], 0.5, 1e-9);
  EXPECT_NEAR(mid[1], 0.5, 1e-9);
  const std::vector<double> far = lightKeyWeights(keys, onCircle(1.0));
  EXPECT_NEAR(far[0], far[1], 1e-3 * far[0]);
}

// Opposite keys: defined everywhere (no 0 / 0), one-hot at each, even on the
// great circle halfway between, continuous across it.
TEST(LightKeys, OppositeKeys) {
  const std::vector<glm::dvec3> keys = {{0, 1, 0}, {0, -1, 0}};
  for (double angle : {0.0, 1.0, 2.5}) {
    const std::vector<double> w = lightKeyWeights(keys, onCircle(angle));
    EXPECT_NEAR(w[0], 0.5, 1e-15);
    EXPECT_NEAR(w[1], 0.5, 1e-15);
  }
  // from one key to the other over the halfway circle, in two quarter arcs
  const int steps = 50000;
  EXPECT_LE(largestStep(keys, {0, 1, 0}, {1, 0, 0}, steps), slopeBound(M_PI) * M_PI_2 / steps);
  EXPECT_LE(largestStep(keys, {1, 0, 0}, {0, -1, 0}, steps), slopeBound(M_PI) * M_PI_2 / steps);
}

// A direction exactly between three keys gets a third from each; so does the
// centre of any three keys at equal angles from it.
TEST(LightKeys, ExactlyBetweenThreeKeys) {
  const std::vector<glm::dvec3> keys = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<double> w = lightKeyWeights(keys, glm::normalize(glm::dvec3(1, 1, 1)));
  for (double x : w) EXPECT_NEAR(x, 1.0 / 3.0, 1e-15);
}

// 64 keys spread over the sphere: continuous along arcs through and between
// keys (steps of 1e-4 rad), one-hot at each (above).
TEST(LightKeys, SixtyFourKeys) {
  const std::vector<glm::dvec3> keys = fibonacciSphere(64);
  double minAngle = M_PI;
  for (std::size_t a = 0; a < keys.size(); ++a)
    for (std::size_t b = a + 1; b < keys.size(); ++b)
      minAngle = std::min(minAngle, std::acos(std::clamp(glm::dot(keys[a], keys[b]), -1.0, 1.0)));
  const double step = 1e-4;
  for (std::size_t k = 0; k + 1 < keys.size(); k += 7) {
    const double angle = std::acos(std::clamp(glm::dot(keys[k], keys[k + 1]), -1.0, 1.0));
    const double jump =
        largestStep(keys, keys[k], keys[k + 1], std::max(1, static_cast<int>(angle / step)));
    EXPECT_LE(jump, slopeBound(minAngle) * step * 1.01) << "arc from key " << k;
  }
}

TEST(LightKeys, BlendOfValuesIsTheWeightedSum) {
  const std::vector<double> values = {1.0, -2.0, 4.0};
  EXPECT_DOUBLE_EQ(blendLightKeys(values, std::vector<double>{0.25, 0.25, 0.5}), 1.75);
  EXPECT_EQ(blendLightKeys(values, std::vector<double>{0.0, 1.0, 0.0}), -2.0);
}

}  // namespace
}  // namespace locshade::edit
