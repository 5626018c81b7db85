// Light-direction keys and expression keys on the GPU: each light key
// reproduced bit for bit at its direction, the compose pass against its fp64
// twin (session/compose_twin.h), expression deltas at weights 0,
// 0.5 and 1, undo and redo exact, and the stress layouts (64 light keys, 20
// expression deltas).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "edit/light_keys.h"
#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"
#include "session/compose_twin.h"
#include "session/session.h"
#include "testing/assets.h"
#include "testing/gpu.h"
#include "testing/session.h"

namespace locshade::session {
namespace {

namespace fs = std::filesystem;

using testing::smallFrames;

edit::StrokeLog sampleLog(const std::string& name) {
  return edit::parseStrokeLog(testing::readFile(testing::sourceDir() / "strokes" / name), name);
}

std::vector<float> floatsOf(const gpu::Buffer& b, std::size_t n) {
  const auto data = b.as<const float>();
  return {data.begin(), data.begin() + static_cast<std::ptrdiff_t>(n)};
}

bool bitEqual(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// The frame's offsets the raster pass gets for `instance` (layered: the
// composed buffer), from a session or an editor.
std::vector<float> frameOffsets(const std::vector<render::OffsetBinding>& b,
                                const OffsetStore& store, std::size_t instance) {
  EXPECT_EQ(b[instance].next, nullptr);
  return floatsOf(*b[instance].buffer, store.floatsPerKeyframe(instance));
}
std::vector<float> frameOffsets(Session& s, int frame, std::size_t instance) {
  return frameOffsets(s.offsetsAt(s.frame(frame)), s.offsets(), instance);
}
std::vector<float> frameOffsets(Editor& editor, int frame, std::size_t instance) {
  return frameOffsets(editor.offsetsAt(frame), editor.offsets(), instance);
}

// The fp32 compose pass against its fp64 twin: each value is a sum of at most
// K weighted key values, each product and sum rounded once in fp32 (relative
// 2^-24), so |gpu - fp64| <= (K + 1) * 2^-24 * sum |w x| <= 1e-6 * (K + 1) * max |x|.
void expectComposeMatchesTwin(FrameComposer& composer, const OffsetStore& store,
                              std::size_t instance, int frame, const FrameLayers& layers,
                              std::size_t keys) {
  const std::vector<render::OffsetBinding> b = composer.blendFrame(frame, layers);
  const auto data = b[instance].buffer->as<const float>();
  const std::size_t columns = store.columns().size();
  double largest = 0.0;
  for (std::size_t i = 0; i < store.floatsPerKeyframe(instance); ++i)
    largest = std::max(largest, double(std::abs(data[i])));
  const double tolerance = 1e-6 * double(keys + 1) * std::max(largest, 1.0);
  const std::vector<std::vector<double>> perLight = composer.lightWeights(layers);
  for (std::uint32_t v = 0; v < store.vertexCount(instance); ++v)
    for (std::uint32_t c = 0; c < columns; ++c) {
      const double twin = composeTwin(store, instance, frame, layers, perLight, v, c);
      ASSERT_NEAR(data[std::size_t{v} * columns + c], twin, tolerance)
          << "vertex " << v << " column " << c;
    }
}

class SessionLayersTest : public testing::GpuTest {};

// The Lee orbit sample: at each light key's frame (the light at exactly the
// key's direction) the frame's offsets are that key's, bit for bit; between
// keys they match the fp64 twin; the weights of the frame sum to 1.
TEST_F(SessionLayersTest, LightKeysAreReproducedExactlyAndBlendAsTheTwin) {
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  testing::EditorRig rig(context(), lee, sampleLog("lee-light-orbit.json"));
  for (std::size_t i = 0; i < rig.log.strokes.size(); ++i) {
    const StrokeRecord r = rig.apply(i);
    EXPECT_EQ(r.key, edit::KeyKind::Light);
    EXPECT_GE(r.fracCOk, 0.99);
  }
  const OffsetStore& store = rig.editor.offsets();
  FrameComposer& composer = rig.editor.composer();
  ASSERT_EQ(store.lightKeys().size(), 4u);
  ASSERT_TRUE(store.keyframes().empty());
  for (std::size_t k = 0; k < 4; ++k) {
    const int frame = store.lightKeys()[k].frame;
    EXPECT_TRUE(bitEqual(frameOffsets(rig.editor, frame, 0), store.lightKeyOffsets(0, k)))
        << "light key " << k << " at frame " << frame;
  }
  for (int frame : {6, 12, 30, 45, 60, 84, 90}) {
    const FrameLayers layers = frameLayersAt(lee, rig.shot.frame(frame).state());
    const std::vector<std::vector<double>> w = composer.lightWeights(layers);
    double sum = 0.0;
    for (double x : w[0]) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-14) << "frame " << frame;
    expectComposeMatchesTwin(composer, store, 0, frame, layers, 4);
  }
}

// A fine sweep of the light between two keys (1e-3 rad steps) moves no offset
// by more than the weights' slope bound allows: |Δo| <= 2 p / θ · step · max|key|.
TEST_F(SessionLayersTest, OffsetsAreContinuousAlongALightSweep) {
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  testing::EditorRig rig(context(), lee, sampleLog("lee-light-orbit.json"));
  for (std::size_t i = 0; i < rig.log.strokes.size(); ++i) rig.apply(i);
  const OffsetStore& store = rig.editor.offsets();
  const glm::dvec3 a = store.lightKeys()[0].direction, b = store.lightKeys()[1].direction;
  const double angle = std::acos(glm::dot(a, b));
  double largestKey = 0.0;
  for (std::size_t k = 0; k < 4; ++k)
    for (float x : store.lightKeyOffsets(0, k))
      largestKey = std::max(largestKey, double(std::abs(x)));
  const double step = 1e-3;
  const glm::dvec3 axis = glm::normalize(b - a * glm::dot(a, b));
  std::vector<float> previous;
  double largestJump = 0.0;
  for (double t = 0.0; t <= angle; t += step) {
    FrameLayers layers;
    layers.lightDirections = {std::cos(t) * a + std::sin(t) * axis};
    const std::vector<render::OffsetBinding> bind = rig.editor.composer().blendFrame(0, layers);
    std::vector<float> now = floatsOf(*bind[0].buffer, store.floatsPerKeyframe(0));
    if (!previous.empty())
      for (std::size_t i = 0; i < now.size(); ++i)
        largestJump = std::max(largestJump, double(std::abs(now[i] - previous[i])));
    previous = std::move(now);
  }
  EXPECT_LE(largestJump, 2.0 * edit::kLightKeyPower / angle * step * largestKey + 1e-6);
  EXPECT_GT(largestJump, 0.0);
}

// RobotExpressive's Angry face: the delta is 0 at weight 0 (bit for bit: no
// morph term), in the painted state at weight 1, the mean at 0.5.
TEST_F(SessionLayersTest, ExpressionDeltaFollowsTheMorphWeight) {
  const scene::Scene robot = scene::load(testing::asset("RobotExpressive/RobotExpressive.glb"));
  testing::EditorRig rig(context(), robot, sampleLog("robot-angry-brow.json"));
  const StrokeRecord r = rig.apply(0);
  EXPECT_EQ(r.key, edit::KeyKind::Expression);
  EXPECT_GE(r.fracCOk, 0.99);
  const OffsetStore& store = rig.editor.offsets();
  ASSERT_EQ(store.deltas().size(), 1u);
  const std::size_t instance = store.deltas()[0].instance;
  const int target = store.deltas()[0].target;
  const std::size_t n = store.floatsPerKeyframe(instance);
  const auto at = [&](float w) {
    FrameLayers layers;
    layers.morphWeights.assign(store.instanceCount(), {});
    layers.morphWeights[instance].assign(3, 0.0f);
    layers.morphWeights[instance][static_cast<std::size_t>(target)] = w;
    return floatsOf(*rig.editor.composer().blendFrame(12, layers)[instance].buffer, n);
  };
  const std::vector<float> zero = at(0.0f), one = at(1.0f), half = at(0.5f);
  EXPECT_TRUE(bitEqual(zero, std::vector<float>(n, 0.0f)));
  EXPECT_TRUE(bitEqual(one, store.deltaOffsets(0)));
  double changed = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(half[i], 0.5 * (double(zero[i]) + double(one[i])), 1e-6) << "float " << i;
    changed = std::max(changed, double(std::abs(one[i])));
  }
  EXPECT_GT(changed, 0.05);
  // the shot's own frames: weight 0 at frame 0 and 48, 1 from 12 to 36
  EXPECT_TRUE(bitEqual(frameOffsets(rig.editor, 0, instance), zero));
  EXPECT_TRUE(bitEqual(frameOffsets(rig.editor, 24, instance), one));
  EXPECT_TRUE(bitEqual(frameOffsets(rig.editor, 48, instance), zero));
}

// Undo puts every layer back bit for bit; redo returns exactly.
TEST_F(SessionLayersTest, UndoAndRedoAreExactForLightAndExpressionKeys) {
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  const edit::StrokeLog log = sampleLog("lee-light-orbit.json");
  Session s(context(), lee, log, smallFrames());
  // a time stroke first, then light keys on top of it
  edit::Stroke timed = log.strokes[0];
  timed.key = edit::KeyKind::Time;
  timed.brush = edit::Brush::Intensity;
  timed.magnitude = -0.2;
  timed.band = 0.0;
  timed.refine.reset();
  s.apply(timed);
  const std::vector<float> timeOnly = s.offsets().keyframeOffsets(0, 0);
  s.apply(log.strokes[0]);
  s.apply(log.strokes[1]);
  const OffsetStore& store = s.offsets();
  const std::vector<float> key1 = store.lightKeyOffsets(0, 1);
  const std::vector<float> frame12 = frameOffsets(s, 12, 0);
  s.undo();
  EXPECT_EQ(store.lightKeys().size(), 1u);
  s.undo();
  EXPECT_EQ(store.lightKeys().size(), 0u);
  EXPECT_FALSE(store.layered());
  EXPECT_TRUE(bitEqual(s.offsets().keyframeOffsets(0, 0), timeOnly));
  s.redo();
  s.redo();
  EXPECT_TRUE(bitEqual(store.lightKeyOffsets(0, 1), key1));
  EXPECT_TRUE(bitEqual(frameOffsets(s, 12, 0), frame12));

  const scene::Scene robot = scene::load(testing::asset("RobotExpressive/RobotExpressive.glb"));
  const edit::StrokeLog face = sampleLog("robot-angry-brow.json");
  Session r(context(), robot, face, smallFrames());
  r.apply(face.strokes[0]);
  const std::vector<float> delta = r.offsets().deltaOffsets(0);
  r.undo();
  EXPECT_TRUE(r.offsets().deltas().empty());
  EXPECT_FALSE(r.offsets().layered());
  r.redo();
  EXPECT_TRUE(bitEqual(r.offsets().deltaOffsets(0), delta));
}

// Stress at the store: 64 light keys over the sphere (random offsets) and 20
// expression deltas on one instance, composed against the fp64 twin; each
// light key reproduced exactly at its direction.
TEST_F(SessionLayersTest, SixtyFourLightKeysAndTwentyDeltas) {
  const std::uint32_t vertices = 1000;
  OffsetStore store(context(), {vertices});
  FrameComposer composer(store);
  store.addColumn({0, edit::Channel::Diffuse});
  store.addColumn({0, edit::Channel::Specular});
  store.addInstance(0);
  std::mt19937 random(64);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < 64; ++k) {
    const double y = 1.0 - 2.0 * (k + 0.5) / 64;
    const double rr = std::sqrt(1.0 - y * y);
    const glm::dvec3 direction{rr * std::cos(golden * k), y, rr * std::sin(golden * k)};
    store.insert(store.prepare(KeyRef::lightKey(0, direction, k), composer));
    for (float& x : store.lightKey(0, static_cast<std::size_t>(k)).as<float>()) x = value(random);
  }
  for (int j = 0; j < 20; ++j) {
    store.insert(store.prepare(KeyRef::delta(0, j), composer));
    for (float& x : store.delta(static_cast<std::size_t>(j)).as<float>()) x = value(random);
  }
  for (std::size_t k = 0; k < 64; k += 9) {
    FrameLayers at;
    at.lightDirections = {store.lightKeys()[k].direction};
    EXPECT_TRUE(
        bitEqual(floatsOf(*composer.blendFrame(0, at)[0].buffer, store.floatsPerKeyframe(0)),
                 store.lightKeyOffsets(0, k)))
        << "light key " << k;
  }
  std::uniform_real_distribution<float> weight(0.0f, 1.0f);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 3; ++trial) {
    FrameLayers layers;
    layers.lightDirections = {
        glm::normalize(glm::dvec3(normal(random), normal(random), normal(random)))};
    layers.morphWeights = {std::vector<float>(20)};
    for (float& w : layers.morphWeights[0]) w = weight(random);
    expectComposeMatchesTwin(composer, store, 0, 0, layers, 64 + 20);
  }
}

