// The editing session (session/session.h): strokes applied one by one with
// frames rendered in between give the batch replay's offsets bit for bit;
// undo and redo are exact; a refused stroke changes nothing; keyframes,
// columns and instances grow as strokes need them; a stroke reuses its
// frame's pose and BVH when they are still current; the log a session writes
// replays to the same frames.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "edit/stroke_log.h"
#include "error.h"
#include "replay/import.h"
#include "replay/replay.h"
#include "scene/load.h"
#include "session/session.h"
#include "testing/assets.h"
#include "testing/gpu.h"
#include "testing/session.h"

namespace locshade::session {
namespace {

namespace fs = std::filesystem;

using testing::smallFrames;

// Everything a session's offsets are: keyframes, columns, and per instance
// whether it is edited and each keyframe buffer's bits.
struct StoreState {
  std::vector<int> keyframes;
  std::vector<edit::ColumnKey> columns;
  std::vector<std::vector<std::vector<float>>> buffers;  // [instance][keyframe], empty: unedited
};

StoreState stateOf(const OffsetStore& store) {
  StoreState s{store.keyframes(), store.columns().keys(), {}};
  for (std::size_t i = 0; i < store.instanceCount(); ++i) {
    s.buffers.emplace_back();
    if (!store.edited(i)) continue;
    for (std::size_t k = 0; k < store.keyframes().size(); ++k)
      s.buffers.back().push_back(store.keyframeOffsets(i, k));
  }
  return s;
}

// Bit-for-bit equality, with the first difference named.
::testing::AssertionResult sameState(const StoreState& a, const StoreState& b) {
  if (a.keyframes != b.keyframes) return ::testing::AssertionFailure() << "keyframes differ";
  if (a.columns != b.columns) return ::testing::AssertionFailure() << "columns differ";
  if (a.buffers.size() != b.buffers.size())
    return ::testing::AssertionFailure() << "instance counts differ";
  for (std::size_t i = 0; i < a.buffers.size(); ++i) {
    if (a.buffers[i].size() != b.buffers[i].size())
      return ::testing::AssertionFailure()
             << "instance " << i << ": " << a.buffers[i].size() << " vs " << b.buffers[i].size()
             << " keyframe buffers (edited in one, not the other?)";
    for (std::size_t k = 0; k < a.buffers[i].size(); ++k) {
      const auto& x = a.buffers[i][k];
      const auto& y = b.buffers[i][k];
      if (x.size() != y.size())
        return ::testing::AssertionFailure() << "instance " << i << " keyframe " << k << ": sizes "
                                             << x.size() << " vs " << y.size();
      for (std::size_t v = 0; v < x.size(); ++v)
        if (std::memcmp(&x[v], &y[v], sizeof(float)) != 0)
          return ::testing::AssertionFailure()
                 << "instance " << i << " keyframe " << k << " float " << v << ": " << x[v]
                 << " vs " << y[v] << " (bit for bit, tolerance 0)";
    }
  }
  return ::testing::AssertionSuccess();
}

struct Shot {
  std::string name;
  std::string asset;
  edit::StrokeLog log;
};

Shot sampleShot(const std::string& log, const std::string& asset) {
  const fs::path path = testing::sourceDir() / "strokes" / log;
  return {log, asset, edit::parseStrokeLog(testing::readFile(path), log)};
}

// LeePerrySmith under two lights: every brush, both channels, three
// keyframes (the third between the first two), a column that first appears
// at the fifth stroke.
const char* kMixedLog = R"({"locshade":1,"units":"diagonal",
 "camera":{"eye":[0,0.9,10.5],"target":[0,0.6,0],"yfov_deg":30},
 "lights":[{"type":"directional","direction":[0.55,-0.45,-0.7]},
           {"type":"directional","direction":[-0.55,-0.45,-0.7]}],
 "strokes":[
  {"frame":0,"brush":"dark","radius":0.012,"band":0.012,
   "samples":[{"screen":[0.36,0.36]},{"screen":[0.40,0.37]},{"screen":[0.44,0.36]}]},
  {"frame":10,"brush":"intensity","channel":"specular","light":1,"magnitude":-0.25,"radius":0.05,
   "samples":[{"screen":[0.56,0.06]},{"screen":[0.53,0.12]}]},
  {"frame":0,"brush":"light","radius":0.02,"band":0.015,
   "samples":[{"screen":[0.53,0.30]},{"screen":[0.54,0.38]},{"screen":[0.53,0.46]}]},
  {"frame":5,"brush":"smooth","radius":0.03,"strength":0.8,"iterations":4,
   "samples":[{"screen":[0.36,0.36]},{"screen":[0.44,0.36]}]},
  {"frame":10,"brush":"dark","light":1,"radius":0.012,"band":0.012,
   "samples":[{"screen":[0.64,0.36]},{"screen":[0.60,0.37]},{"screen":[0.56,0.36]}]}
 ]})";

