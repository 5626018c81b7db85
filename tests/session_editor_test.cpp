// The paint edits of paper sections 3.2-3.5 on real meshes: GPU passes
// against their fp64 CPU twins, the invariants of eq. 5, keyframe blending,
// smoothing, and the region fidelity of the sample strokes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"
#include "session/editor.h"
#include "session/shot.h"
#include "shaders/layout.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade::session {
namespace {

// Everything one editor needs, built from a log text and an asset.
struct Rig {
  edit::StrokeLog log;
  scene::Scene scene;
  Shot shot;
  render::Renderer renderer;
  EditorSettings options;
  Editor editor;

  Rig(gpu::Context& context, const std::string& json, const std::string& asset, bool cpu = false)
      : Rig(context, json, asset, withCpu(cpu)) {}
  Rig(gpu::Context& context, const std::string& json, const std::string& asset,
      const EditorSettings& settings)
      : log(edit::parseStrokeLog(json, "test.json")),
        scene(scene::load(testing::asset(asset))),
        shot(resolveShot(log, scene, 16.0 / 9.0)),
        renderer(context, scene, smallImage()),
        options(settings),
        editor(context, renderer, shot, options) {
    for (std::size_t i = 0; i < log.strokes.size(); ++i) editor.check(log.strokes[i], i);
  }
  static render::RenderSettings smallImage() {
    render::RenderSettings s;
    s.width = 64;
    s.height = 36;
    return s;
  }
  StrokeRecord apply(std::size_t i) { return editor.apply(log.strokes[i], i); }
  static EditorSettings withCpu(bool cpu) {
    EditorSettings o;
    o.cpuReference = cpu;
    return o;
  }
};

// spot (a unit-scale closed mesh) with a default camera and light.
std::string spotLog(const std::string& strokes, bool refine = true) {
  return std::string(R"({"locshade":1,"units":"diagonal","refine":)") +
         (refine ? "true" : "false") +
         R"(,"lights":[{"type":"directional","direction":[0.6,-0.5,-0.6]}],"strokes":[)" + strokes +
         "]}";
}

class EditorTest : public testing::GpuTest {};

// GPU fp32 RBF evaluation against the fp64 reference on the same constraints
// (refinement off, so both paths solve the same system once): max |delta o|
// <= 1e-5 on a scene whose offsets are O(1).
TEST_F(EditorTest, RbfEvaluationMatchesFp64Reference) {
  const std::string json = spotLog(
      R"({"frame":0,"brush":"dark","radius":0.08,"band":0.05,"samples":[{"vertex":100},{"vertex":900}]})",
      false);
  Rig gpu(context(), json, "static/spot.glb");
  Rig cpu(context(), json, "static/spot.glb", true);
  const StrokeRecord a = gpu.apply(0);
  const StrokeRecord b = cpu.apply(0);
  ASSERT_GT(a.constraints, 10u);
  EXPECT_EQ(a.constraints, b.constraints);
  const std::vector<float> og = gpu.editor.keyframeOffsets(0, 0);
  const std::vector<float> oc = cpu.editor.keyframeOffsets(0, 0);
  ASSERT_EQ(og.size(), oc.size());
  double maxError = 0.0, maxOffset = 0.0;
  for (std::size_t v = 0; v < og.size(); ++v) {
    maxError = std::max(maxError, std::abs(double(og[v]) - double(oc[v])));
    maxOffset = std::max(maxOffset, std::abs(double(oc[v])));
  }
  EXPECT_GT(maxOffset, 0.05);  // the stroke did something
  EXPECT_LE(maxError, 1e-5);
}

TEST_F(EditorTest, IntensityAndSmoothingMatchFp64Reference) {
  const std::string json = spotLog(
      R"({"frame":0,"brush":"intensity","magnitude":0.5,"radius":0.1,"samples":[{"vertex":300}]},)"
      R"({"frame":0,"brush":"smooth","radius":0.12,"strength":0.7,"iterations":5,"samples":[{"vertex":300}]})");
  Rig gpu(context(), json, "static/spot.glb");
  Rig cpu(context(), json, "static/spot.glb", true);
  for (std::size_t i = 0; i < 2; ++i) {
    gpu.apply(i);
    cpu.apply(i);
    const std::vector<float> og = gpu.editor.keyframeOffsets(0, 0);
    const std::vector<float> oc = cpu.editor.keyframeOffsets(0, 0);
    double maxError = 0.0;
    for (std::size_t v = 0; v < og.size(); ++v)
      maxError = std::max(maxError, std::abs(double(og[v]) - double(oc[v])));
    EXPECT_LE(maxError, 1e-6) << "after stroke " << i;
  }
}

// Eq. 5: outside D the offset is exactly the previous one, bit for bit.
TEST_F(EditorTest, VerticesOutsideRegionKeepTheirOffsetBitForBit) {
  const std::string json = spotLog(
      R"({"frame":0,"brush":"intensity","magnitude":0.3,"radius":0.3,"samples":[{"vertex":100}]},)"
      R"({"frame":0,"brush":"dark","radius":0.06,"band":0.04,"samples":[{"vertex":100},{"vertex":140}]},)"
      R"({"frame":0,"brush":"smooth","radius":0.05,"iterations":3,"samples":[{"vertex":100},{"vertex":140}]})");
  Rig s(context(), json, "static/spot.glb");
  s.apply(0);
  for (std::size_t i = 1; i < 3; ++i) {
    const std::vector<float> before = s.editor.keyframeOffsets(0, 0);
    s.apply(i);
    const std::vector<float> after = s.editor.keyframeOffsets(0, 0);
    const std::set<std::uint32_t> region(s.editor.lastRegion().begin(),
                                         s.editor.lastRegion().end());
    ASSERT_FALSE(region.empty());
    std::size_t changedInside = 0;
    for (std::size_t v = 0; v < before.size(); ++v) {
      if (region.count(static_cast<std::uint32_t>(v))) {
        changedInside += before[v] != after[v];
        continue;
      }
      ASSERT_EQ(std::memcmp(&before[v], &after[v], sizeof(float)), 0)
          << "vertex " << v << " stroke " << i;
    }
    EXPECT_GT(changedInside, 0u) << "stroke " << i;
  }
}

// Section 3.2: a frame between keyframes is the linear blend of the two.
TEST_F(EditorTest, MidFrameIsLinearBlendOfKeyframes) {
  const std::string json =
      R"({"locshade":1,"units":"diagonal","strokes":[)"
      R"({"frame":0,"brush":"intensity","magnitude":0.4,"radius":0.1,"samples":[{"vertex":500}]},)"
      R"({"frame":40,"brush":"intensity","magnitude":-0.3,"radius":0.1,"samples":[{"vertex":900}]}]})";
  Rig s(context(), json, "CesiumMan/CesiumMan.gltf");
  s.apply(0);
  s.apply(1);
  ASSERT_EQ(s.editor.keyframes(), (std::vector<int>{0, 40}));
  const std::vector<float> k0 = s.editor.keyframeOffsets(0, 0);
  const std::vector<float> k1 = s.editor.keyframeOffsets(0, 1);
  // Keyframe 40 was seeded from keyframe 0 (the only one at that point).
  EXPECT_FLOAT_EQ(k1[500], k0[500]);
  // Frames between keyframes bind both keyframes with the frame's weight
  // (the raster pass mixes them; render_test checks that against fp64).
  for (int frame : {10, 20, 30}) {
    const auto bindings = s.editor.offsetsAt(frame);
    ASSERT_EQ(bindings.size(), 1u);
    const double t = frame / 40.0;
    EXPECT_EQ(bindings[0].weight, static_cast<float>(t));
    ASSERT_NE(bindings[0].next, nullptr);
    double maxError = 0.0;
    for (std::size_t v = 0; v < k0.size(); ++v)
      maxError =
          std::max(maxError, std::abs(bindings[0].slotValue(static_cast<std::uint32_t>(v), 0) -
                                      ((1 - t) * k0[v] + t * k1[v])));
    EXPECT_LE(maxError, 1e-6) << "frame " << frame;
    for (std::uint32_t slot = 1; slot < gpu::layout::kOffsetSlots; ++slot)
      EXPECT_EQ(bindings[0].slotValue(0, slot), 0.0) << "unedited slot " << slot;
  }
  // Held before the first and after the last keyframe: that keyframe alone.
  const auto after = s.editor.offsetsAt(80);
  EXPECT_EQ(after[0].next, nullptr);
  EXPECT_EQ(after[0].buffer->as<float>().data(), s.editor.offsets().keys(0, 1).as<float>().data());
  const auto before = s.editor.offsetsAt(0);
  EXPECT_EQ(before[0].next, nullptr);
}

// A keyframe between two others starts from their blend (spec "Keyframe
// seeding"), made by shaders/blend.comp: against the fp64 blend, 1e-6 (fp32
// mix of offsets of O(1)), outside the new stroke's own region.
TEST_F(EditorTest, SeededKeyframeIsTheFp64BlendOfItsNeighbours) {
  const std::string json =
      R"({"locshade":1,"units":"diagonal","strokes":[)"
      R"({"frame":0,"brush":"intensity","magnitude":0.4,"radius":0.1,"samples":[{"vertex":500}]},)"
      R"({"frame":40,"brush":"intensity","magnitude":-0.3,"radius":0.1,"samples":[{"vertex":900}]},)"
      R"({"frame":10,"brush":"intensity","magnitude":0.2,"radius":0.05,"samples":[{"vertex":2000}]}]})";
  Rig s(context(), json, "CesiumMan/CesiumMan.gltf");
  s.apply(0);
  s.apply(1);
  const std::vector<float> k0 = s.editor.keyframeOffsets(0, 0);
  const std::vector<float> k40 = s.editor.keyframeOffsets(0, 1);
  s.apply(2);
  ASSERT_EQ(s.editor.keyframes(), (std::vector<int>{0, 10, 40}));
  const std::set<std::uint32_t> region(s.editor.lastRegion().begin(), s.editor.lastRegion().end());
  const std::vector<float> k10 = s.editor.keyframeOffsets(0, 1);
  double maxError = 0.0, maxOffset = 0.0;
  for (std::size_t v = 0; v < k10.size(); ++v) {
    if (region.count(static_cast<std::uint32_t>(v))) continue;
    const double expected = 0.75 * double(k0[v]) + 0.25 * double(k40[v]);
    maxError = std::max(maxError, std::abs(double(k10[v]) - expected));
    maxOffset = std::max(maxOffset, std::abs(expected));
  }
  EXPECT_GT(maxOffset, 0.1);  // both neighbours' edits are there
  EXPECT_LE(maxError, 1e-6);
}

// A stroke on a light the shot has but the renderer does not shade (the
// fifth of five) is refused, saying so; so a keyframe buffer never holds more
// columns than the raster pass's slots (FrameComposer::blendFrame).
TEST_F(EditorTest, StrokeOnALightBeyondTheShadedOnesIsRefused) {
  std::string lights;
  for (int l = 0; l < 5; ++l)
    lights += std::string(l ? "," : "") + R"({"type":"directional","direction":[0.6,-0.5,-0.6]})";
  const std::string json =
      R"({"locshade":1,"units":"diagonal","lights":[)" + lights +
      R"(],"strokes":[{"frame":0,"light":4,"brush":"intensity","magnitude":0.1,"radius":0.1,"samples":[{"vertex":500}]}]})";
  try {
    Rig s(context(), json, "CesiumMan/CesiumMan.gltf");
    FAIL() << "a stroke on light 4 of 5 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("strokes[0].light: 4 is a light the renderer does not "
                                         "shade (it shades the first 4 of the shot's 5 lights, "
                                         "0-3)"),
              std::string::npos)
        << e.what();
  }
}

