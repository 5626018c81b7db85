// scene::load: bundled assets, containment of external URIs, and malformed
// files that must give a locshade::Error naming what is wrong.
#include "scene/load.h"
#include "scene/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "error.h"
#include "testing/assets.h"
#include "testing/gltf_builder.h"

namespace {

namespace fs = std::filesystem;
using locshade::Error;
using locshade::scene::load;
using locshade::scene::Scene;
using nlohmann::json;

using locshade::testing::GltfBuilder;
using locshade::testing::kFloat;
using locshade::testing::kTriangle;
using locshade::testing::kUShort;
using locshade::testing::skinnedBuilder;
using locshade::testing::tinyBmp;
using locshade::testing::triangleBuilder;
using locshade::testing::writeBytes;
using locshade::testing::writeGltf;
using locshade::testing::writeText;

// The message of the Error that loading `file` throws ("" if none).
std::string loadError(const fs::path& file) {
  try {
    load(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Writes `doc` and expects an Error containing `needle` and the file name.
void expectError(const json& doc, const std::string& needle) {
  const auto file = writeGltf(locshade::testing::tempDir(), doc);
  const std::string message = loadError(file);
  EXPECT_NE(message.find(needle), std::string::npos) << "message: '" << message << "'";
  EXPECT_NE(message.find("model.gltf"), std::string::npos) << message;
}

// ---- bundled assets ---------------------------------------------------------

struct AssetCounts {
  const char* path;
  std::size_t vertices, triangles;
  std::size_t skins, joints;         // joints of skin 0
  std::size_t animations, channels;  // channels of animation 0
  float duration;                    // of animation 0
  std::size_t morphTargets;          // of mesh 0's first primitive
};

const AssetCounts kAssets[] = {
    {"CesiumMan/CesiumMan.gltf", 3273, 4672, 1, 19, 1, 57, 2.0f, 0},
    {"RiggedSimple/RiggedSimple.glb", 160, 188, 1, 2, 1, 3, 2.0833f, 0},
    {"SimpleSkin/SimpleSkin.gltf", 10, 8, 1, 2, 1, 1, 5.5f, 0},
    {"SimpleMorph/SimpleMorph.gltf", 3, 1, 0, 0, 1, 1, 4.0f, 2},
    {"AnimatedMorphSphere/AnimatedMorphSphere.gltf", 1876, 960, 0, 0, 1, 1, 7.2f, 2},
    {"BoxAnimated/BoxAnimated.glb", 320, 254, 0, 0, 1, 2, 3.7083f, 0},
    {"Fox/Fox.glb", 1728, 576, 1, 24, 3, 21, 3.4167f, 0},
    {"LeePerrySmith/LeePerrySmith.glb", 9279, 17684, 0, 0, 0, 0, 0.0f, 0},
    {"RiggedFigure/RiggedFigure.gltf", 370, 256, 1, 19, 1, 57, 1.25f, 0},
    {"static/spot.glb", 2930, 5856, 0, 0, 0, 0, 0.0f, 0},
};

TEST(SceneLoad, BundledAssetsHaveTheManifestCounts) {
  for (const auto& expected : kAssets) {
    SCOPED_TRACE(expected.path);
    const Scene scene = load(locshade::testing::asset(expected.path));
    std::size_t vertices = 0, triangles = 0;
    for (const auto& mesh : scene.meshes) {
      for (const auto& p : mesh.primitives) {
        vertices += p.vertexCount();
        triangles += p.triangleCount();
        EXPECT_EQ(p.normals.size(), p.vertexCount());
        EXPECT_EQ(p.baseColors.size(), p.vertexCount());
      }
    }
    EXPECT_EQ(vertices, expected.vertices);
    EXPECT_EQ(triangles, expected.triangles);
    ASSERT_EQ(scene.skins.size(), expected.skins);
    if (expected.skins > 0) {
      EXPECT_EQ(scene.skins[0].joints.size(), expected.joints);
    }
    ASSERT_EQ(scene.animations.size(), expected.animations);
    if (expected.animations > 0) {
      EXPECT_EQ(scene.animations[0].channels.size(), expected.channels);
      EXPECT_NEAR(scene.animations[0].duration, expected.duration, 1e-3);
    }
    EXPECT_EQ(scene.meshes.at(0).primitives.at(0).targets.size(), expected.morphTargets);
    EXPECT_FALSE(scene.instances.empty());
    EXPECT_EQ(scene.source, locshade::testing::asset(expected.path));
  }
}

TEST(SceneLoad, CesiumManWeightsAreRenormalised) {
  const Scene scene = load(locshade::testing::asset("CesiumMan/CesiumMan.gltf"));
  const auto& p = scene.meshes.at(0).primitives.at(0);
  ASSERT_TRUE(p.isSkinned());
  ASSERT_EQ(p.weights.size(), p.vertexCount());
  for (std::size_t i = 0; i < p.weights.size(); ++i) {
    const glm::vec4 w = p.weights[i];
    ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0, 1e-6) << "vertex " << i;
    for (int k = 0; k < 4; ++k) ASSERT_LT(p.joints[i][k], scene.skins[0].joints.size());
  }
}

TEST(SceneLoad, CesiumManTextureColoursTheVertices) {
  const Scene scene = load(locshade::testing::asset("CesiumMan/CesiumMan.gltf"));
  const auto& p = scene.meshes.at(0).primitives.at(0);
  ASSERT_EQ(p.uvs.size(), p.vertexCount());
  float lo = 1.0f, hi = 0.0f;
  for (const auto& c : p.baseColors) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(c[k], 0.0f);
      ASSERT_LE(c[k], 1.0f);
    }
    lo = std::min(lo, c.r);
    hi = std::max(hi, c.r);
  }
  EXPECT_GT(hi - lo, 0.2f);  // sampled from the texture, not one flat factor
}

TEST(SceneLoad, BaseColourFactorAloneWithoutTexture) {
  const Scene scene = load(locshade::testing::asset("RiggedSimple/RiggedSimple.glb"));
  const auto& p = scene.meshes.at(0).primitives.at(0);
  ASSERT_GE(p.material, 0);
  const glm::vec4 factor = scene.materials.at(static_cast<std::size_t>(p.material)).baseColorFactor;
  EXPECT_NEAR(factor.g, 0.64f, 1e-6);
  for (const auto& c : p.baseColors) EXPECT_EQ(c, factor);
}

TEST(SceneLoad, NormalsAreUnitLength) {
  const Scene scene = load(locshade::testing::asset("static/spot.glb"));
  for (const auto& n : scene.meshes.at(0).primitives.at(0).normals) {
    ASSERT_NEAR(glm::length(n), 1.0f, 1e-5);
  }
}

TEST(SceneLoad, SimpleMorphHasTargetsAndWeights) {
  const Scene scene = load(locshade::testing::asset("SimpleMorph/SimpleMorph.gltf"));
  const auto& mesh = scene.meshes.at(0);
  ASSERT_EQ(mesh.defaultWeights.size(), 2u);
  const auto& p = mesh.primitives.at(0);
  ASSERT_EQ(p.targets.size(), 2u);
  EXPECT_EQ(p.targets[0].positionDeltas.size(), 3u);
  const auto& sampler = scene.animations.at(0).samplers.at(0);
  EXPECT_EQ(sampler.components, 2);
  EXPECT_EQ(sampler.values.size(), sampler.input.size() * 2);
  EXPECT_EQ(scene.animations[0].channels.at(0).path, locshade::scene::Channel::Path::Weights);
}

// ---- geometry from hand-written files -------------------------------------

TEST(SceneLoad, TriangleLoadsWithComputedNormals) {
  const auto file = writeGltf(locshade::testing::tempDir(), triangleBuilder().gltf());
  const Scene scene = load(file);
  ASSERT_EQ(scene.instances.size(), 1u);
  const auto& p = scene.primitive(scene.instances[0]);
  EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 1, 2}));
  for (const auto& n : p.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
  for (const auto& c : p.baseColors) EXPECT_EQ(c, glm::vec4(1.0f));
  EXPECT_TRUE(p.uvs.empty());
  EXPECT_EQ(p.material, -1);
}