// BoxAnimated's two rigid boxes: the second instance, a keyframe between two
// existing ones and the specular column all first appear mid-log.
const char* kTwoInstanceLog = R"({"locshade":1,"units":"diagonal","strokes":[
  {"frame":0,"brush":"intensity","target":"outer_box","magnitude":0.3,"radius":0.2,
   "samples":[{"vertex":10}]},
  {"frame":30,"brush":"intensity","target":"inner_box","magnitude":-0.2,"radius":0.2,
   "samples":[{"vertex":5}]},
  {"frame":15,"brush":"smooth","target":"outer_box","radius":0.3,"iterations":3,
   "samples":[{"vertex":10},{"vertex":40}]},
  {"frame":30,"brush":"intensity","channel":"specular","target":"inner_box","magnitude":0.4,
   "radius":0.2,"samples":[{"vertex":20}]}
 ]})";

std::vector<Shot> allShots() {
  std::vector<Shot> shots = {
      sampleShot("lee-shade-below-eye.json", "LeePerrySmith/LeePerrySmith.glb"),
      sampleShot("lee-remove-dark.json", "LeePerrySmith/LeePerrySmith.glb"),
      sampleShot("lee-remove-highlight.json", "LeePerrySmith/LeePerrySmith.glb"),
      sampleShot("lee-light-region.json", "LeePerrySmith/LeePerrySmith.glb"),
      sampleShot("lee-smooth-boundary.json", "LeePerrySmith/LeePerrySmith.glb"),
      sampleShot("cesiumman-animated.json", "CesiumMan/CesiumMan.gltf")};
  shots.push_back(
      {"mixed", "LeePerrySmith/LeePerrySmith.glb", edit::parseStrokeLog(kMixedLog, "mixed.json")});
  shots.push_back({"two-instance", "BoxAnimated/BoxAnimated.glb",
                   edit::parseStrokeLog(kTwoInstanceLog, "two-instance.json")});
  return shots;
}

// A fresh session over `shot` with its first `n` strokes applied.
StoreState stateAfter(gpu::Context& context, const scene::Scene& scene, const Shot& shot,
                      std::size_t n) {
  Session s(context, scene, shot.log, smallFrames());
  for (std::size_t i = 0; i < n; ++i) s.apply(shot.log.strokes[i]);
  return stateOf(s.offsets());
}

class SessionTest : public testing::GpuTest {};

// Strokes one by one with frames of other poses rendered in between (and a
// frame from another camera) give the batch's offsets bit for bit.
TEST_F(SessionTest, StrokesWithFramesBetweenMatchTheBatchBitForBit) {
  for (const Shot& shot : allShots()) {
    const scene::Scene scene = scene::load(testing::asset(shot.asset));
    const StoreState batch = stateAfter(context(), scene, shot, shot.log.strokes.size());
    Session live(context(), scene, shot.log, smallFrames());
    render::CameraState orbit = live.shot().frame(0).state().camera;
    orbit.eye = orbit.target + 1.3 * (orbit.eye - orbit.target) + glm::dvec3(0.5, 0.2, 0.0);
    for (const edit::Stroke& stroke : shot.log.strokes) {
      const int other = (stroke.frame + 7) % std::max(live.shot().frameCount, 2);
      live.render(other);
      live.render(stroke.frame, View::Toon, &orbit);
      live.apply(stroke);
      live.render(other + 1, View::Offset);
    }
    EXPECT_TRUE(sameState(stateOf(live.offsets()), batch)) << shot.name;
  }
}

