// GPU per-frame passes against their fp64 CPU twins, and golden frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include "io/image.h"
#include "render/reference_terms.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "shaders/layout.h"
#include "testing/assets.h"
#include "testing/golden.h"
#include "testing/gpu.h"

namespace locshade {
namespace {

using testing::GpuTest;

struct Posed {
  scene::Pose pose;
  render::FrameState frame;
};

Posed poseAt(const scene::Scene& scene, int frame, double aspect) {
  Posed p;
  const scene::Pose rest = scene::evaluatePose(scene, scene.animations.empty() ? -1 : 0, 0.0);
  const scene::Bounds bounds = scene::sceneBounds(scene, rest);
  p.pose =
      scene::evaluatePose(scene, scene.animations.empty() ? -1 : 0, scene::frameTime(frame, 24.0));
  const render::ViewSetup view = render::sceneViewSetup(scene, p.pose, bounds, aspect);
  p.frame.camera = view.camera;
  p.frame.lights = view.lights;
  p.frame.bounds = bounds;
  return p;
}

std::vector<float> readFloats(const gpu::Buffer& buffer, std::size_t count) {
  const auto all = buffer.as<float>();
  return {all.begin(), all.begin() + static_cast<std::ptrdiff_t>(count)};
}

// Max position error over the mesh diagonal, max normal and term errors.
struct PassErrors {
  double position = 0.0;
  double normal = 0.0;
  double lambert = 0.0;
  double blinn = 0.0;
};

PassErrors compareWithReference(render::Renderer& renderer, const Posed& posed) {
  PassErrors e;
  const scene::Scene& scene = renderer.scene();
  const double diagonal = posed.frame.bounds.diagonal();
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const render::InstanceBuffers& b = renderer.gpuScene().instances()[i];
    const scene::DeformedVertices ref =
        scene::deformReference(scene, posed.pose, scene.instances[i]);
    const std::vector<double> terms =
        render::shadingTermsReference(ref, posed.frame.lights, posed.frame.camera.eye);
    const std::size_t n = b.vertexCount;
    const std::size_t lights = posed.frame.lights.size();
    const std::vector<float> gpuTerms = readFloats(b.terms, n * lights * 2);
    if (b.deforms()) {
      const std::vector<float> pos = readFloats(b.pos, n * 3);
      const std::vector<float> nrm = readFloats(b.nrm, n * 3);
      for (std::size_t v = 0; v < n; ++v) {
        const glm::dvec3 gp(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
        const glm::dvec3 gn(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]);
        e.position = std::max(e.position, glm::length(gp - ref.positions[v]) / diagonal);
        e.normal = std::max(e.normal, glm::length(gn - ref.normals[v]));
      }
    }
    for (std::size_t k = 0; k < n * lights; ++k) {
      e.lambert = std::max(e.lambert, std::abs(double(gpuTerms[2 * k]) - terms[2 * k]));
      e.blinn = std::max(e.blinn, std::abs(double(gpuTerms[2 * k + 1]) - terms[2 * k + 1]));
    }
  }
  return e;
}

class RenderTest : public GpuTest {};

TEST_F(RenderTest, ContextReportsDevice) {
  const gpu::DeviceInfo& info = context().info();
  EXPECT_FALSE(info.name.empty());
  EXPECT_FALSE(info.driverName.empty());
  EXPECT_GE(info.apiVersion, VK_API_VERSION_1_3);
  EXPECT_NE(info.describe().find(info.name), std::string::npos);
}

// Issue targets: positions within 1e-5 of the bounding-box diagonal, L.N
// within 1e-5, on a skinned asset at several frames.
TEST_F(RenderTest, SkinningAndTermsMatchFp64Reference) {
  const scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  render::RenderSettings settings;
  settings.width = 64;
  settings.height = 64;
  render::Renderer renderer(context(), scene, settings);
  for (int frame : {0, 7, 19, 33, 47}) {
    Posed posed = poseAt(scene, frame, renderer.aspect());
    posed.frame.pose = &posed.pose;
    render::FrameTimings timings;
    renderer.computePasses(posed.frame, &timings);
    EXPECT_EQ(timings.deformDispatches, 1u);
    const PassErrors e = compareWithReference(renderer, posed);
    EXPECT_LE(e.position, 1e-5) << "frame " << frame;
    EXPECT_LE(e.normal, 1e-5) << "frame " << frame;
    EXPECT_LE(e.lambert, 1e-5) << "frame " << frame;
    EXPECT_LE(e.blinn, 1e-5) << "frame " << frame;
  }
}

// A skin with more joints than deform.comp's uniform block reads its matrices
// from the storage buffer instead, with the same results. CesiumMan's skin is
// padded with unused copies of its first joint.
TEST_F(RenderTest, SkinBeyondUniformBlockMatchesFp64Reference) {
  scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  ASSERT_EQ(scene.skins.size(), 1u);
  scene::Skin& skin = scene.skins[0];
  while (skin.joints.size() <= gpu::layout::kUniformJoints) {
    skin.joints.push_back(skin.joints[0]);
    skin.inverseBind.push_back(skin.inverseBind[0]);
  }
  render::RenderSettings settings;
  settings.width = 64;
  settings.height = 64;
  render::Renderer renderer(context(), scene, settings);
  ASSERT_TRUE(renderer.gpuScene().instances()[0].skinned);
  EXPECT_FALSE(renderer.gpuScene().instances()[0].uniformJoints);
  for (int frame : {0, 19}) {
    Posed posed = poseAt(scene, frame, renderer.aspect());
    posed.frame.pose = &posed.pose;
    renderer.computePasses(posed.frame);
    const PassErrors e = compareWithReference(renderer, posed);
    EXPECT_LE(e.position, 1e-5) << "frame " << frame;
    EXPECT_LE(e.normal, 1e-5) << "frame " << frame;
    EXPECT_LE(e.lambert, 1e-5) << "frame " << frame;
  }
}

TEST_F(RenderTest, MorphTargetsMatchFp64Reference) {
  const scene::Scene scene =
      scene::load(testing::asset("AnimatedMorphSphere/AnimatedMorphSphere.gltf"));
  render::RenderSettings settings;
  settings.width = 32;
  settings.height = 32;
  render::Renderer renderer(context(), scene, settings);
  for (int frame : {0, 30, 90}) {
    Posed posed = poseAt(scene, frame, renderer.aspect());
    posed.frame.pose = &posed.pose;
    renderer.computePasses(posed.frame);
    const PassErrors e = compareWithReference(renderer, posed);
    EXPECT_LE(e.position, 1e-5) << "frame " << frame;
    EXPECT_LE(e.normal, 1e-5) << "frame " << frame;
    EXPECT_LE(e.lambert, 1e-5) << "frame " << frame;
  }
}

// A rigid scene is never dispatched to the deform pass (skip what a scene
// doesn't need), and its terms still match the reference.
TEST_F(RenderTest, RigidPrimitivesSkipDeformPass) {
  const scene::Scene scene = scene::load(testing::asset("BoxAnimated/BoxAnimated.glb"));
  render::RenderSettings settings;
  settings.width = 32;
  settings.height = 32;
  render::Renderer renderer(context(), scene, settings);
  Posed posed = poseAt(scene, 20, renderer.aspect());
  posed.frame.pose = &posed.pose;
  render::FrameTimings timings;
  renderer.computePasses(posed.frame, &timings);
  EXPECT_EQ(timings.deformDispatches, 0u);
  EXPECT_EQ(timings.termDispatches, scene.instances.size());
  EXPECT_LE(compareWithReference(renderer, posed).lambert, 1e-5);
}

// Unchanged inputs are neither uploaded nor recomputed: the same frame twice
// uploads nothing and dispatches no pass the second time, with equal pixels.
TEST_F(RenderTest, UnchangedInputsAreNotRecomputed) {
  const scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  render::RenderSettings settings;
  settings.width = 64;
  settings.height = 64;
  render::Renderer renderer(context(), scene, settings);
  Posed posed = poseAt(scene, 9, renderer.aspect());
  posed.frame.pose = &posed.pose;
  render::FrameTimings first, second;
  const render::FrameImage a = renderer.render(posed.frame, &first);
  const render::FrameImage b = renderer.render(posed.frame, &second);
  EXPECT_EQ(first.deformDispatches, 1u);
  EXPECT_GT(first.uploadedBytes, sizeof(gpu::layout::FrameData));
  EXPECT_EQ(second.deformDispatches, 0u);
  EXPECT_EQ(second.termDispatches, 0u);
  EXPECT_EQ(second.passesSkipped, 2u);
  EXPECT_EQ(second.uploadedBytes, sizeof(gpu::layout::FrameData));  // counted, not rewritten
  EXPECT_EQ(a.pixels, b.pixels);
  // A new pose is uploaded and deformed again.
  Posed next = poseAt(scene, 10, renderer.aspect());
  next.frame.pose = &next.pose;
  render::FrameTimings third;
  renderer.render(next.frame, &third);
  EXPECT_EQ(third.deformDispatches, 1u);
  EXPECT_LE(compareWithReference(renderer, next).position, 1e-5);
}

// The classes view (the browser test's reference) marks exactly the pixels
// the toon view shades as shade, lit and highlight: on an untextured figure
// (base colour 0.8) under one white light the toon colours are known.
TEST_F(RenderTest, ClassesViewMarksTheToonBands) {
  const scene::Scene scene = scene::load(testing::asset("RiggedFigure/RiggedFigure.gltf"));
  render::RenderSettings settings;
  settings.width = 160;
  settings.height = 240;
  render::Renderer renderer(context(), scene, settings);
  Posed posed = poseAt(scene, 0, renderer.aspect());
  posed.frame.pose = &posed.pose;
  posed.frame.shading.specularThreshold = 0.8f;  // low enough for highlights to show
  const render::FrameImage toon = renderer.render(posed.frame);
  posed.frame.view = render::ViewMode::Classes;
  const render::FrameImage classes = renderer.render(posed.frame);
  ASSERT_EQ(toon.pixels.size(), classes.pixels.size());
  const auto srgb8 = [](double linear) {
    const double c = std::clamp(linear, 0.0, 1.0);
    return 255.0 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055);
  };
  // Shade 0.8 x 0.4, lit 0.8, highlight 0.8 + 0.6 (clamped).
  const std::array<double, 3> expected{srgb8(0.32), srgb8(0.8), srgb8(1.4)};
  std::array<std::size_t, 3> count{};
  for (std::size_t p = 0; p < toon.pixels.size(); p += 4) {
    ASSERT_EQ(classes.pixels[p + 3], toon.pixels[p + 3]) << "pixel " << p / 4 << " coverage";
    if (toon.pixels[p + 3] == 0) continue;
    const int level = classes.pixels[p];
    ASSERT_TRUE(level == 0 || level == 128 || level == 255) << "pixel " << p / 4 << ": " << level;
    EXPECT_EQ(classes.pixels[p + 1], 0) << "pixel " << p / 4 << ": no second light";
    const std::size_t band = level == 0 ? 0 : level == 128 ? 1 : 2;
    ++count[band];
    // 1 level: the shader's pow() against std::pow.
    EXPECT_NEAR(toon.pixels[p], expected[band], 1.0)
        << "pixel " << p / 4 << " is class " << band << " but toon " << int(toon.pixels[p]);
  }
  for (std::size_t band = 0; band < 3; ++band) EXPECT_GT(count[band], 50u) << "class " << band;
}

TEST_F(RenderTest, GoldenFramesOfSkinnedAsset) {
  const scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  render::RenderSettings settings;
  settings.width = 320;
  settings.height = 240;
  render::Renderer renderer(context(), scene, settings);
  for (int frame : {0, 24}) {
    Posed posed = poseAt(scene, frame, renderer.aspect());
    posed.frame.pose = &posed.pose;
    const render::FrameImage image = renderer.render(posed.frame);
    ASSERT_EQ(image.pixels.size(), 320u * 240u * 4u);
    // Something was drawn: some opaque, some background pixels.
    std::size_t opaque = 0;
    for (std::size_t p = 3; p < image.pixels.size(); p += 4) opaque += image.pixels[p] == 255;
    EXPECT_GT(opaque, 320u * 240u / 50);
    EXPECT_LT(opaque, 320u * 240u);
    testing::compareGolden("CesiumMan_frame" + std::to_string(frame),
                           io::ImageView{image.width, image.height, false, image.pixels},
                           context().info().driverName + " " + context().info().driverInfo);
  }
}

}  // namespace
}  // namespace locshade