// Section 3.4: smoothing lowers the Dirichlet energy of the offset over C and
// leaves everything outside C unchanged.
TEST_F(EditorTest, SmoothingLowersDirichletEnergy) {
  const std::string json = spotLog(
      R"({"frame":0,"brush":"dark","radius":0.06,"band":0.03,"samples":[{"vertex":100},{"vertex":140}]},)"
      R"({"frame":0,"brush":"smooth","radius":0.1,"strength":0.5,"iterations":4,"samples":[{"vertex":100},{"vertex":140}]})");
  Rig s(context(), json, "static/spot.glb");
  s.apply(0);
  const std::vector<float> before = s.editor.keyframeOffsets(0, 0);
  s.apply(1);
  const std::vector<float> after = s.editor.keyframeOffsets(0, 0);
  const mesh::Topology& topo = s.editor.topology(0);
  const std::set<std::uint32_t> c(s.editor.lastRegion().begin(), s.editor.lastRegion().end());
  auto energy = [&](const std::vector<float>& o) {
    double e = 0.0;
    for (const glm::uvec2& edge : topo.edges) {
      const std::uint32_t a = topo.representative[edge.x], b = topo.representative[edge.y];
      if (!c.count(a) && !c.count(b)) continue;
      e += (double(o[a]) - o[b]) * (double(o[a]) - o[b]);
    }
    return e;
  };
  EXPECT_LT(energy(after), 0.8 * energy(before));
  for (std::size_t v = 0; v < before.size(); ++v)
    if (!c.count(static_cast<std::uint32_t>(v))) {
      ASSERT_EQ(before[v], after[v]) << "vertex " << v;
    }
}