// Undoing k of n strokes gives, bit for bit, the state of a session that
// applied only the first n - k (taken from one session as it applied them,
// and from fresh sessions for the mixed log); redoing them all gives the
// n-stroke state again.
TEST_F(SessionTest, UndoMatchesAFreshSessionAndRedoReturns) {
  for (const Shot& shot : allShots()) {
    const std::size_t n = shot.log.strokes.size();
    const scene::Scene scene = scene::load(testing::asset(shot.asset));
    Session s(context(), scene, shot.log, smallFrames());
    std::vector<StoreState> after{stateOf(s.offsets())};  // after[m]: the first m strokes
    for (const edit::Stroke& stroke : shot.log.strokes) {
      s.apply(stroke);
      after.push_back(stateOf(s.offsets()));
    }
    if (shot.name == "mixed") {  // the same from fresh sessions, which never saw a later stroke
      for (std::size_t m = 0; m < n; ++m)
        EXPECT_TRUE(sameState(stateAfter(context(), scene, shot, m), after[m])) << m;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      ASSERT_TRUE(s.canUndo());
      s.undo();
      EXPECT_EQ(s.strokeCount(), n - k);
      EXPECT_TRUE(sameState(stateOf(s.offsets()), after[n - k])) << shot.name << " undo " << k;
      s.render(0);  // frames between undos change nothing either
    }
    EXPECT_FALSE(s.canUndo());
    EXPECT_THROW(s.undo(), Error);
    for (std::size_t k = 1; k <= n; ++k) {
      s.redo();
      EXPECT_TRUE(sameState(stateOf(s.offsets()), after[k])) << shot.name << " redo " << k;
    }
    EXPECT_FALSE(s.canRedo());
    EXPECT_THROW(s.redo(), Error);
    // undo twice, redo once, then a new stroke clears what could be redone
    if (n >= 2) {
      s.undo();
      s.undo();
      s.redo();
      EXPECT_TRUE(sameState(stateOf(s.offsets()), after[n - 1])) << shot.name;
      s.apply(shot.log.strokes[n - 1]);
      EXPECT_FALSE(s.canRedo());
      EXPECT_TRUE(sameState(stateOf(s.offsets()), after[n])) << shot.name;
    }
    EXPECT_GT(s.undoBytes(), 0u);
  }
}

// Each way a stroke can be refused: the message names the field, and the
// offsets, keyframes and columns are bit for bit as before.
TEST_F(SessionTest, RefusedStrokesChangeNothing) {
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  const edit::StrokeLog mixed = edit::parseStrokeLog(kMixedLog, "mixed.json");
  Session s(context(), lee, mixed, smallFrames());
  s.apply(mixed.strokes[0]);  // keyframe 0, column (0, diffuse)
  s.apply(mixed.strokes[1]);  // keyframe 10, column (1, specular)
  const StoreState before = stateOf(s.offsets());
  const auto parse = [](const std::string& stroke) {
    return edit::parseStrokeLog(
               std::string(R"({"locshade":1,"units":"diagonal","strokes":[)") + stroke + "]}",
               "refused.json")
        .strokes[0];
  };
  struct Refusal {
    std::string what, stroke, field;
  };
  const std::vector<Refusal> refusals = {
      // frame 5 and light 1 diffuse would each be new: still nothing is created
      {"sample off the mesh",
       R"({"frame":5,"brush":"dark","light":1,"radius":0.02,"samples":[{"screen":[0.02,0.02]}]})",
       "strokes[2].samples[0].screen"},
      {"unknown target",
       R"({"frame":5,"brush":"dark","target":"Hed","radius":0.02,"samples":[{"vertex":1}]})",
       "strokes[2].target"},
      {"light out of range",
       R"({"frame":5,"brush":"dark","light":2,"radius":0.02,"samples":[{"vertex":1}]})",
       "strokes[2].light"},
      {"vertex out of range",
       R"({"frame":5,"brush":"dark","radius":0.02,"samples":[{"vertex":9999999}]})",
       "strokes[2].samples[0].vertex"},
      {"empty painted area",
       R"({"frame":5,"brush":"intensity","magnitude":0.2,"radius":1e-7,"samples":[{"triangle":40,"barycentric":[0.3,0.3,0.4]}]})",
       "strokes[2].radius"},
      // the area under the left eye is already dark after stroke 0
      {"no constraint",
       R"({"frame":0,"brush":"dark","radius":0.007,"band":0.004,"samples":[{"screen":[0.40,0.37]}]})",
       "strokes[2].samples"},
      // frame 7 blends keyframes 0 and 10, whose (0, diffuse) column both hold stroke 0
      {"no constraint on a new keyframe",
       R"({"frame":7,"brush":"dark","radius":0.007,"band":0.004,"samples":[{"screen":[0.40,0.37]}]})",
       "strokes[2].samples"},
      {"the whole surface painted, on a new keyframe and column",
       R"({"frame":7,"brush":"light","light":1,"radius":0.6,"band":0.1,"samples":[{"screen":[0.5,0.4]}]})",
       "strokes[2].radius"},
  };
  for (const Refusal& r : refusals) {
    const edit::Stroke stroke = parse(r.stroke);
    try {
      s.apply(stroke);
      ADD_FAILURE() << r.what << ": applied";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(r.field), std::string::npos)
          << r.what << ": " << e.what();
    }
    EXPECT_EQ(s.strokeCount(), 2u) << r.what;
    EXPECT_TRUE(sameState(stateOf(s.offsets()), before)) << r.what;
  }
  // and the session goes on as if nothing happened
  s.apply(mixed.strokes[2]);
  EXPECT_TRUE(sameState(stateOf(s.offsets()), stateAfter(context(), lee, {"", "", mixed}, 3)));
}

