// No NaN or Inf in any buffer: gpu::checkFinite itself, the context flag that
// enables it, and NaN inputs injected through the API (a light direction, a
// morph weight, an intensity brush's magnitude) caught after the pass that
// first writes them, with an error naming the pass, the instance and the index.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "edit/stroke_log.h"
#include "error.h"
#include "gpu/buffer.h"
#include "gpu/finite.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "session/editor.h"
#include "session/shot.h"
#include "testing/assets.h"
#include "testing/gpu.h"

namespace locshade {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// A context in the suite's validation mode with the check on whatever the
// build type (an "off" run of a release build would otherwise disable it).
gpu::Context& checkingContext() {
  static std::unique_ptr<gpu::Context> context = [] {
    gpu::ContextOptions options;
    options.validation = testing::validationFromEnvironment();
    options.checkFinite = true;
    return std::make_unique<gpu::Context>(options);
  }();
  return *context;
}

class FiniteTest : public ::testing::Test {
 protected:
  gpu::Context& context() { return checkingContext(); }
  void SetUp() override { context().clearValidationMessages(); }
  void TearDown() override {
    const auto messages = context().validationMessages();
    EXPECT_TRUE(messages.empty()) << messages.size() << " validation message(s), first: "
                                  << (messages.empty() ? "" : messages.front());
  }
};

// The message of the Error `f` throws ("" and a failure when none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::Runtime);
    std::cout << "[ caught  ] " << e.what() << "\n";
    return e.what();
  }
  ADD_FAILURE() << "no locshade::Error thrown";
  return "";
}

