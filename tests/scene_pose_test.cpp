// Posing (animation sampling, hierarchy, skins, morph weights) and the fp64
// deformation reference, on scenes built in code with hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "error.h"
#include "scene/pose.h"
#include "scene/reference.h"

namespace locshade::scene {
namespace {

constexpr double kTol = 1e-6;
const double kHalfSqrt2 = std::sqrt(0.5);

Sampler makeSampler(Sampler::Interpolation interpolation, std::vector<float> input,
                    std::vector<float> values, int components) {
  Sampler s;
  s.interpolation = interpolation;
  s.input = std::move(input);
  s.values = std::move(values);
  s.components = components;
  return s;
}

float sample1(const Sampler& sampler, double time) {
  float out = 0.0f;
  sampleSampler(sampler, time, std::span<float>(&out, 1));
  return out;
}

void expectMatNear(const glm::mat4& actual, const glm::mat4& expected, double tol = kTol) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(actual[c][r], expected[c][r], tol) << "column " << c << " row " << r;
    }
  }
}

void expectVecNear(const glm::dvec3& actual, const glm::dvec3& expected, double tol = kTol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}

// 90 degrees about +Z.
glm::quat quarterTurnZ() {
  return glm::quat(float(kHalfSqrt2), 0.0f, 0.0f, float(kHalfSqrt2));
}

TEST(ScenePose, LinearInterpolatesAndHoldsTheEnds) {
  const Sampler s =
      makeSampler(Sampler::Interpolation::Linear, {0.0f, 1.0f, 3.0f}, {0.0f, 10.0f, -10.0f}, 1);
  EXPECT_NEAR(sample1(s, -1.0), 0.0, kTol);  // before the first key
  EXPECT_NEAR(sample1(s, 0.0), 0.0, kTol);
  EXPECT_NEAR(sample1(s, 0.5), 5.0, kTol);
  EXPECT_NEAR(sample1(s, 1.0), 10.0, kTol);
  EXPECT_NEAR(sample1(s, 2.0), 0.0, kTol);
  EXPECT_NEAR(sample1(s, 2.5), -5.0, kTol);
  EXPECT_NEAR(sample1(s, 3.0), -10.0, kTol);
  EXPECT_NEAR(sample1(s, 7.0), -10.0, kTol);  // after the last key
}

TEST(ScenePose, LinearSamplesEveryComponent) {
  const Sampler s =
      makeSampler(Sampler::Interpolation::Linear, {1.0f, 3.0f}, {0, 0, 0, 4, -2, 8}, 3);
  float out[3];
  sampleSampler(s, 2.5, out);
  EXPECT_NEAR(out[0], 3.0, kTol);
  EXPECT_NEAR(out[1], -1.5, kTol);
  EXPECT_NEAR(out[2], 6.0, kTol);
}

TEST(ScenePose, StepHoldsTheKeyAtOrBefore) {
  const Sampler s =
      makeSampler(Sampler::Interpolation::Step, {0.0f, 1.0f, 3.0f}, {0.0f, 10.0f, -10.0f}, 1);
  EXPECT_NEAR(sample1(s, -1.0), 0.0, kTol);
  EXPECT_NEAR(sample1(s, 0.5), 0.0, kTol);
  EXPECT_NEAR(sample1(s, 1.0), 10.0, kTol);
  EXPECT_NEAR(sample1(s, 2.9), 10.0, kTol);
  EXPECT_NEAR(sample1(s, 3.0), -10.0, kTol);
  EXPECT_NEAR(sample1(s, 4.0), -10.0, kTol);
}

TEST(ScenePose, CubicSplineUsesScaledTangents) {
  // keys at 1 and 3 (td = 2): [in, value, out] = [99, 1, 0.5], [-1, 3, 77]
  const Sampler s = makeSampler(Sampler::Interpolation::CubicSpline, {1.0f, 3.0f},
                                {99.0f, 1.0f, 0.5f, -1.0f, 3.0f, 77.0f}, 1);
  // s = 0.5: 0.5*1 + 0.125*2*0.5 + 0.5*3 - 0.125*2*(-1)
  EXPECT_NEAR(sample1(s, 2.0), 2.375, kTol);
  // s = 0.25: 0.84375*1 + 0.140625*1 + 0.15625*3 - 0.046875*(-2)
  EXPECT_NEAR(sample1(s, 1.5), 1.546875, kTol);
  EXPECT_NEAR(sample1(s, 1.0), 1.0, kTol);
  EXPECT_NEAR(sample1(s, 3.0), 3.0, kTol);
  EXPECT_NEAR(sample1(s, 0.0), 1.0, kTol);  // held: the value, not a tangent
  EXPECT_NEAR(sample1(s, 9.0), 3.0, kTol);
}