// Region fidelity of every boundary stroke of the sample logs: with
// refinement, >= 99% of C's area in the intended state and region error <= 1%;
// with refine off (the paper's result) no refinement pass runs.
TEST_F(EditorTest, SampleStrokesHonourThePaintedRegion) {
  const std::vector<std::pair<std::string, std::string>> samples = {
      {"lee-shade-below-eye.json", "LeePerrySmith/LeePerrySmith.glb"},
      {"lee-remove-dark.json", "LeePerrySmith/LeePerrySmith.glb"},
      {"lee-light-region.json", "LeePerrySmith/LeePerrySmith.glb"},
      {"cesiumman-animated.json", "CesiumMan/CesiumMan.gltf"}};
  for (const auto& [logName, asset] : samples) {
    const std::string json = testing::readFile(testing::sourceDir() / "strokes" / logName);
    Rig refined(context(), json, asset);
    for (std::size_t i = 0; i < refined.log.strokes.size(); ++i) {
      const StrokeRecord r = refined.apply(i);
      if (!edit::isBoundary(refined.log.strokes[i].brush)) continue;
      EXPECT_GE(r.fracCOk, 0.99) << logName << " stroke " << i;
      EXPECT_LE(r.regionError, 0.01) << logName << " stroke " << i;
      // dense solves are exact to rounding; greedy ones meet every point within the tolerance
      EXPECT_LE(r.residual, r.constraints > kDenseSolveLimit ? kGreedyTolerance : 1e-6)
          << logName << " stroke " << i;
    }
    std::string paperJson = json;
    paperJson.insert(paperJson.find('{') + 1, "\"refine\":false,");
    Rig paper(context(), paperJson, asset);
    for (std::size_t i = 0; i < paper.log.strokes.size(); ++i) {
      const StrokeRecord r = paper.apply(i);
      if (edit::isBoundary(paper.log.strokes[i].brush)) {
        EXPECT_EQ(r.refinePasses, 0u) << logName;
      }
    }
  }
}