// A stroke that first uses a (light, channel) pair, an instance or a keyframe
// between two others gives what the batch replay writes to its export.
TEST_F(SessionTest, GrowingColumnsInstancesAndKeyframesMatchTheBatchReplay) {
  const fs::path dir = testing::tempDir();
  for (const char* text : {kTwoInstanceLog, kMixedLog}) {
    const edit::StrokeLog log = edit::parseStrokeLog(text, "log.json");
    const std::string asset =
        text == kMixedLog ? "LeePerrySmith/LeePerrySmith.glb" : "BoxAnimated/BoxAnimated.glb";
    std::ofstream(dir / "log.json") << text;
    replay::ReplayOptions o;
    o.strokes = dir / "log.json";
    o.scene = testing::asset(asset);
    o.outDir = dir / "out";
    o.width = 128;
    o.height = 72;
    o.writeFrames = false;
    o.exportPath = dir / "edited.glb";
    o.validation = testing::validationFromEnvironment();
    replay::runReplay(o);
    const auto imported = replay::readEditedOffsets(scene::load(dir / "edited.glb"));
    ASSERT_TRUE(imported.has_value());

    const scene::Scene scene = scene::load(testing::asset(asset));
    Session live(context(), scene, log, smallFrames());
    for (const edit::Stroke& stroke : log.strokes) {
      live.render(stroke.frame + 3);
      live.apply(stroke);
    }
    const StoreState state = stateOf(live.offsets());
    EXPECT_EQ(state.keyframes, imported->keyframes);
    EXPECT_EQ(state.columns, imported->columns);
    ASSERT_EQ(state.buffers.size(), imported->offsets.size());
    StoreState fromExport{imported->keyframes, imported->columns, imported->offsets};
    // the store keeps max(columns, 1) floats per vertex; the export exactly columns
    EXPECT_TRUE(sameState(state, fromExport)) << asset;
  }
  // BoxAnimated: two instances edited, three keyframes, two columns
  const scene::Scene box = scene::load(testing::asset("BoxAnimated/BoxAnimated.glb"));
  const edit::StrokeLog log = edit::parseStrokeLog(kTwoInstanceLog, "log.json");
  Session s(context(), box, log, smallFrames());
  for (const edit::Stroke& stroke : log.strokes) s.apply(stroke);
  EXPECT_EQ(s.keyframes(), (std::vector<int>{0, 15, 30}));
  EXPECT_EQ(s.offsets().columns().size(), 2u);
  EXPECT_TRUE(s.offsets().edited(0));
  EXPECT_TRUE(s.offsets().edited(1));
}