TEST(ScenePose, CubicSplineReproducesACubic) {
  // f(t) = t^3 with f' as tangents (per second) at t = 1 and 3
  const Sampler s = makeSampler(Sampler::Interpolation::CubicSpline, {1.0f, 3.0f},
                                {0.0f, 1.0f, 3.0f, 27.0f, 27.0f, 0.0f}, 1);
  EXPECT_NEAR(sample1(s, 2.0), 8.0, 1e-5);
  EXPECT_NEAR(sample1(s, 2.5), 15.625, 1e-5);
  EXPECT_NEAR(sample1(s, 1.2), 1.728, 1e-5);
}

TEST(ScenePose, RotationSlerpsHalfway) {
  // identity to 90 degrees about +Y: halfway is 45 degrees
  const float h = float(kHalfSqrt2);
  const Sampler s =
      makeSampler(Sampler::Interpolation::Linear, {0.0f, 2.0f}, {0, 0, 0, 1, 0, h, 0, h}, 4);
  const glm::dquat q = sampleRotation(s, 1.0);
  const double half = 0.125 * std::numbers::pi;  // half of the 45 degree angle
  EXPECT_NEAR(q.x, 0.0, kTol);
  EXPECT_NEAR(q.y, std::sin(half), kTol);
  EXPECT_NEAR(q.z, 0.0, kTol);
  EXPECT_NEAR(q.w, std::cos(half), kTol);

  // a quarter of the way is 22.5 degrees (slerp, not a normalised lerp)
  const glm::dquat quarter = sampleRotation(s, 0.5);
  EXPECT_NEAR(quarter.y, std::sin(0.125 * 0.5 * std::numbers::pi), kTol);
  EXPECT_NEAR(quarter.w, std::cos(0.125 * 0.5 * std::numbers::pi), kTol);

  // the same end key negated takes the same (shorter) arc
  const Sampler negated =
      makeSampler(Sampler::Interpolation::Linear, {0.0f, 2.0f}, {0, 0, 0, 1, 0, -h, 0, -h}, 4);
  const glm::dquat qn = sampleRotation(negated, 1.0);
  EXPECT_NEAR(std::abs(glm::dot(qn, q)), 1.0, kTol);
}

TEST(ScenePose, RotationIsNormalisedAfterInterpolation) {
  // CUBICSPLINE midpoint of identity and 90 degrees about +Z with zero tangents
  const float h = float(kHalfSqrt2);
  const Sampler s = makeSampler(Sampler::Interpolation::CubicSpline, {0.0f, 1.0f},
                                {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,  //
                                 0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0},
                                4);
  const glm::dquat q = sampleRotation(s, 0.5);
  EXPECT_NEAR(glm::length(q), 1.0, kTol);
  EXPECT_NEAR(q.z, std::sin(0.125 * std::numbers::pi), kTol);  // symmetric: 45 degrees
}

TEST(ScenePose, AnimatedRotationDrivesTheLocalMatrix) {
  Scene scene;
  scene.nodes.resize(1);
  scene.nodes[0].translation = {1.0f, 2.0f, 3.0f};
  scene.roots = {0};
  const float h = float(kHalfSqrt2);
  Animation anim;
  anim.samplers.push_back(
      makeSampler(Sampler::Interpolation::Linear, {0.0f, 2.0f}, {0, 0, 0, 1, 0, h, 0, h}, 4));
  anim.channels.push_back({0, 0, Channel::Path::Rotation});
  scene.animations.push_back(anim);

  const Pose pose = evaluatePose(scene, 0, 1.0);
  const glm::mat4 expected =
      glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)) *
      glm::rotate(glm::mat4(1.0f), float(0.25 * std::numbers::pi), glm::vec3(0, 1, 0));
  expectMatNear(pose.local[0], expected);
  expectMatNear(pose.world[0], expected);
  // the rest pose ignores the animation
  expectMatNear(evaluatePose(scene, -1, 1.0).local[0],
                glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)));
}

