// Tests of engine/edit/keyframes (which keyframes a frame blends, the
// keyframe timeline, the column set) and engine/edit/brush_twins (the fp64
// twins of the intensity and smoothing passes), against hand-computed values.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "edit/brush_twins.h"
#include "edit/footprint.h"
#include "edit/keyframes.h"
#include "mesh/topology.h"

namespace locshade::edit {
namespace {

TEST(Keyframes, blendKeyIsLinearBetweenAndHeldOutside) {
  const std::vector<int> keys = {10, 20, 40};
  EXPECT_EQ(blendKeyAt({}, 5), (BlendKey{0, 0, 0.0}));
  EXPECT_EQ(blendKeyAt(keys, 0), (BlendKey{0, 0, 0.0}));   // held before the first
  EXPECT_EQ(blendKeyAt(keys, 10), (BlendKey{0, 0, 0.0}));  // exactly the first
  EXPECT_EQ(blendKeyAt(keys, 15), (BlendKey{0, 1, 0.5}));
  EXPECT_EQ(blendKeyAt(keys, 20), (BlendKey{1, 2, 0.0}));  // exactly a key: weight 0 on the next
  EXPECT_EQ(blendKeyAt(keys, 30), (BlendKey{1, 2, 0.5}));
  EXPECT_EQ(blendKeyAt(keys, 39), (BlendKey{1, 2, 19.0 / 20.0}));
  EXPECT_EQ(blendKeyAt(keys, 40), (BlendKey{2, 2, 0.0}));    // the last
  EXPECT_EQ(blendKeyAt(keys, 1000), (BlendKey{2, 2, 0.0}));  // held after it
  EXPECT_EQ(blendOffset(2.0, 4.0, 0.25), 2.5);
  EXPECT_EQ(blendOffset(-1.0, 3.0, 0.0), -1.0);
}

TEST(Keyframes, timelineKeepsFramesSortedAndFindsThem) {
  KeyframeTimeline t;
  EXPECT_TRUE(t.empty());
  EXPECT_EQ(t.insert(20), 0u);
  EXPECT_EQ(t.insert(0), 0u);
  EXPECT_EQ(t.insert(10), 1u);  // between two existing
  EXPECT_EQ(t.frames(), (std::vector<int>{0, 10, 20}));
  EXPECT_EQ(t.find(10), 1u);
  EXPECT_FALSE(t.find(15).has_value());
  EXPECT_EQ(t.insertionIndex(15), 2u);
  EXPECT_EQ(t.blendKey(15), (BlendKey{1, 2, 0.5}));
  t.erase(1);
  EXPECT_EQ(t.frames(), (std::vector<int>{0, 20}));
}

TEST(Keyframes, columnsKeepFirstUseOrder) {
  ColumnSet c;
  EXPECT_EQ(c.add({1, Channel::Specular}), 0u);
  EXPECT_EQ(c.add({0, Channel::Diffuse}), 1u);
  EXPECT_EQ(c.find({0, Channel::Diffuse}), 1u);
  EXPECT_FALSE(c.find({1, Channel::Diffuse}).has_value());
  Stroke s;
  s.light = 1;
  s.channel = Channel::Specular;
  EXPECT_EQ(c.find(columnKeyOf(s)), 0u);
  c.removeLast();
  EXPECT_EQ(c.size(), 1u);
  EXPECT_FALSE(c.find({0, Channel::Diffuse}).has_value());
}

TEST(BrushTwins, intensityFalloffIsOneMinusSmoothstep) {
  EXPECT_EQ(intensityFalloff(0.0, 2.0), 1.0);
  EXPECT_EQ(intensityFalloff(1.0, 2.0), 0.5);  // 1 − (3·0.25 − 2·0.125)
  EXPECT_NEAR(intensityFalloff(0.5, 2.0), 1.0 - (3 * 0.0625 - 2 * 0.015625), 1e-15);
  EXPECT_EQ(intensityFalloff(2.0, 2.0), 0.0);
  EXPECT_EQ(intensityFalloff(5.0, 2.0), 0.0);
}

// A fan: vertex 0 at the centre, 1..4 around it, and vertex 5 beyond 1
// (joined to 1 and 2 only). C = {0, 1} (d ≤ radius), the rest outside.
struct Fan {
  mesh::Topology topology;
  Footprint footprint;
  std::vector<float> offsets;
};

Fan fan() {
  const std::vector<glm::vec3> p = {{0, 0, 0},  {1, 0, 0},  {0, 1, 0},
                                    {-1, 0, 0}, {0, -1, 0}, {2, 1, 0}};
  const std::vector<std::uint32_t> tris = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 1, 5, 2};
  Fan f{mesh::buildTopology(p, tris), {}, {0.8f, 0.2f, 0.1f, -0.3f, 0.4f, 1.0f}};
  f.footprint.radius = 1.0;
  f.footprint.reach = 1.0;
  f.footprint.vertices = {0, 1};
  f.footprint.distance = {0.0, 1.0};
  f.footprint.inC = {1, 1};
  f.footprint.cCount = 2;
  f.footprint.localOf = {{0, 0}, {1, 1}};
  return f;
}

TEST(BrushTwins, intensityIncrementsFollowTheFalloff) {
  const Fan f = fan();
  const std::vector<double> inc = intensityIncrements(f.footprint, -0.5);
  ASSERT_EQ(inc.size(), 2u);
  EXPECT_EQ(inc[0], -0.5);
  EXPECT_EQ(inc[1], 0.0);  // on the edge of the brush
}

// Two Jacobi passes by hand: every vertex of C reads the previous pass, the
// ring outside C keeps its offsets.
TEST(BrushTwins, smoothingIsJacobiOverTheWeldedRing) {
  const Fan f = fan();
  const FloatField field{f.offsets.data(), 1, 0};
  const double s = 0.5;
  std::vector<double> o(f.offsets.begin(), f.offsets.end());
  for (int pass = 0; pass < 2; ++pass) {
    const double mean0 = (o[1] + o[2] + o[3] + o[4]) / 4.0;  // ring of 0: 1, 2, 3, 4
    const double mean1 = (o[0] + o[2] + o[4] + o[5]) / 4.0;  // ring of 1: 0, 2, 4, 5
    const double next0 = (1 - s) * o[0] + s * mean0;
    const double next1 = (1 - s) * o[1] + s * mean1;
    o[0] = next0;
    o[1] = next1;
  }
  const std::vector<double> got = smoothOffsets(f.footprint, f.topology, field, s, 2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_NEAR(got[0], o[0], 1e-15);
  EXPECT_NEAR(got[1], o[1], 1e-15);
  // zero iterations: the input
  const std::vector<double> none = smoothOffsets(f.footprint, f.topology, field, s, 0);
  EXPECT_EQ(none[0], double(f.offsets[0]));
  EXPECT_EQ(none[1], double(f.offsets[1]));
}

}  // namespace
}  // namespace locshade::edit