TEST_F(FiniteTest, CheckNamesPassFirstIndexAndCount) {
  gpu::Buffer b(context(), 12 * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "values");
  for (std::size_t i = 0; i < 12; ++i) b.as<float>()[i] = static_cast<float>(i) - 5.5f;
  EXPECT_NO_THROW(gpu::checkFinite(b, 12, "unit"));
  b.as<float>()[7] = kNan;
  b.as<float>()[9] = -std::numeric_limits<float>::infinity();
  const std::string message = errorOf([&] { gpu::checkFinite(b, 12, "unit", 3); });
  EXPECT_NE(message.find("GPU pass unit wrote a non-finite value: float 7 of 12 is nan"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("(vertex 2, component 1 of 3)"), std::string::npos) << message;
  EXPECT_NE(message.find("2 non-finite floats in all"), std::string::npos) << message;
  // Only the first floatCount floats are the pass's output.
  EXPECT_NO_THROW(gpu::checkFinite(b, 7, "unit"));
  b.as<float>()[7] = std::numeric_limits<float>::infinity();
  EXPECT_NE(errorOf([&] { gpu::checkFinite(b, 8, "unit"); }).find("float 7 of 8 is +inf"),
            std::string::npos);
}

TEST_F(FiniteTest, FlagDefaultsOnWithValidationOrInDebugBuilds) {
  gpu::ContextOptions options;
  options.checkFinite = false;
  EXPECT_FALSE(gpu::Context(options).checkFinite());
  options.checkFinite.reset();
#ifdef NDEBUG
  EXPECT_FALSE(gpu::Context(options).checkFinite());
#else
  EXPECT_TRUE(gpu::Context(options).checkFinite());
#endif
  gpu::ContextOptions validated;
  validated.validation = gpu::Validation::Core;
  EXPECT_TRUE(gpu::Context(validated).checkFinite());
  // Disabled: the context-gated check lets anything through.
  gpu::Buffer b(context(), 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  b.as<float>()[0] = kNan;
  options.checkFinite = false;
  EXPECT_NO_THROW(gpu::checkFinite(gpu::Context(options), b, 4, "unit"));
  EXPECT_THROW(gpu::checkFinite(context(), b, 4, "unit"), Error);
}

struct Frame {
  scene::Pose pose;
  render::FrameState state;
};

Frame frameOf(const scene::Scene& scene, double aspect) {
  Frame f;
  const int animation = scene.animations.empty() ? -1 : 0;
  f.pose = scene::evaluatePose(scene, animation, 0.0);
  const scene::Bounds bounds = scene::sceneBounds(scene, f.pose);
  const render::ViewSetup view = render::sceneViewSetup(
      scene, f.pose, render::frameSubject(scene, f.pose, bounds, aspect, render::UpAxis::Y));
  f.state.camera = view.camera;
  f.state.lights = view.lights;
  f.state.bounds = bounds;
  return f;
}

render::RenderSettings tiny() {
  render::RenderSettings s;
  s.width = 32;
  s.height = 32;
  return s;
}

// A NaN light direction: the deform pass is clean, the terms pass is not.
// A frame, whose vertex stage computes the terms where the CPU cannot read
// them, is stopped before it draws, naming the frame block it would read.
TEST_F(FiniteTest, NanLightDirectionIsCaughtAfterTermsPass) {
  const scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  render::Renderer renderer(context(), scene, tiny());
  Frame f = frameOf(scene, renderer.aspect());
  f.state.pose = &f.pose;
  ASSERT_FALSE(f.state.lights.empty());
  EXPECT_NO_THROW(renderer.render(f.state));
  EXPECT_NO_THROW(renderer.computePasses(f.state));
  const glm::dvec3 direction = f.state.lights[0].direction;
  f.state.lights[0].direction.y = std::numeric_limits<double>::quiet_NaN();
  const std::string message = errorOf([&] { renderer.computePasses(f.state); });
  EXPECT_NE(message.find("GPU pass terms (instance 0) wrote a non-finite value: float 0 of "),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("is nan (vertex 0, component 0 of 2)"), std::string::npos) << message;
  const std::string frame = errorOf([&] { renderer.render(f.state); });
  // lights[0].direction.y: float 5 of the frame block (layout.h GpuLight).
  EXPECT_NE(frame.find("GPU pass toon frame block would read a non-finite input: float 5 of "),
            std::string::npos)
      << frame;
  // The next valid frame renders again.
  f.state.lights[0].direction = direction;
  EXPECT_NO_THROW(renderer.computePasses(f.state));
  EXPECT_NO_THROW(renderer.render(f.state));
}

// A NaN morph weight poisons every deformed position.
TEST_F(FiniteTest, NanMorphWeightIsCaughtAfterDeformPass) {
  const scene::Scene scene =
      scene::load(testing::asset("AnimatedMorphSphere/AnimatedMorphSphere.gltf"));
  render::Renderer renderer(context(), scene, tiny());
  Frame f = frameOf(scene, renderer.aspect());
  f.state.pose = &f.pose;
  EXPECT_NO_THROW(renderer.computePasses(f.state));
  const auto node = static_cast<std::size_t>(scene.instances.at(0).node);
  ASSERT_FALSE(f.pose.weights.at(node).empty());
  f.pose.weights[node][0] = kNan;
  const std::string message = errorOf([&] { renderer.computePasses(f.state); });
  EXPECT_NE(message.find("GPU pass deform (instance 0) positions wrote a non-finite value"),
            std::string::npos)
      << message;
}

// An intensity stroke whose magnitude is NaN (set through the API: JSON has
// no NaN) is caught after the intensity pass, before it reaches a frame.
TEST_F(FiniteTest, NanBrushMagnitudeIsCaughtAfterIntensityPass) {
  edit::StrokeLog log = edit::parseStrokeLog(
      R"({"locshade":1,"units":"diagonal","strokes":[)"
      R"({"frame":0,"brush":"intensity","magnitude":0.5,"radius":0.1,"samples":[{"vertex":300}]}]})",
      "nan.json");
  const scene::Scene scene = scene::load(testing::asset("static/spot.glb"));
  const session::Shot shot = session::resolveShot(log, scene, 1.0);
  render::Renderer renderer(context(), scene, tiny());
  session::EditorSettings options;
  session::Editor editor(context(), renderer, shot, options);
  for (std::size_t i = 0; i < log.strokes.size(); ++i) editor.check(log.strokes[i], i);
  log.strokes[0].magnitude = std::numeric_limits<double>::quiet_NaN();
  const std::string message = errorOf([&] { editor.apply(log.strokes[0], 0); });
  EXPECT_NE(message.find("GPU pass intensity (instance 0) wrote a non-finite value"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace locshade