TEST(ScenePose, TwoNodeHierarchyComposesWorldMatrices) {
  // node 0 is the child, listed before its parent
  Scene scene;
  scene.nodes.resize(2);
  scene.nodes[1].translation = {1.0f, 0.0f, 0.0f};
  scene.nodes[1].rotation = quarterTurnZ();
  scene.nodes[1].children = {0};
  scene.nodes[0].parent = 1;
  scene.nodes[0].translation = {0.0f, 2.0f, 0.0f};
  scene.nodes[0].scale = glm::vec3(2.0f);
  scene.roots = {1};

  const Pose pose = evaluatePose(scene, -1, 0.0);
  ASSERT_EQ(pose.world.size(), 2u);
  // parent: rotate 90 about Z, then move +X
  expectMatNear(pose.world[1], glm::mat4(glm::vec4(0, 1, 0, 0), glm::vec4(-1, 0, 0, 0),
                                         glm::vec4(0, 0, 1, 0), glm::vec4(1, 0, 0, 1)));
  // child: 2 * Rz, origin at Rz * (0, 2, 0) + (1, 0, 0) = (-1, 0, 0)
  expectMatNear(pose.world[0], glm::mat4(glm::vec4(0, 2, 0, 0), glm::vec4(-2, 0, 0, 0),
                                         glm::vec4(0, 0, 2, 0), glm::vec4(-1, 0, 0, 1)));
  expectMatNear(pose.local[0], glm::mat4(glm::vec4(2, 0, 0, 0), glm::vec4(0, 2, 0, 0),
                                         glm::vec4(0, 0, 2, 0), glm::vec4(0, 2, 0, 1)));
}

TEST(ScenePose, ExplicitMatrixIsTheLocalTransform) {
  Scene scene;
  scene.nodes.resize(1);
  const glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(4, 5, 6)) *
                      glm::scale(glm::mat4(1.0f), glm::vec3(1, 2, 3));
  scene.nodes[0].matrix = m;
  scene.roots = {0};
  expectMatNear(evaluatePose(scene, -1, 0.0).world[0], m);
}

TEST(ScenePose, RejectsAMissingAnimation) {
  Scene scene;
  scene.nodes.resize(1);
  EXPECT_THROW(evaluatePose(scene, 0, 0.0), Error);
  EXPECT_THROW(evaluatePose(scene, -2, 0.0), Error);
}

TEST(ScenePose, FrameTimeIsFrameOverFps) {
  EXPECT_DOUBLE_EQ(frameTime(12, 24.0), 0.5);
}

