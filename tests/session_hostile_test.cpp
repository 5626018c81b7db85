// The session against hostile numbers:
// frame counts refused before they overflow an int, a stroke whose offsets
// would leave the float range refused and rolled back, a radius too small to
// place constraint points refused by name, and the memory budget's estimate
// (session/memory.h) against what it must refuse and what it must accept.
#include <gtest/gtest.h>

#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"
#include "session/memory.h"
#include "session/session.h"
#include "testing/assets.h"
#include "testing/errors.h"
#include "testing/gltf_builder.h"
#include "testing/gpu.h"
#include "testing/session.h"

namespace locshade::session {
namespace {

namespace fs = std::filesystem;

using testing::errorMessage;

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

scene::Scene sceneOf(const nlohmann::json& doc) {
  const std::string text = doc.dump();
  return scene::loadFromMemory({reinterpret_cast<const unsigned char*>(text.data()), text.size()},
                               "model.gltf");
}

// floor(duration * fps) was converted to int out of range (a 1e9 s
// animation gave frame_count -2147483647, exit 0 and no frame).
TEST(SessionHostile, FrameCountsPastTheCapAreRefusedBeforeTheyBecomeInts) {
  testing::GltfBuilder b = testing::triangleBuilder();
  b.addTranslationAnimation({0.0f, 1e9f}, {0, 0, 0, 0, 1, 0});
  b.doc()["animations"][0]["name"] = "forever";
  const scene::Scene scene = sceneOf(b.gltf());
  const edit::StrokeLog log = edit::parseStrokeLog(R"({"locshade": 1, "strokes": []})", "log");
  EXPECT_EQ(errorMessage([&] { resolveShot(log, scene, 1.0); }),
            "animation: 0 (\"forever\") lasts 1e+09 s, 24000000001 frames at fps 24, past "
            "the 10000001 frames a shot may have (a lower fps, or a shorter animation)");
  // At the cap exactly, the shot resolves: kMaxFrame + 1 frames.
  testing::GltfBuilder edge = testing::triangleBuilder();
  edge.addTranslationAnimation({0.0f, 10'000'000.0f}, {0, 0, 0, 0, 1, 0});
  const scene::Scene atCap = sceneOf(edge.gltf());
  const edit::StrokeLog oneFps =
      edit::parseStrokeLog(R"({"locshade": 1, "fps": 1, "strokes": []})", "log");
  EXPECT_EQ(resolveShot(oneFps, atCap, 1.0).frameCount, edit::kMaxFrame + 1);
}

class SessionHostileTest : public testing::GpuTest {};

edit::Stroke strokeOf(const std::string& json) {
  return edit::parseStroke(json, 0, "");
}

// One intensity stroke of magnitude 3e38 is a float; a second on the same
// vertex would write +inf (and export it): refused, nothing changed.
TEST_F(SessionHostileTest, AStrokeLeavingTheFloatRangeIsRefusedAndChangesNothing) {
  const scene::Scene scene = scene::load(testing::asset("static/spot.glb"));
  Session s(context(), scene, edit::StrokeLog{}, testing::smallFrames());
  const edit::Stroke big = strokeOf(
      R"({"frame":0,"brush":"intensity","magnitude":3e38,"radius":0.001,"samples":[{"vertex":5}]})");
  s.apply(big);
  const std::vector<float> before = s.offsets().keyframeOffsets(0, 0);
  const std::string message = errorMessage([&] { s.apply(big); });
  // 3e38 as a float is 3.0000000054977558e+38.
  EXPECT_CONTAINS(message, "strokes[1].magnitude: 3e+38 added to the offset 3.00000000549");
  EXPECT_CONTAINS(message, " of vertex 5 gives 6.00000000549");
  EXPECT_CONTAINS(message, ", past the 32-bit float range of the offsets (nothing changed)");
  EXPECT_EQ(s.strokeCount(), 1u);
  EXPECT_EQ(s.offsets().keyframeOffsets(0, 0), before);
  // The opposite magnitude is fine: back to 0.
  s.apply(strokeOf(
      R"({"frame":0,"brush":"intensity","magnitude":-3e38,"radius":0.001,"samples":[{"vertex":5}]})"));
  EXPECT_EQ(s.strokeCount(), 2u);
}

// radius 1e-300 made the constraint grid's cell index overflow a signed
// integer (UB; Release said the constraint points coincide, not why).
TEST_F(SessionHostileTest, ARadiusBelowWhatTheSceneResolvesIsRefusedByName) {
  const scene::Scene scene = scene::load(testing::asset("static/spot.glb"));
  Session s(context(), scene,
            edit::parseStrokeLog(R"({"locshade":1,"units":"diagonal","strokes":[]})", "l"),
            testing::smallFrames());
  const std::string message = errorMessage([&] {
    s.apply(strokeOf(R"({"frame":0,"brush":"dark","radius":1e-300,"samples":[{"vertex":5}]})"));
  });
  EXPECT_CONTAINS(message, "strokes[0].radius: 1e-300 of the diagonal (");
  EXPECT_CONTAINS(message,
                  " scene units) is below the smallest brush this scene resolves, 1e-06 "
                  "of its size ");
  EXPECT_EQ(s.strokeCount(), 0u);
  EXPECT_CONTAINS(
      errorMessage([&] {
        s.apply(strokeOf(R"({"frame":0,"brush":"dark","radius":1e30,"samples":[{"vertex":5}]})"));
      }),
      "strokes[0].radius: 1e+30 of the diagonal");
}

// Offsets are built too: a log at the stroke cap with a keyframe per stroke
// would hold a key buffer per stroke. What --max-memory leaves beside the
// scene bounds them; the stroke past it is undone and refused.
TEST_F(SessionHostileTest, StrokesPastTheMemoryLeftForThemAreRefused) {
  const scene::Scene scene = scene::load(testing::asset("static/spot.glb"));
  SessionSettings settings = testing::smallFrames();
  const std::uint64_t keyBytes = scene.primitive(scene.instances[0]).vertexCount() * 4;
  settings.strokeMemory = 5 * keyBytes + keyBytes / 2;
  Session s(context(), scene, edit::StrokeLog{}, settings);
  std::string message;
  int frame = 0;
  for (; frame < 10 && message.empty(); ++frame) {
    const edit::Stroke stroke = strokeOf(R"({"frame":)" + std::to_string(frame) +
                                         R"(,"brush":"intensity","magnitude":0.1,"radius":0.05,)"
                                         R"("samples":[{"vertex":5}]})");
    message = errorMessage([&] { s.apply(stroke); });
    if (message == "<no error>") message.clear();
  }
  EXPECT_EQ(frame, 6) << message;  // five keyframes fit, the sixth does not
  EXPECT_EQ(s.strokeCount(), 5u);
  EXPECT_EQ(s.keyframes().size(), 5u);
  EXPECT_CONTAINS(message, "strokes[5]: the edit would hold ");
  EXPECT_CONTAINS(message, " of offsets and undo records, past the ");
  EXPECT_CONTAINS(message, "that --max-memory leaves beside the scene (nothing changed;");
  EXPECT_LE(s.offsets().bytes() + s.undoBytes(), settings.strokeMemory);
}

// What the file declares, costed: a few hundred bytes asking for 44.7
// million zero vertices are refused, naming the accessor; every bundled
// asset fits the default budget many times over.
TEST(SessionHostile, MemoryEstimateRefusesWhatIsBuiltNotOnlyWhatIsDecoded) {
  scene::DeclaredScene zeros;
  scene::DeclaredPrimitive p;
  p.where = "meshes[0].primitives[0]";
  p.position = "meshes[0].primitives[0].attributes.POSITION (accessors[0])";
  p.vertices = p.indices = 44'739'240;
  p.instances = 1;
  zeros.primitives.push_back(p);
  const MemoryEstimate e = estimateMemory(zeros, FrameMemory{});
  EXPECT_GT(e.total(), kDefaultMaxMemory);
  EXPECT_GT(e.scene, std::uint64_t{2} << 30);  // the decoded arrays alone
  EXPECT_GT(e.bvh, e.topology);
  const std::string message =
      errorMessage([&] { checkMemory(zeros, FrameMemory{}, kDefaultMaxMemory, "zeros.gltf"); });
  EXPECT_CONTAINS(message,
                  "zeros.gltf: meshes[0].primitives[0].attributes.POSITION (accessors[0]): "
                  "44739240 vertices and 14913080 triangles (1 instance(s)); the scene "
                  "would need about ");
  EXPECT_CONTAINS(message, "at 1280x720, over --max-memory 4 GiB");
  // Instancing multiplies what is built per instance (GPU buffers, BVHs).
  scene::DeclaredScene many = zeros;
  many.primitives[0].vertices = many.primitives[0].indices = 30'000;
  const std::uint64_t one = estimateMemory(many, FrameMemory{}).total();
  many.primitives[0].instances = 10'000;
  EXPECT_GT(estimateMemory(many, FrameMemory{}).total(), 100 * one);
  // Frames: 16384 x 16384 half-float frames are gigabytes each; the message
  // names what costs most.
  const FrameMemory huge{16384, 16384, true, false};
  EXPECT_GT(estimateMemory(scene::DeclaredScene{}, huge).frames, kDefaultMaxMemory);
  scene::DeclaredScene small = many;
  small.primitives[0].instances = 1;
  EXPECT_CONTAINS(errorMessage([&] { checkMemory(small, huge, kDefaultMaxMemory, "s.glb"); }),
                  "s.glb: the frames at 16384x16384 (half-float) take 22 GiB; the scene would "
                  "need about 22");
  small.imageBytes = std::uint64_t{4} << 30;
  EXPECT_CONTAINS(
      errorMessage([&] { checkMemory(small, FrameMemory{}, kDefaultMaxMemory, "s.glb"); }),
      "s.glb: the base colour images take 8 GiB decoded");
  for (const char* asset : {"LeePerrySmith/LeePerrySmith.glb", "CesiumMan/CesiumMan.gltf",
                            "RobotExpressive/RobotExpressive.glb", "static/spot.glb"}) {
    scene::LoadOptions options;
    std::uint64_t total = 0;
    options.beforeDecoding = [&](const scene::DeclaredScene& d) {
      total = estimateMemory(d, FrameMemory{}).total();
    };
    scene::load(testing::asset(asset), options);
    EXPECT_GT(total, 0u) << asset;
    EXPECT_LT(total, kDefaultMaxMemory / 8) << asset << ": " << describeBytes(total);
  }
}

}  // namespace
}  // namespace locshade::session