// Refinement's local correction (SolveSettings::Refinement::Local, the
// default) puts right every vertex the first fit left wrong while changing
// the first fit only near them; the global passes (the variant) re-solve and
// change all of D. lee-remove-dark: the first fit leaves vertices of D wrong.
TEST_F(EditorTest, LocalRefinementCorrectsOnlyNearTheWrongVertices) {
  const std::string json =
      testing::readFile(testing::sourceDir() / "strokes" / "lee-remove-dark.json");
  const std::string asset = "LeePerrySmith/LeePerrySmith.glb";
  std::string paperJson = json;
  paperJson.insert(paperJson.find('{') + 1, "\"refine\":false,");
  Rig paper(context(), paperJson, asset);
  Rig local(context(), json, asset);
  EditorSettings globalSettings;
  globalSettings.solve.refinement = Refinement::Global;
  Rig global(context(), json, asset, globalSettings);
  ASSERT_EQ(local.log.strokes.size(), 1u);

  const StrokeRecord p = paper.apply(0);
  const StrokeRecord l = local.apply(0);
  const StrokeRecord g = global.apply(0);
  EXPECT_EQ(p.refinement, "");
  EXPECT_GT(p.regionError, 0.0);  // the paper's mode leaves part of C wrong here
  EXPECT_EQ(l.refinement, "local");
  EXPECT_GE(l.refinePasses, 1u);
  EXPECT_EQ(l.fracCOk, 1.0);
  EXPECT_EQ(l.regionError, 0.0);
  EXPECT_EQ(g.refinement, "global");
  EXPECT_GE(g.refinePasses, 1u);
  EXPECT_GE(g.fracCOk, 0.99);

  // Against the first fit (refine off: the same first solve and evaluation),
  // the local correction changes vertices of D only, fewer than half of them
  // (measured: 338 of the 1,170 glTF vertices of D, where the paper's mode
  // leaves 16 % of C wrong); the global passes change nearly all of D (1,170).
  const std::vector<float> first = paper.editor.keyframeOffsets(0, 0);
  const std::vector<float> o = local.editor.keyframeOffsets(0, 0);
  const std::vector<float> og = global.editor.keyframeOffsets(0, 0);
  const std::set<std::uint32_t> region(local.editor.lastRegion().begin(),
                                       local.editor.lastRegion().end());
  std::size_t changedLocal = 0, changedGlobal = 0;
  for (std::size_t v = 0; v < first.size(); ++v) {
    const bool inD = region.count(static_cast<std::uint32_t>(v)) != 0;
    if (!inD) {
      ASSERT_EQ(std::memcmp(&first[v], &o[v], sizeof(float)), 0) << "vertex " << v;
      continue;
    }
    changedLocal += first[v] != o[v];
    changedGlobal += first[v] != og[v];
  }
  EXPECT_GT(changedLocal, 0u);
  EXPECT_LT(changedLocal * 2, region.size()) << changedLocal << " of " << region.size();
  EXPECT_GT(changedGlobal * 10, region.size() * 9) << changedGlobal << " of " << region.size();
}