// A mesh node (node 0, offset +5 X, which skinning ignores) skinned to a
// two-joint chain: joint node 1 at (0, 1, 0), its child node 2 one unit
// higher and turned 90 degrees about Z.
Scene skinnedScene() {
  Scene scene;
  scene.nodes.resize(3);
  scene.nodes[0].translation = {5.0f, 0.0f, 0.0f};
  scene.nodes[0].mesh = 0;
  scene.nodes[0].skin = 0;
  scene.nodes[1].translation = {0.0f, 1.0f, 0.0f};
  scene.nodes[1].children = {2};
  scene.nodes[2].parent = 1;
  scene.nodes[2].translation = {0.0f, 1.0f, 0.0f};
  scene.nodes[2].rotation = quarterTurnZ();
  scene.roots = {0, 1};

  Skin skin;
  skin.joints = {1, 2};
  skin.inverseBind = {glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0)),
                      glm::translate(glm::mat4(1.0f), glm::vec3(0, -2, 0))};
  scene.skins.push_back(skin);

  Primitive p;
  p.positions = {{0, 3, 0}, {1, 1, 0}, {1, 3, 0}};
  p.normals = {{1, 0, 0}, {0, 0, 1}, {1, 0, 0}};
  p.indices = {0, 1, 2};
  p.joints = {{1, 0, 0, 0}, {0, 0, 0, 0}, {0, 1, 0, 0}};
  p.weights = {{1, 0, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}};
  MorphTarget t;
  t.positionDeltas = {{0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
  p.targets.push_back(t);
  Mesh mesh;
  mesh.primitives.push_back(p);
  mesh.defaultWeights = {0.5f};
  scene.meshes.push_back(mesh);
  scene.instances.push_back({0, 0, 0});
  return scene;
}

TEST(ScenePose, JointMatricesAreWorldTimesInverseBind) {
  const Scene scene = skinnedScene();
  const Pose pose = evaluatePose(scene, -1, 0.0);
  const std::vector<glm::mat4> joints = jointMatrices(scene, pose, 0);
  ASSERT_EQ(joints.size(), 2u);
  expectMatNear(joints[0], glm::mat4(1.0f));  // joint 0 rests at its bind pose
  expectMatNear(joints[1], pose.world[2] * scene.skins[0].inverseBind[1]);
  // T(0,2,0) * Rz * T(0,-2,0): (0, 3, 0) -> (-1, 2, 0)
  const glm::vec4 p = joints[1] * glm::vec4(0, 3, 0, 1);
  expectVecNear(glm::dvec3(p), {-1.0, 2.0, 0.0});
  EXPECT_NEAR(p.w, 1.0, kTol);
  // a skinned instance's model matrix is identity, whatever its node's transform
  EXPECT_TRUE(isSkinnedInstance(scene, scene.instances[0]));
  expectMatNear(instanceMatrix(scene, pose, scene.instances[0]), glm::mat4(1.0f));
}

TEST(ScenePose, MorphWeightsPrecedence) {
  Scene scene;
  Primitive p;
  p.positions = {{0, 0, 0}};
  p.normals = {{0, 0, 1}};
  p.targets.resize(3);
  Mesh mesh;
  mesh.primitives.push_back(p);
  mesh.defaultWeights = {0.1f, 0.2f};  // shorter than the target count: padded
  scene.meshes.push_back(mesh);
  scene.nodes.resize(4);
  scene.nodes[0].mesh = 0;  // mesh defaults
  scene.nodes[1].mesh = 0;  // node weights
  scene.nodes[1].weights = {0.7f};
  scene.nodes[2].mesh = 0;  // animated beats node weights
  scene.nodes[2].weights = {0.5f, 0.5f, 0.5f};
  scene.roots = {0, 1, 2, 3};  // node 3 has no mesh
  Animation anim;
  anim.samplers.push_back(
      makeSampler(Sampler::Interpolation::Linear, {0.0f, 1.0f}, {1, 0, 0, 0, 1, 0}, 3));
  anim.channels.push_back({0, 2, Channel::Path::Weights});
  scene.animations.push_back(anim);

  const Pose pose = evaluatePose(scene, 0, 0.25);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{0.1f, 0.2f, 0.0f}));
  EXPECT_EQ(pose.weights[1], (std::vector<float>{0.7f, 0.0f, 0.0f}));
  ASSERT_EQ(pose.weights[2].size(), 3u);
  EXPECT_NEAR(pose.weights[2][0], 0.75, kTol);
  EXPECT_NEAR(pose.weights[2][1], 0.25, kTol);
  EXPECT_NEAR(pose.weights[2][2], 0.0, kTol);
  EXPECT_TRUE(pose.weights[3].empty());
  // the rest pose has no animated weights
  EXPECT_EQ(evaluatePose(scene, -1, 0.25).weights[2], (std::vector<float>{0.5f, 0.5f, 0.5f}));
}