TEST(SceneLoad, NonIndexedExpandsAndNonTrianglesAreSkipped) {
  GltfBuilder b = triangleBuilder();
  b.doc()["meshes"][0]["primitives"] = {{{"attributes", {{"POSITION", 0}}}},
                                        {{"attributes", {{"POSITION", 0}}}, {"mode", 1}}};
  const Scene scene = load(writeGltf(locshade::testing::tempDir(), b.gltf()));
  ASSERT_EQ(scene.meshes.at(0).primitives.size(), 1u);
  EXPECT_EQ(scene.meshes[0].primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(scene.instances.size(), 1u);
}

TEST(SceneLoad, InstancesFollowDepthFirstNodeOrder) {
  GltfBuilder b = triangleBuilder();
  // 0 -> {1 -> {3}, 2}; meshes on 3, 2 and 0: order 0, 3, 2.
  b.doc()["nodes"] = {{{"mesh", 0}, {"children", {1, 2}}},
                      {{"children", {3}}},
                      {{"mesh", 0}},
                      {{"mesh", 0}, {"translation", {1, 2, 3}}}};
  const Scene scene = load(writeGltf(locshade::testing::tempDir(), b.gltf()));
  ASSERT_EQ(scene.instances.size(), 3u);
  EXPECT_EQ(scene.instances[0].node, 0);
  EXPECT_EQ(scene.instances[1].node, 3);
  EXPECT_EQ(scene.instances[2].node, 2);
  EXPECT_EQ(scene.nodes[3].parent, 1);
  EXPECT_EQ(scene.nodes[3].translation, glm::vec3(1, 2, 3));
  EXPECT_EQ(scene.roots, std::vector<int>{0});
}

TEST(SceneLoad, SparseAccessorReplacesValues) {
  GltfBuilder b = triangleBuilder();
  const std::vector<std::uint16_t> indices = {1};
  const std::vector<float> values = {5, 6, 7};
  const int iv = b.addView(indices.data(), 2);
  const int vv = b.addView(values.data(), 12);
  b.doc()["accessors"][0]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
      {"values", {{"bufferView", vv}}}};
  const Scene scene = load(writeGltf(locshade::testing::tempDir(), b.gltf()));
  const auto& positions = scene.meshes.at(0).primitives.at(0).positions;
  EXPECT_EQ(positions[0], glm::vec3(0, 0, 0));
  EXPECT_EQ(positions[1], glm::vec3(5, 6, 7));
}