// Adding a column re-lays out every keyframe buffer with the old columns bit
// for bit and the new one 0; removing it restores the buffers exactly.
TEST_F(SessionTest, ColumnRelayoutKeepsEveryValue) {
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  const edit::StrokeLog mixed = edit::parseStrokeLog(kMixedLog, "mixed.json");
  testing::EditorRig rig(context(), lee, mixed);
  for (std::size_t i = 0; i < 4; ++i) rig.apply(i);
  OffsetStore& store = rig.editor.offsets();
  ASSERT_EQ(store.columns().size(), 2u);
  const StoreState before = stateOf(store);
  store.addColumn({1, edit::Channel::Diffuse});
  const StoreState grown = stateOf(store);
  ASSERT_EQ(grown.columns.size(), 3u);
  const std::size_t vertices = store.vertexCount(0);
  for (std::size_t k = 0; k < before.buffers[0].size(); ++k)
    for (std::size_t v = 0; v < vertices; ++v) {
      for (std::size_t c = 0; c < 2; ++c)
        ASSERT_EQ(std::memcmp(&grown.buffers[0][k][v * 3 + c], &before.buffers[0][k][v * 2 + c],
                              sizeof(float)),
                  0)
            << "keyframe " << k << " vertex " << v << " column " << c;
      ASSERT_EQ(grown.buffers[0][k][v * 3 + 2], 0.0f) << "keyframe " << k << " vertex " << v;
    }
  store.removeLastColumn();
  EXPECT_TRUE(sameState(stateOf(store), before));
}

// Opening a session dispatches every compute pipeline it can use (llvmpipe
// compiles at the first dispatch), so none is left for the first stroke.
TEST_F(SessionTest, OpeningWarmsEveryComputePipeline) {
  const scene::Scene man = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  const Shot shot = sampleShot("cesiumman-animated.json", "CesiumMan/CesiumMan.gltf");
  gpu::ContextOptions options;
  options.validation = testing::validationFromEnvironment();
  gpu::Context fresh(options);
  SessionSettings cold = smallFrames();
  cold.warmPipelines = false;
  { Session s(fresh, man, shot.log, cold); }
  const std::size_t made = fresh.warmComputePipelines();  // what a session makes
  EXPECT_GE(made,
            9u);  // deform, terms, rbf_eval, columns, blend, layers, intensity, smooth, scatter
  Session s(fresh, man, shot.log, smallFrames());
  EXPECT_EQ(fresh.warmComputePipelines(), 0u);  // none made since, none left cold
  const StrokeRecord first = s.apply(shot.log.strokes[0]);
  EXPECT_GT(first.cVertices, 0u);
  const auto messages = fresh.validationMessages();
  EXPECT_TRUE(messages.empty()) << messages.front();
}

// A stroke on the frame already posed reuses the pose and its BVH; once the
// posed buffers hold another frame it poses again (and computes the same).
TEST_F(SessionTest, StrokesReuseTheirFramesPoseAndBvhWhileCurrent) {
  const scene::Scene man = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  const Shot shot = sampleShot("cesiumman-animated.json", "CesiumMan/CesiumMan.gltf");
  edit::Stroke first = shot.log.strokes[0];  // frame 0, light brush
  // Screen samples, which need the frame's BVH (a triangle sample does not).
  first.target.reset();
  first.samples = {edit::ScreenSample{{0.5, 0.40}}, edit::ScreenSample{{0.505, 0.47}}};
  edit::Stroke again = first;
  again.brush = edit::Brush::Intensity;
  again.magnitude = 0.1;
  again.band = 0.0;

  Session s(context(), man, shot.log, smallFrames());
  const StrokeRecord a = s.apply(first);
  EXPECT_TRUE(a.posed);
  EXPECT_TRUE(a.bvhBuilt);
  const StrokeRecord b = s.apply(again);  // same frame, nothing rendered between
  EXPECT_FALSE(b.posed);
  EXPECT_FALSE(b.bvhBuilt);
  // Rendering other frames re-poses only if the render rewrote the posed
  // buffers (the raster skins CesiumMan in its vertex stage, so it does not).
  for (int frame : {0, 24}) {
    const std::uint64_t generation = s.renderer().poseGeneration();
    s.render(frame);
    const bool rewritten = s.renderer().poseGeneration() != generation;
    const StrokeRecord r = s.apply(again);
    EXPECT_EQ(r.posed, rewritten) << "after rendering frame " << frame;
    EXPECT_FALSE(r.bvhBuilt);
  }
  // posing frame 24 for a pick does rewrite them: the next stroke at 0 poses again
  ASSERT_TRUE(s.pick(24, {0.5, 0.45}).has_value());
  const StrokeRecord c = s.apply(again);
  EXPECT_TRUE(c.posed);
  EXPECT_FALSE(c.bvhBuilt);  // the BVH of frame 0 is kept across the re-pose

  // and every stroke computed exactly what it would have with nothing between
  Session plain(context(), man, shot.log, smallFrames());
  for (int i = 0; i < 5; ++i) plain.apply(i == 0 ? first : again);
  EXPECT_TRUE(sameState(stateOf(s.offsets()), stateOf(plain.offsets())));
}