TEST(SceneReference, DeformsASkinnedMorphedTriangle) {
  const Scene scene = skinnedScene();
  const Pose pose = evaluatePose(scene, -1, 0.0);
  const DeformedVertices d = deformReference(scene, pose, scene.instances[0]);
  ASSERT_EQ(d.positions.size(), 3u);
  ASSERT_EQ(d.normals.size(), 3u);
  // vertex 0, all on joint 1: (0, 3, 0) -> (-1, 2, 0); normal +X -> +Y
  expectVecNear(d.positions[0], {-1.0, 2.0, 0.0});
  expectVecNear(d.normals[0], {0.0, 1.0, 0.0});
  // vertex 1, on joint 0 (identity), morphed by 0.5 * (0, 0, 1); the mesh
  // node's own +5 X offset is ignored
  expectVecNear(d.positions[1], {1.0, 1.0, 0.5});
  expectVecNear(d.normals[1], {0.0, 0.0, 1.0});
  // vertex 2, half on each: 0.5 * (1, 3, 0) + 0.5 * (-1, 3, 0); the blended
  // matrix is 0.5 * (I + Rz), a scaled 45 degree turn in XY
  expectVecNear(d.positions[2], {0.0, 3.0, 0.0});
  expectVecNear(d.normals[2], {kHalfSqrt2, kHalfSqrt2, 0.0});
}

TEST(SceneReference, NormalsUseTheInverseTransposeAndAreRenormalised) {
  Scene scene;
  Primitive p;
  p.positions = {{1, 1, 1}, {0, 0, 0}};
  p.normals = {{float(kHalfSqrt2), float(kHalfSqrt2), 0}, {0, 0, 1}};
  MorphTarget t;
  t.normalDeltas = {{0, 0, 0}, {0, 0, 3}};  // makes normal 1 four units long
  p.targets.push_back(t);
  Mesh mesh;
  mesh.primitives.push_back(p);
  scene.meshes.push_back(mesh);
  scene.nodes.resize(1);
  scene.nodes[0].mesh = 0;
  scene.nodes[0].scale = {2.0f, 1.0f, 1.0f};
  scene.nodes[0].weights = {1.0f};
  scene.roots = {0};
  scene.instances.push_back({0, 0, 0});

  const Pose pose = evaluatePose(scene, -1, 0.0);
  EXPECT_FALSE(isSkinnedInstance(scene, scene.instances[0]));
  const DeformedVertices d = deformReference(scene, pose, scene.instances[0]);
  expectVecNear(d.positions[0], {2.0, 1.0, 1.0});
  // diag(1/2, 1, 1) * (1, 1, 0) / |.| = (1, 2, 0) / sqrt(5), not (2, 1, 0) / sqrt(5)
  expectVecNear(d.normals[0], glm::dvec3(1.0, 2.0, 0.0) / std::sqrt(5.0));
  expectVecNear(d.normals[1], {0.0, 0.0, 1.0});
  for (const glm::dvec3& n : d.normals) EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
}

TEST(SceneReference, BoundsOfATranslatedInstance) {
  Scene scene;
  Primitive p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  p.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  p.indices = {0, 1, 2};
  Mesh mesh;
  mesh.primitives.push_back(p);
  scene.meshes.push_back(mesh);
  scene.nodes.resize(1);
  scene.nodes[0].mesh = 0;
  scene.nodes[0].translation = {10.0f, 0.0f, -3.0f};
  scene.roots = {0};
  scene.instances.push_back({0, 0, 0});

  const Bounds b = sceneBounds(scene, evaluatePose(scene, -1, 0.0));
  expectVecNear(b.min, {10.0, 0.0, -3.0});
  expectVecNear(b.max, {11.0, 2.0, -3.0});
  expectVecNear(b.centre(), {10.5, 1.0, -3.0});
  EXPECT_NEAR(b.diagonal(), std::sqrt(5.0), kTol);

  // a second, untranslated instance of the same mesh widens the box
  scene.nodes.push_back(Node{});
  scene.nodes[1].mesh = 0;
  scene.roots.push_back(1);
  scene.instances.push_back({1, 0, 0});
  const Bounds both = sceneBounds(scene, evaluatePose(scene, -1, 0.0));
  expectVecNear(both.min, {0.0, 0.0, -3.0});
  expectVecNear(both.max, {11.0, 2.0, 0.0});
}

TEST(SceneReference, EmptySceneHasZeroBounds) {
  const Scene scene;
  const Bounds b = sceneBounds(scene, evaluatePose(scene, -1, 0.0));
  EXPECT_EQ(b.diagonal(), 0.0);
}

}  // namespace
}  // namespace locshade::scene