GltfBuilder texturedBuilder(const std::vector<unsigned char>& image) {
  GltfBuilder b = triangleBuilder();
  const std::vector<float> uvs = {0.25f, 0.5f, 0.75f, 0.5f, 0.25f, 0.5f};
  b.addAccessor(uvs, kFloat, "VEC2", 3);
  const int view = b.addView(image.data(), image.size());
  b.doc()["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
  b.doc()["meshes"][0]["primitives"][0]["material"] = 0;
  b.doc()["materials"] = {
      {{"pbrMetallicRoughness",
        {{"baseColorFactor", {1.0, 0.5, 1.0, 1.0}}, {"baseColorTexture", {{"index", 0}}}}}}};
  b.doc()["textures"] = {{{"source", 0}, {"sampler", 0}}};
  b.doc()["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}};
  b.doc()["images"] = {{{"bufferView", view}, {"mimeType", "image/bmp"}}};
  return b;
}

TEST(SceneLoad, BaseColourIsFactorTimesLinearTexel) {
  const Scene scene =
      load(writeGltf(locshade::testing::tempDir(), texturedBuilder(tinyBmp()).gltf()));
  const auto& colors = scene.meshes.at(0).primitives.at(0).baseColors;
  ASSERT_EQ(colors.size(), 3u);
  EXPECT_NEAR(colors[0].r, 1.0f, 1e-6);
  EXPECT_NEAR(colors[0].g, 0.0f, 1e-6);
  EXPECT_NEAR(colors[1].r, 0.0f, 1e-6);
  EXPECT_NEAR(colors[1].b, 0.5029f, 1e-3);
  EXPECT_NEAR(colors[1].a, 1.0f, 1e-6);
}

TEST(SceneLoad, UndecodableImageIsAnError) {
  const std::vector<unsigned char> garbage(64, 0x42);
  expectError(texturedBuilder(garbage).gltf(), "cannot be decoded");
}

TEST(SceneLoad, MissingExternalImageIsAnError) {
  GltfBuilder b = texturedBuilder(tinyBmp());
  b.doc()["images"] = {{{"uri", "missing.png"}}};
  expectError(b.gltf(), "could not be read");
}

TEST(SceneLoad, LightsAndCameras) {
  GltfBuilder b = triangleBuilder();
  b.doc()["extensionsUsed"] = {"KHR_lights_punctual"};
  b.doc()["extensions"]["KHR_lights_punctual"]["lights"] = {
      {{"type", "spot"},
       {"color", {1.0, 0.5, 0.25}},
       {"intensity", 3.0},
       {"range", 10.0},
       {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.5}}}}};
  b.doc()["cameras"] = {
      {{"type", "orthographic"},
       {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}},
      {{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}};
  b.doc()["nodes"] = {{{"mesh", 0}, {"children", {1, 2}}},
                      {{"camera", 1}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
                      {{"camera", 0}}};
  const Scene scene = load(writeGltf(locshade::testing::tempDir(), b.gltf()));
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.lights[0].type, locshade::scene::Light::Type::Spot);
  EXPECT_EQ(scene.lights[0].color, glm::vec3(1.0f, 0.5f, 0.25f));
  EXPECT_FLOAT_EQ(scene.lights[0].outerConeAngle, 0.5f);
  ASSERT_EQ(scene.cameras.size(), 1u);  // the orthographic one is skipped
  EXPECT_FLOAT_EQ(scene.cameras[0].yfov, 0.8f);
  EXPECT_EQ(scene.nodes[1].camera, 0);
  EXPECT_EQ(scene.nodes[1].light, 0);
  EXPECT_EQ(scene.nodes[2].camera, -1);
}

TEST(SceneLoad, SkinWeightsRenormaliseAndZeroSumGoesToJointZero) {
  const std::vector<std::uint8_t> joints = {0, 1, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  const std::vector<float> weights = {2, 2, 0, 0, 0, 0, 0, 0, 0.5f, 0, 0, 0};
  const Scene scene =
      load(writeGltf(locshade::testing::tempDir(), skinnedBuilder(joints, weights).gltf()));
  const auto& p = scene.meshes.at(0).primitives.at(0);
  EXPECT_EQ(p.weights[0], glm::vec4(0.5f, 0.5f, 0, 0));
  EXPECT_EQ(p.weights[1], glm::vec4(1, 0, 0, 0));
  EXPECT_EQ(p.weights[2], glm::vec4(1, 0, 0, 0));
  EXPECT_EQ(p.joints[2], glm::uvec4(1));
  ASSERT_EQ(scene.skins.at(0).inverseBind.size(), 2u);
  EXPECT_EQ(scene.skins[0].inverseBind[1], glm::mat4(1.0f));
}

TEST(SceneLoad, JointBeyondTheSkinIsAnError) {
  const std::vector<std::uint8_t> joints = {0, 1, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0};
  const std::vector<float> weights(12, 0.25f);
  expectError(skinnedBuilder(joints, weights).gltf(), "uses joint 2 but skin 0 has 2 joints");
}

// A translation animation of node 0 with the given times (`keys` output
// elements, one per time when 0).
json animated(const std::vector<float>& times, const char* interpolation = "LINEAR",
              std::size_t keys = 0) {
  GltfBuilder b = triangleBuilder();
  const std::size_t count = keys != 0 ? keys : times.size();
  b.addTranslationAnimation(times, std::vector<float>(count * 3, 1.0f), interpolation);
  return b.gltf();
}

TEST(SceneLoad, AnimationDecodes) {
  const Scene scene = load(writeGltf(locshade::testing::tempDir(), animated({0.0f, 0.5f, 1.5f})));
  ASSERT_EQ(scene.animations.size(), 1u);
  const auto& s = scene.animations[0].samplers.at(0);
  EXPECT_EQ(s.components, 3);
  EXPECT_EQ(s.values.size(), 9u);
  EXPECT_FLOAT_EQ(scene.animations[0].duration, 1.5f);
}

TEST(SceneLoad, CubicSplineOutputNeedsThreeElementsPerKey) {
  const auto file = writeGltf(locshade::testing::tempDir(), animated({0, 1}, "CUBICSPLINE", 6));
  EXPECT_EQ(load(file).animations.at(0).samplers.at(0).values.size(), 18u);
  expectError(animated({0, 1}, "CUBICSPLINE", 2), "does not match 2 keys x 3");
}

// Sampling through the loader: a glTF written here with one translation
// channel per interpolation, checked against hand-computed values at frames
// of a 24 fps replay (frame f = time f / 24), including the held ends.
json sampledAnimation(const char* interpolation, const std::vector<float>& values) {
  GltfBuilder b = triangleBuilder();
  b.addTranslationAnimation({0.0f, 1.0f}, values, interpolation);
  return b.gltf();
}

double translationXAt(const Scene& scene, int frame) {
  const locshade::scene::Pose pose =
      locshade::scene::evaluatePose(scene, 0, locshade::scene::frameTime(frame, 24.0));
  return pose.local[0][3][0];
}

TEST(SceneLoad, SampledAnimationMatchesHandComputedValues) {
  const auto dir = locshade::testing::tempDir();
  // LINEAR from x = 0 at t = 0 to x = 2 at t = 1: x(t) = 2t.
  const Scene linear =
      load(writeGltf(dir, sampledAnimation("LINEAR", {0, 0, 0, 2, 0, 0}), "linear.gltf"));
  EXPECT_NEAR(translationXAt(linear, 6), 0.5, 1e-6);   // t = 0.25
  EXPECT_NEAR(translationXAt(linear, 12), 1.0, 1e-6);  // t = 0.5
  EXPECT_NEAR(translationXAt(linear, 48), 2.0, 1e-6);  // held after the last key
  // STEP: the value of the key at or before t.
  const Scene step =
      load(writeGltf(dir, sampledAnimation("STEP", {0, 0, 0, 2, 0, 0}), "step.gltf"));
  EXPECT_NEAR(translationXAt(step, 23), 0.0, 1e-6);
  EXPECT_NEAR(translationXAt(step, 24), 2.0, 1e-6);
  // CUBICSPLINE with (in-tangent, value, out-tangent) per key: p0 = 0,
  // m0 = 3, p1 = 1, m1 = 0, td = 1: p(s) = (2s^3 - 3s^2 + 1) p0 + (s^3 - 2s^2 + s) m0
  //   + (-2s^3 + 3s^2) p1 + (s^3 - s^2) m1; at s = 0.5: 0.375 + 0.5 = 0.875.
  const Scene cubic = load(writeGltf(
      dir, sampledAnimation("CUBICSPLINE", {9, 9, 9, 0, 0, 0, 3, 0, 0, 0, 0, 0, 1, 0, 0, 9, 9, 9}),
      "cubic.gltf"));
  EXPECT_NEAR(translationXAt(cubic, 12), 0.875, 1e-6);
  EXPECT_NEAR(translationXAt(cubic, 6),
              0.25 * 0.25 * 0.25 * -2 + 3 * 0.0625 + 3 * (0.015625 - 0.125 + 0.25), 1e-6);
  EXPECT_NEAR(translationXAt(cubic, 0), 0.0, 1e-6);
}

// ---- containment -----------------------------------------------------------

// Writes an external-buffer triangle glTF into `dir` whose buffer URI is `uri`.
fs::path externalBufferGltf(const fs::path& dir, const std::string& uri) {
  GltfBuilder b = triangleBuilder();
  return writeGltf(dir, b.gltf(uri));
}

void writeBin(const fs::path& path) {
  writeBytes(path, triangleBuilder().bytes());
}

TEST(SceneLoad, ExternalBufferInsideTheFolderLoads) {
  const auto dir = locshade::testing::tempDir();
  fs::create_directories(dir / "sub dir");
  writeBin(dir / "sub dir" / "data.bin");
  EXPECT_EQ(load(externalBufferGltf(dir, "sub%20dir/data.bin")).instances.size(), 1u);
}

TEST(SceneLoad, UrisOutsideTheFolderAreRefused) {
  const struct {
    const char* uri;
    const char* why;
  } cases[] = {
      {"../../etc/passwd", "escapes the asset folder"},
      {"/etc/passwd", "is an absolute path"},
      {"%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "escapes the asset folder"},
      {"%2Fetc%2Fpasswd", "is an absolute path"},
      {"file:///etc/passwd", "has a URI scheme"},
      {"sub/../../x.bin", "escapes the asset folder"},
      {".", "is not a regular file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.uri);
    const auto dir = locshade::testing::tempDir();
    const std::string message = loadError(externalBufferGltf(dir, c.uri));
    EXPECT_NE(message.find("refused"), std::string::npos) << message;
    EXPECT_NE(message.find(c.why), std::string::npos) << message;
  }
}

TEST(SceneLoad, SymlinkPointingOutIsRefused) {
  const auto root = locshade::testing::tempDir();
  fs::create_directories(root / "asset");
  fs::create_directories(root / "outside");
  writeBin(root / "outside" / "secret.bin");  // the right size: only containment stops it
  fs::create_symlink("../outside/secret.bin", root / "asset" / "link.bin");
  const std::string message = loadError(externalBufferGltf(root / "asset", "link.bin"));
  EXPECT_NE(message.find("resolves outside the asset folder"), std::string::npos) << message;
  // A symlink that stays inside is fine.
  writeBin(root / "asset" / "real.bin");
  fs::create_symlink("real.bin", root / "asset" / "inside.bin");
  EXPECT_NO_THROW(load(externalBufferGltf(root / "asset", "inside.bin")));
}

// ---- loadFromMemory ----------------------------------------------------------

std::vector<unsigned char> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SceneLoad, FromMemoryMatchesLoadingTheFile) {
  for (const char* path : {"BoxAnimated/BoxAnimated.glb", "SimpleSkin/SimpleSkin.gltf"}) {
    SCOPED_TRACE(path);
    const Scene fromFile = load(locshade::testing::asset(path));
    const Scene fromMemory =
        locshade::scene::loadFromMemory(readBytes(locshade::testing::asset(path)), "mem.glb");
    EXPECT_EQ(fromMemory.source, fs::path("mem.glb"));
    ASSERT_EQ(fromMemory.meshes.size(), fromFile.meshes.size());
    for (std::size_t m = 0; m < fromFile.meshes.size(); ++m) {
      ASSERT_EQ(fromMemory.meshes[m].primitives.size(), fromFile.meshes[m].primitives.size());
      for (std::size_t p = 0; p < fromFile.meshes[m].primitives.size(); ++p) {
        EXPECT_EQ(fromMemory.meshes[m].primitives[p].positions,
                  fromFile.meshes[m].primitives[p].positions);
        EXPECT_EQ(fromMemory.meshes[m].primitives[p].indices,
                  fromFile.meshes[m].primitives[p].indices);
      }
    }
    EXPECT_EQ(fromMemory.instances.size(), fromFile.instances.size());
    EXPECT_EQ(fromMemory.animations.size(), fromFile.animations.size());
  }
}

TEST(SceneLoad, FromMemoryResolvesUrisOnlyInItsFolder) {
  const auto dir = locshade::testing::tempDir();
  writeBin(dir / "data.bin");
  const std::string text = triangleBuilder().gltf("data.bin").dump();
  const std::vector<unsigned char> bytes(text.begin(), text.end());
  EXPECT_EQ(locshade::scene::loadFromMemory(bytes, "mem.gltf", dir).instances.size(), 1u);
  try {
    locshade::scene::loadFromMemory(bytes, "mem.gltf");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.kind(), Error::Kind::InvalidInput);
    EXPECT_NE(message.find("mem.gltf"), std::string::npos) << message;
    EXPECT_NE(message.find("no asset folder"), std::string::npos) << message;
  }
}

TEST(SceneLoad, MissingMainFileIsARuntimeError) {
  try {
    load(locshade::testing::tempDir() / "absent.gltf");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::Runtime);
    EXPECT_NE(std::string(e.what()).find("absent.gltf"), std::string::npos);
  }
}

// ---- malformed files -------------------------------------------------------

TEST(SceneLoad, TruncatedJsonIsAnError) {
  const std::string text = triangleBuilder().gltf().dump();
  const auto file =
      writeText(locshade::testing::tempDir() / "model.gltf", text.substr(0, text.size() / 2));
  EXPECT_NE(loadError(file).find("parse error"), std::string::npos) << loadError(file);
}

TEST(SceneLoad, DeepNestingIsRefusedBeforeParsing) {
  json doc = triangleBuilder().gltf();
  std::string text = doc.dump();
  text.insert(text.size() - 1,
              ",\"extras\":" + std::string(100000, '[') + std::string(100000, ']'));
  const auto file = writeText(locshade::testing::tempDir() / "model.gltf", text);
  EXPECT_NE(loadError(file).find("nesting deeper"), std::string::npos) << loadError(file);
}

TEST(SceneLoad, HugeAccessorCountOverrunsItsView) {
  json doc = triangleBuilder().gltf();
  doc["accessors"][0]["count"] = std::uint64_t{1} << 62;
  expectError(doc, "count 4611686018427387904 at byteOffset 0 (stride 12) overruns bufferView 0");
}

// Found by fuzzing (tests/fuzz/crashes/gltf/oom-zero-filled-accessors.gltf):
// accessors without a bufferView read as zeros, so 541 bytes asked for ~8 GiB.
TEST(SceneLoad, ZeroFilledAccessorsOverTheTotalCapAreAnError) {
  constexpr std::size_t kCount = 44739240;  // VEC3: 134217720 values, just under the cap
  static_assert(kCount * 3 <= locshade::scene::kMaxAccessorValues);
  json doc = {{"asset", {{"version", "2.0"}}}};
  for (int i = 0; i < 4; ++i) {
    doc["accessors"].push_back({{"componentType", kFloat}, {"count", kCount}, {"type", "VEC3"}});
    doc["meshes"].push_back({{"primitives", {{{"attributes", {{"POSITION", i}}}}}}});
    doc["nodes"].push_back({{"mesh", i}});
  }
  doc["scenes"] = {{{"nodes", {0, 1, 2, 3}}}};
  expectError(doc, "accessors[1]: count 44739240: the accessors without a bufferView declare over");
}

TEST(SceneLoad, BufferViewBeyondItsBufferIsAnError) {
  json doc = triangleBuilder().gltf();
  doc["bufferViews"][0]["byteLength"] = 4096;
  expectError(doc, "overruns buffers[0]");
}

TEST(SceneLoad, MissingAccessorReferenceIsAnError) {
  json doc = triangleBuilder().gltf();
  doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
  expectError(doc, "attributes.POSITION: 7 is not a valid index into accessors");
}

TEST(SceneLoad, IndexBeyondTheVerticesIsAnError) {
  expectError(triangleBuilder(kTriangle, {0, 1, 3}).gltf(), "not below the vertex count 3");
}

TEST(SceneLoad, PartialTriangleIsAnError) {
  expectError(triangleBuilder(kTriangle, {0, 1, 2, 0}).gltf(), "partial triangle");
}

TEST(SceneLoad, NodeCycleIsAnError) {
  json doc = triangleBuilder().gltf();
  doc["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {2}}}, {{"children", {0}}}};
  expectError(doc, "cycle");
}

TEST(SceneLoad, SelfChildAndTwoParentsAreErrors) {
  json doc = triangleBuilder().gltf();
  doc["nodes"] = {{{"mesh", 0}, {"children", {0}}}};
  expectError(doc, "node 0 is its own child");
  doc["nodes"] = {{{"mesh", 0}, {"children", {2}}}, {{"children", {2}}}, json::object()};
  expectError(doc, "node 2 has two parents");
}

TEST(SceneLoad, NonIncreasingAnimationTimesAreAnError) {
  expectError(animated({0.0f, 1.0f, 1.0f}), "not strictly increasing");
}

TEST(SceneLoad, NanPositionIsAnError) {
  std::vector<float> positions = kTriangle;
  positions[4] = std::numeric_limits<float>::quiet_NaN();
  expectError(triangleBuilder(positions).gltf(), "value 4 is nan, not finite");
}

TEST(SceneLoad, SparseIndicesMustIncrease) {
  GltfBuilder b = triangleBuilder();
  const std::vector<std::uint16_t> indices = {2, 1};
  const std::vector<float> values(6, 1.0f);
  const int iv = b.addView(indices.data(), 4);
  const int vv = b.addView(values.data(), 24);
  b.doc()["accessors"][0]["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
      {"values", {{"bufferView", vv}}}};
  expectError(b.gltf(), "not above the previous index");
}

TEST(SceneLoad, BadReferencesAreErrors) {
  json doc = triangleBuilder().gltf();
  doc["nodes"][0]["mesh"] = 3;
  expectError(doc, "nodes[0].mesh: 3 is not a valid index into meshes");
  doc = triangleBuilder().gltf();
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  expectError(doc, "material: 0 is not a valid index into materials");
  doc = triangleBuilder().gltf();
  doc["scene"] = 2;
  expectError(doc, "scene: 2 is not a valid index into scenes");
}

}  // namespace