// The fp64 stress layouts on the GPU: keys 1e-4 rad apart, an opposite key,
// three keys with the light exactly between them; each key exact, the blend
// as the twin.
TEST_F(SessionLayersTest, CloseOppositeAndEquidistantKeysOnTheGpu) {
  const std::uint32_t vertices = 500;
  std::mt19937 random(4);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  // A store with one key per direction (random offsets) and its composer.
  struct Keyed {
    std::unique_ptr<OffsetStore> store;
    std::unique_ptr<FrameComposer> composer;
  };
  const auto storeWith = [&](const std::vector<glm::dvec3>& keys) {
    Keyed out{std::make_unique<OffsetStore>(context(), std::vector<std::uint32_t>{vertices}), {}};
    OffsetStore& store = *out.store;
    out.composer = std::make_unique<FrameComposer>(store);
    store.addColumn({0, edit::Channel::Diffuse});
    store.addInstance(0);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      store.insert(store.prepare(KeyRef::lightKey(0, keys[k], static_cast<int>(k)), *out.composer));
      for (float& x : store.lightKey(0, k).as<float>()) x = value(random);
    }
    return out;
  };
  const glm::dvec3 a{std::sin(0.3), 0.0, -std::cos(0.3)};
  const glm::dvec3 b{std::sin(0.3 + 1e-4), 0.0, -std::cos(0.3 + 1e-4)};
  const Keyed close = storeWith({a, b, -a});
  for (std::size_t k = 0; k < 3; ++k) {
    FrameLayers at;
    at.lightDirections = {close.store->lightKeys()[k].direction};
    EXPECT_TRUE(bitEqual(floatsOf(*close.composer->blendFrame(0, at)[0].buffer, vertices),
                         close.store->lightKeyOffsets(0, k)))
        << "key " << k;
  }
  for (double t : {0.3 + 2e-5, 0.3 + 5e-5, 0.3 + 1e-3, 1.9}) {
    FrameLayers layers;
    layers.lightDirections = {glm::dvec3(std::sin(t), 0.0, -std::cos(t))};
    expectComposeMatchesTwin(*close.composer, *close.store, 0, 0, layers, 3);
  }
  const Keyed three = storeWith({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  FrameLayers centre;
  centre.lightDirections = {glm::normalize(glm::dvec3(1, 1, 1))};
  const std::vector<std::vector<double>> weights = three.composer->lightWeights(centre);
  for (double w : weights[0]) EXPECT_NEAR(w, 1.0 / 3.0, 1e-15);
  expectComposeMatchesTwin(*three.composer, *three.store, 0, 0, centre, 3);
}

// A static scene's shot lasts to the log's last light, camera or expression
// key, whatever its strokes (a live session's shot is resolved before any);
// without keys it has one frame.
TEST_F(SessionLayersTest, StaticShotLastsToTheLogsLastKey) {
  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  edit::StrokeLog log = sampleLog("lee-light-orbit.json");
  EXPECT_EQ(resolveShot(log, lee, 16.0 / 9.0).frameCount, 97);
  log.strokes.clear();
  EXPECT_EQ(resolveShot(log, lee, 16.0 / 9.0).frameCount, 97);
  log.lights->front().keys.clear();
  EXPECT_EQ(resolveShot(log, lee, 16.0 / 9.0).frameCount, 1);
  log.expressions.push_back({std::string("Angry"), {{0, 0.0}, {30, 1.0}}});
  EXPECT_THROW(resolveShot(log, lee, 16.0 / 9.0), Error);  // Lee has no morph targets
}

// Refusals name the field and change nothing: an expression no mesh has, a
// stroke's expression its primitive lacks, a light key on a point light.
TEST_F(SessionLayersTest, RefusalsNameTheField) {
  const scene::Scene robot = scene::load(testing::asset("RobotExpressive/RobotExpressive.glb"));
  edit::StrokeLog log = sampleLog("robot-angry-brow.json");
  log.expressions[0].expression = std::string("Angri");
  try {
    Session s(context(), robot, log, smallFrames());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  R"(expressions[0].expression: no mesh has morph target "Angri" (the scene's )"
                  R"(morph targets: "Angry", "Surprised", "Sad"))"),
              std::string::npos)
        << e.what();
  }
  log = sampleLog("robot-angry-brow.json");
  Session s(context(), robot, log, smallFrames());
  edit::Stroke stroke = log.strokes[0];
  stroke.samples = {edit::ScreenSample{{0.5, 0.85}}};  // the torso: no morph targets
  try {
    s.apply(stroke);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("strokes[0].expression: the painted primitive"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(s.offsets().layered());
  EXPECT_FALSE(s.canUndo());

  const scene::Scene lee = scene::load(testing::asset("LeePerrySmith/LeePerrySmith.glb"));
  edit::StrokeLog point = sampleLog("lee-light-orbit.json");
  point.lights = std::vector<edit::LightSpec>{{edit::LightSpec::Type::Point, {0, 5, 10}}};
  Session p(context(), lee, point, smallFrames());
  try {
    p.apply(point.strokes[0]);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("strokes[0].key: a light key follows the direction of "
                                         "a directional light, and light 0 is not directional"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(p.offsets().layered());
}

}  // namespace
}  // namespace locshade::session
