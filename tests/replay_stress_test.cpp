// Numerical and size stress through the whole edit pipeline: strokes whose
// region is the whole mesh, a zero band, a keyframe at every frame of a
// 240-frame shot, ten thousand strokes on one keyframe, a 1M-vertex mesh.
// Every case must give finite offsets (the finite checks after each GPU pass
// run in tests) and meet its constraints, or fail with a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"
#include "session/editor.h"
#include "session/shot.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade::replay {
namespace {

using session::Editor;
using session::resolveShot;
using session::Shot;
using session::StrokeRecord;

class StressTest : public testing::GpuTest {};

render::RenderSettings tiny() {
  render::RenderSettings s;
  s.width = 32;
  s.height = 18;
  return s;
}

void expectFinite(const std::vector<float>& offsets) {
  for (std::size_t v = 0; v < offsets.size(); ++v)
    ASSERT_TRUE(std::isfinite(offsets[v])) << "vertex " << v;
}

// Runs every stroke of `json` on `scene`; returns the records.
std::vector<StrokeRecord> applyAll(gpu::Context& context, const std::string& json,
                                   const scene::Scene& scene,
                                   std::vector<float>* lastKeyOffsets = nullptr) {
  const edit::StrokeLog log = edit::parseStrokeLog(json, "stress.json");
  const Shot shot = resolveShot(log, scene, 16.0 / 9.0);
  render::Renderer renderer(context, scene, tiny());
  session::EditorSettings options;
  Editor editor(context, renderer, shot, options);
  for (std::size_t i = 0; i < log.strokes.size(); ++i) editor.check(log.strokes[i], i);
  std::vector<StrokeRecord> records;
  for (std::size_t i = 0; i < log.strokes.size(); ++i)
    records.push_back(editor.apply(log.strokes[i], i));
  if (lastKeyOffsets) *lastKeyOffsets = editor.keyframeOffsets(0, editor.keyframes().size() - 1);
  // And the frames still render.
  const scene::Pose pose = shot.poseAt(0);
  render::FrameState state = shot.frameState(0, pose);
  state.offsets = editor.offsetsAt(0);
  renderer.render(state);
  return records;
}

// A radius far larger than the mesh: every vertex is in C and D. A light
// brush then has no boundary inside the mesh, which is a clear error; the
// intensity brush covers the whole mesh.
TEST_F(StressTest, RadiusLargerThanTheMesh) {
  const scene::Scene spot = scene::load(testing::asset("static/spot.glb"));
  std::vector<float> offsets;
  const auto records =
      applyAll(context(),
               R"({"locshade":1,"units":"diagonal","strokes":[{"frame":0,"brush":"intensity",)"
               R"("magnitude":0.2,"radius":5,"samples":[{"vertex":10}]}]})",
               spot, &offsets);
  EXPECT_EQ(records[0].cVertices, 2930u);
  expectFinite(offsets);
  try {
    applyAll(context(),
             R"({"locshade":1,"units":"diagonal","strokes":[{"frame":0,"brush":"dark","radius":5,)"
             R"("samples":[{"vertex":10}]}]})",
             spot);
    ADD_FAILURE() << "a stroke with no boundary on the mesh was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("strokes[0]"), std::string::npos) << e.what();
  }
}

// band 0: D = C, the boundary constraints alone pin the function.
TEST_F(StressTest, ZeroBand) {
  const scene::Scene spot = scene::load(testing::asset("static/spot.glb"));
  std::vector<float> offsets;
  const auto records =
      applyAll(context(),
               R"({"locshade":1,"units":"diagonal","lights":[{"type":"directional",)"
               R"("direction":[0.6,-0.5,-0.6]}],"strokes":[{"frame":0,"brush":"dark",)"
               R"("radius":0.1,"band":0,"samples":[{"vertex":100},{"vertex":140}]}]})",
               spot, &offsets);
  EXPECT_EQ(records[0].cVertices, records[0].dVertices);
  EXPECT_LE(records[0].residual, 1e-6);
  expectFinite(offsets);
}

// A keyframe at every frame of a 240-frame shot (CesiumMan's 2 s walk at
// 120 fps gives 241 frames).
TEST_F(StressTest, KeyframeAtEveryFrame) {
  const scene::Scene man = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  std::string json = R"({"locshade":1,"fps":120,"units":"diagonal","strokes":[)";
  for (int f = 0; f < 240; ++f)
    json += std::string(f ? "," : "") + R"({"frame":)" + std::to_string(f) +
            R"(,"brush":"intensity","magnitude":0.01,"radius":0.05,"samples":[{"vertex":)" +
            std::to_string(100 + 10 * f) + "}]}";
  json += "]}";
  std::vector<float> offsets;
  const auto records = applyAll(context(), json, man, &offsets);
  EXPECT_EQ(records.size(), 240u);
  expectFinite(offsets);
}

// Ten thousand strokes on one keyframe run in bounded memory (each stroke's
// scratch is released; GPU memory is one offset buffer per keyframe).
TEST_F(StressTest, TenThousandStrokesOnOneKeyframe) {
  const scene::Scene spot = scene::load(testing::asset("static/spot.glb"));
  std::string json = R"({"locshade":1,"units":"diagonal","strokes":[)";
  for (int i = 0; i < 10000; ++i)
    json += std::string(i ? "," : "") +
            R"({"frame":0,"brush":"intensity","magnitude":0.001,"radius":0.01,)" +
            R"("samples":[{"vertex":)" + std::to_string((i * 7) % 2930) + "}]}";
  json += "]}";
  std::vector<float> offsets;
  const auto records = applyAll(context(), json, spot, &offsets);
  EXPECT_EQ(records.size(), 10000u);
  expectFinite(offsets);
}

// A 1M-vertex mesh (a 1000 x 1000 grid, 2M triangles): every buffer stays
// under maxStorageBufferRange (the largest, the shading terms, is 32 MB), a
// stroke edits it and a frame renders.
TEST_F(StressTest, MillionVertexMesh) {
  constexpr std::uint32_t n = 1000;
  scene::Scene scene;
  scene.nodes.resize(1);
  scene.nodes[0].mesh = 0;
  scene.roots = {0};
  scene.meshes.resize(1);
  scene::Primitive& prim = scene.meshes[0].primitives.emplace_back();
  for (std::uint32_t y = 0; y < n; ++y)
    for (std::uint32_t x = 0; x < n; ++x) {
      const float u = float(x) / float(n - 1), v = float(y) / float(n - 1);
      prim.positions.emplace_back(u, v, 0.2f * std::sin(6.0f * u) * std::cos(5.0f * v));
      prim.normals.emplace_back(0.0f, 0.0f, 1.0f);
      prim.baseColors.emplace_back(1.0f);
    }
  for (std::uint32_t y = 0; y + 1 < n; ++y)
    for (std::uint32_t x = 0; x + 1 < n; ++x) {
      const std::uint32_t a = y * n + x;
      prim.indices.insert(prim.indices.end(), {a, a + 1, a + n, a + 1, a + n + 1, a + n});
    }
  scene.instances.push_back({0, 0, 0});
  ASSERT_LE(sizeof(float) * 2 * 4 * prim.vertexCount(), context().info().maxStorageBufferRange);
  std::vector<float> offsets;
  const auto records =
      applyAll(context(),
               R"({"locshade":1,"lights":[{"type":"directional","direction":[0.3,-0.2,-1]}],)"
               R"("strokes":[{"frame":0,"brush":"intensity","magnitude":-0.5,"radius":0.02,)"
               R"("samples":[{"vertex":500500}]}]})",
               scene, &offsets);
  EXPECT_GT(records[0].cVertices, 500u);
  EXPECT_LT(records[0].cVertices,
            2000u);  // about pi * 20^2 grid cells, less on the slopes: local work
  ASSERT_EQ(offsets.size(), std::size_t{n} * n);
  expectFinite(offsets);
  EXPECT_LT(offsets[500500], -0.4f);
  EXPECT_EQ(offsets[0], 0.0f);
}

}  // namespace
}  // namespace locshade::replay