// A stroke on another frame of a skinned scene refits the BVH built on the
// first frame instead of building one, and resolves its samples exactly as a
// BVH built on that frame does.
TEST_F(SessionTest, ANewFrameRefitsTheBvhAndResolvesAsABuildWould) {
  const scene::Scene man = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  // The walk cycle's two strokes as screen samples (the sample log holds
  // triangle samples, which need no BVH), on frames 0 and 24.
  Shot shot = sampleShot("cesiumman-animated.json", "CesiumMan/CesiumMan.gltf");
  shot.log = edit::parseStrokeLog(R"({"locshade":1,"strokes":[
    {"frame":0,"brush":"light","radius":0.045,"band":0.03,
     "samples":[{"screen":[0.5,0.40]},{"screen":[0.5,0.45]},{"screen":[0.5,0.50]}]},
    {"frame":24,"brush":"dark","radius":0.045,"band":0.03,
     "samples":[{"screen":[0.5,0.40]},{"screen":[0.5,0.45]},{"screen":[0.5,0.50]}]}]})",
                                  "screen.json");
  // frame 0 first, then frame 24: built at 0, refitted to 24
  Session a(context(), man, shot.log, smallFrames());
  const StrokeRecord first = a.apply(shot.log.strokes[0]);
  const StrokeRecord second = a.apply(shot.log.strokes[1]);
  EXPECT_TRUE(first.bvhBuilt);
  EXPECT_TRUE(second.bvhBuilt);
  EXPECT_EQ(a.resolver().bvhBuilds(), 1u);
  EXPECT_EQ(a.resolver().bvhRefits(), 1u);
  // a pick at frame 24 first: built at 24, refitted to 0, and frame 24's kept
  Session b(context(), man, shot.log, smallFrames());
  ASSERT_TRUE(b.pick(24, {0.5, 0.45}).has_value());
  b.apply(shot.log.strokes[0]);
  EXPECT_FALSE(b.apply(shot.log.strokes[1]).bvhBuilt);
  EXPECT_EQ(b.resolver().bvhBuilds(), 1u);
  EXPECT_EQ(b.resolver().bvhRefits(), 1u);
  EXPECT_TRUE(sameState(stateOf(a.offsets()), stateOf(b.offsets())));
}

// The log a session writes parses back to the log it holds, and replays with
// locshade-replay to frames byte-identical to the session's own.
TEST_F(SessionTest, WrittenLogReplaysToTheSessionsFrames) {
  const fs::path dir = testing::tempDir();
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  const edit::StrokeLog mixed = edit::parseStrokeLog(kMixedLog, "mixed.json");
  SessionSettings settings = smallFrames();
  Session s(context(), lee, mixed, settings);
  for (const edit::Stroke& stroke : mixed.strokes) s.apply(stroke);
  s.undo();  // the undone stroke is not in the log
  const std::string text = s.logJson();
  const edit::StrokeLog written = edit::parseStrokeLog(text, "written.json");
  EXPECT_EQ(written, s.log());
  EXPECT_EQ(written.strokes.size(), mixed.strokes.size() - 1);
  std::ofstream(dir / "written.json") << text;

  const std::string command =
      std::string(LOCSHADE_REPLAY_BINARY) + " " + (dir / "written.json").string() + " " +
      testing::asset("LeePerrySmith/LeePerrySmith.glb").string() +
      " --frames 0-10:5 --size 128x72 --background transparent -q -o " + (dir / "out").string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (int frame : {0, 5, 10}) {
    const render::FrameImage mine = s.render(frame);
    const fs::path png = dir / "out" / replay::frameFileName(frame, replay::ImageFormat::Png);
    OIIO::ImageBuf file(png.string());
    ASSERT_TRUE(file.read(0, 0, true, OIIO::TypeDesc::UINT8)) << png;
    ASSERT_EQ(file.spec().width, int(mine.width));
    ASSERT_EQ(file.spec().height, int(mine.height));
    ASSERT_EQ(file.spec().nchannels, 4);
    std::vector<std::uint8_t> pixels(mine.pixels.size());
    file.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, pixels.data());
    EXPECT_TRUE(pixels == mine.pixels) << "frame " << frame << " differs from the session's";
  }
}

}  // namespace
}  // namespace locshade::session