// When the local correction's rounds stop with a vertex still wrong, nothing
// of it is written and the global passes run from the first fit: the result
// is bit for bit that of Refinement::Global.
TEST_F(EditorTest, LocalRefinementFallsBackToGlobalPassesExactly) {
  const std::string json =
      testing::readFile(testing::sourceDir() / "strokes" / "lee-remove-dark.json");
  const std::string asset = "LeePerrySmith/LeePerrySmith.glb";
  EditorSettings oneRound;
  oneRound.solve.maxLocalRounds = 1;  // lee-remove-dark needs 2
  EditorSettings globalSettings;
  globalSettings.solve.refinement = Refinement::Global;
  Rig fallback(context(), json, asset, oneRound);
  Rig global(context(), json, asset, globalSettings);
  const StrokeRecord f = fallback.apply(0);
  const StrokeRecord g = global.apply(0);
  EXPECT_EQ(f.refinement, "global after local");
  EXPECT_EQ(f.refinePasses, g.refinePasses);
  const std::vector<float> of = fallback.editor.keyframeOffsets(0, 0);
  const std::vector<float> og = global.editor.keyframeOffsets(0, 0);
  ASSERT_EQ(of.size(), og.size());
  EXPECT_EQ(std::memcmp(of.data(), og.data(), of.size() * sizeof(float)), 0);
}

// Screen samples that hit nothing, and indices out of range, are refused
// with the stroke and field named.
TEST_F(EditorTest, BadSamplesNameTheStroke) {
  EXPECT_THROW(
      {
        try {
          Rig s(
              context(),
              spotLog(R"({"frame":0,"brush":"dark","radius":0.05,"samples":[{"vertex":999999}]})"),
              "static/spot.glb");
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("strokes[0].samples[0].vertex"), std::string::npos)
              << e.what();
          throw;
        }
      },
      Error);
  Rig s(context(),
        spotLog(R"({"frame":0,"brush":"dark","radius":0.05,"samples":[{"screen":[0.01,0.01]}]})"),
        "static/spot.glb");
  try {
    s.apply(0);
    ADD_FAILURE() << "a ray into the background was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("strokes[0].samples[0].screen"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace locshade::session
