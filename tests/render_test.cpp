// GPU per-frame passes against their fp64 CPU twins, and golden frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "gpu/pipeline.h"
#include "gpu/target.h"
#include "io/image.h"
#include "render/reference_terms.h"
#include "render/renderer.h"
#include "render/toon_pipeline.h"
#include "render/triangle_order.h"
#include "scene/load.h"
#include "shaders/capture_toon_frag.h"
#include "shaders/capture_toon_vert.h"
#include "shaders/layout.h"
#include "testing/assets.h"
#include "testing/gltf_builder.h"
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
  const render::ViewSetup view = render::sceneViewSetup(
      scene, p.pose, render::frameSubject(scene, rest, bounds, aspect, render::UpAxis::Y));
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

// Unchanged inputs are neither uploaded nor recomputed. A frame that the
// vertex stage skins dispatches no compute pass and leaves the posed buffers
// (and poseGeneration) alone; the editor's computePasses still deforms after
// such a frame uploaded new joints.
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
  EXPECT_EQ(first.deformDispatches + first.termDispatches, 0u);  // the vertex stage skins
  EXPECT_EQ(renderer.poseGeneration(), 0u);
  EXPECT_GT(first.uploadedBytes, sizeof(gpu::layout::FrameData));
  EXPECT_EQ(second.uploadedBytes, sizeof(gpu::layout::FrameData));  // counted, not rewritten
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_GT(first.rasterMs, 0.0);
  EXPECT_EQ(first.deformMs, 0.0);  // no compute submit ran

  // The editor's passes at that pose, twice: the second finds both current.
  render::FrameTimings posing, again;
  renderer.computePasses(posed.frame, &posing);
  renderer.computePasses(posed.frame, &again);
  EXPECT_EQ(posing.deformDispatches, 1u);
  EXPECT_EQ(posing.termDispatches, 1u);
  EXPECT_EQ(renderer.poseGeneration(), 2u);
  EXPECT_EQ(again.deformDispatches + again.termDispatches, 0u);
  EXPECT_EQ(again.passesSkipped, 2u);
  EXPECT_LE(compareWithReference(renderer, posed).position, 1e-5);

  // A frame at a new pose uploads its joints without deforming; the editor's
  // next passes at that pose see that pos/nrm are older than the joints.
  Posed next = poseAt(scene, 10, renderer.aspect());
  next.frame.pose = &next.pose;
  render::FrameTimings third, fourth;
  renderer.render(next.frame, &third);
  EXPECT_EQ(renderer.poseGeneration(), 2u);
  renderer.computePasses(next.frame, &fourth);
  EXPECT_EQ(fourth.deformDispatches, 1u);
  const PassErrors e = compareWithReference(renderer, next);
  EXPECT_LE(e.position, 1e-5);
  EXPECT_LE(e.lambert, 1e-5);
}

// With skinning left to deform.comp, a frame deforms once per new pose.
TEST_F(RenderTest, ComputeSkinningDeformsOncePerPose) {
  const scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  render::RenderSettings settings;
  settings.width = 64;
  settings.height = 64;
  settings.skinInVertexStage = false;
  render::Renderer renderer(context(), scene, settings);
  Posed posed = poseAt(scene, 9, renderer.aspect());
  posed.frame.pose = &posed.pose;
  render::FrameTimings first, second;
  renderer.render(posed.frame, &first);
  renderer.render(posed.frame, &second);
  EXPECT_EQ(first.deformDispatches, 1u);
  EXPECT_EQ(first.termDispatches, 0u);  // the terms are the vertex stage's
  EXPECT_GT(first.deformMs, 0.0);
  EXPECT_EQ(second.deformDispatches, 0u);
  EXPECT_EQ(second.passesSkipped, 1u);
  EXPECT_EQ(renderer.poseGeneration(), 1u);
  EXPECT_LE(compareWithReference(renderer, posed).position, 1e-5);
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

// ---- the raster pass's vertex stage against the fp64 references ----------

// Captures toon_vertex.glsl's results for every vertex of an instance: the
// renderer's own draw description (variant, push constants, joint block,
// vertex streams) with tests/shaders/capture_toon.vert, one point per vertex.
constexpr std::size_t kCaptureFloats = 26;  // capture_toon.vert

struct CapturedVertex {
  glm::dvec4 clip;
  glm::dvec3 world, normal;
  glm::dvec4 lambert, blinn, diffuseOffset, specularOffset;
};

std::vector<CapturedVertex> captureVertexStage(gpu::Context& context, render::Renderer& renderer,
                                               const render::FrameState& frame,
                                               std::size_t instance) {
  const render::ToonDraw d = renderer.toonDraw(frame, instance);
  gpu::GraphicsPipelineDesc desc = render::toonPipelineDesc(d.variant, VK_FORMAT_R8G8B8A8_UNORM);
  desc.vertexSpirv = locshade_spv_capture_toon_vert;
  desc.fragmentSpirv = locshade_spv_capture_toon_frag;
  desc.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  const gpu::PipelineLayout layout(context, 3, sizeof(gpu::layout::ToonPush),
                                   VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                                   0b011u);
  const gpu::GraphicsPipeline pipeline(context, layout, desc);
  gpu::RenderTarget target(context, 4, 4, VK_FORMAT_R8G8B8A8_UNORM);
  const std::uint32_t n = renderer.gpuScene().instances()[instance].vertexCount;
  gpu::Buffer out(context, n * kCaptureFloats * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                  "capture");
  context.submit([&](VkCommandBuffer cb) {
    target.begin(cb);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.handle());
    layout.bind(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, {&renderer.frameData(), d.jointBlock, &out},
                &d.push, sizeof(d.push));
    render::bindToonStreams(cb, d);
    vkCmdDraw(cb, n, 1, 0, 0);
    target.endAndCopy(cb);
    VkMemoryBarrier host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    host.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &host, 0, nullptr, 0, nullptr);
  });
  const auto f = out.as<float>();
  std::vector<CapturedVertex> result(n);
  for (std::uint32_t v = 0; v < n; ++v) {
    const float* c = &f[v * kCaptureFloats];
    CapturedVertex& r = result[v];
    r.clip = glm::dvec4(c[0], c[1], c[2], c[3]);
    r.world = glm::dvec3(c[4], c[5], c[6]);
    r.normal = glm::dvec3(c[7], c[8], c[9]);
    r.lambert = glm::dvec4(c[10], c[11], c[12], c[13]);
    r.blinn = glm::dvec4(c[14], c[15], c[16], c[17]);
    r.diffuseOffset = glm::dvec4(c[18], c[19], c[20], c[21]);
    r.specularOffset = glm::dvec4(c[22], c[23], c[24], c[25]);
  }
  return result;
}

// Two keyframes of offsets, [vertex][columns] floats in [-1, 1], as vertex buffers.
struct OffsetKeys {
  gpu::Buffer a, b;
  std::uint32_t columns;
  OffsetKeys(gpu::Context& context, std::uint32_t vertices, std::uint32_t columnCount)
      : a(context, sizeof(float) * vertices * columnCount,
          VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "keyA"),
        b(context, sizeof(float) * vertices * columnCount,
          VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "keyB"),
        columns(columnCount) {
    for (std::size_t k = 0; k < std::size_t{vertices} * columnCount; ++k) {
      a.as<float>()[k] = static_cast<float>(std::sin(0.37 * double(k)));
      b.as<float>()[k] = static_cast<float>(std::cos(0.21 * double(k)));
    }
  }
};

// Max errors of one capture against the fp64 references: positions over the
// bounds' diagonal, clip coordinates over |w|, the rest absolute.
struct StageErrors {
  double position = 0, clip = 0, normal = 0, lambert = 0, blinn = 0, offset = 0;
  std::string worst;  // where the largest term error is, for the failure message
};

StageErrors compareStage(const std::vector<CapturedVertex>& got, const scene::Scene& scene,
                         const Posed& posed, std::size_t instance, double aspect,
                         const render::OffsetBinding* offsets) {
  StageErrors e;
  const scene::DeformedVertices ref =
      scene::deformReference(scene, posed.pose, scene.instances[instance]);
  const std::vector<double> terms =
      render::shadingTermsReference(ref, posed.frame.lights, posed.frame.camera.eye);
  const glm::dmat4 viewProj =
      render::projectionMatrix(posed.frame.camera, aspect, posed.frame.bounds) *
      render::viewMatrix(posed.frame.camera);
  const std::size_t lights = posed.frame.lights.size();
  const double diagonal = posed.frame.bounds.diagonal();
  for (std::size_t v = 0; v < got.size(); ++v) {
    const CapturedVertex& g = got[v];
    e.position = std::max(e.position, glm::length(g.world - ref.positions[v]) / diagonal);
    e.normal = std::max(e.normal, glm::length(g.normal - ref.normals[v]));
    const glm::dvec4 clip = viewProj * glm::dvec4(ref.positions[v], 1.0);
    e.clip = std::max(e.clip, glm::length(g.clip - clip) / std::abs(clip.w));
    for (std::size_t l = 0; l < lights; ++l) {
      const double dl = std::abs(g.lambert[int(l)] - terms[(v * lights + l) * 2]);
      if (dl > e.lambert)
        e.worst = "vertex " + std::to_string(v) + " light " + std::to_string(l) + ": L.N " +
                  std::to_string(g.lambert[int(l)]) + " vs " +
                  std::to_string(terms[(v * lights + l) * 2]);
      e.lambert = std::max(e.lambert, dl);
      e.blinn = std::max(e.blinn, std::abs(g.blinn[int(l)] - terms[(v * lights + l) * 2 + 1]));
      for (int channel = 0; channel < 2; ++channel) {
        // fp64 twin of the keyframe blend: a + t (b - a), 0 where unedited.
        double expected = 0.0;
        const int column = offsets ? offsets->slotColumn[2 * l + std::size_t(channel)] : -1;
        if (column >= 0) {
          const std::size_t k = v * offsets->columns + std::size_t(column);
          const double a = offsets->buffer->as<float>()[k];
          const double b = offsets->next ? double(offsets->next->as<float>()[k]) : a;
          expected = a + double(offsets->weight) * (b - a);
        }
        const double gotOffset = channel == 0 ? g.diffuseOffset[int(l)] : g.specularOffset[int(l)];
        e.offset = std::max(e.offset, std::abs(gotOffset - expected));
      }
    }
  }
  return e;
}

// A frame with three lights (the scene's or default one, a point, a spot), so
// every light type and more than one light run through the vertex stage.
void addLights(Posed& posed) {
  const scene::Bounds& b = posed.frame.bounds;
  render::LightState point;
  point.type = render::LightState::Type::Point;
  point.position = b.centre() + glm::dvec3(0.0, b.diagonal(), 0.5 * b.diagonal());
  render::LightState spot;
  spot.type = render::LightState::Type::Spot;
  spot.position = b.centre() + glm::dvec3(b.diagonal(), 0.0, b.diagonal());
  spot.direction = glm::normalize(b.centre() - spot.position);
  spot.cosOuter = std::cos(0.5);
  spot.cosInner = std::cos(0.2);
  posed.frame.lights.push_back(point);
  posed.frame.lights.push_back(spot);
}

// Tolerances: positions, normals and terms as the compute passes' (1e-5, fp32
// arithmetic on unit-scale values); clip coordinates within 1e-5 of |w|; the
// blended offsets within 1e-6 (one fp32 mix of values in [-1, 1]).
void expectStageWithin(const StageErrors& e, const std::string& what) {
  EXPECT_LE(e.position, 1e-5) << what;
  EXPECT_LE(e.clip, 1e-5) << what;
  EXPECT_LE(e.normal, 1e-5) << what;
  EXPECT_LE(e.lambert, 1e-5) << what << ", worst at " << e.worst;
  EXPECT_LE(e.blinn, 1e-5) << what;
  EXPECT_LE(e.offset, 1e-6) << what;
}

// Skinned in the vertex stage, and (the same instance) from deform.comp's
// output, with two offset keys blended in the vertex stage.
TEST_F(RenderTest, VertexStageSkinningTermsAndBlendMatchFp64Reference) {
  const scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  for (const bool inVertexStage : {true, false}) {
    render::RenderSettings settings;
    settings.width = 64;
    settings.height = 64;
    settings.skinInVertexStage = inVertexStage;
    render::Renderer renderer(context(), scene, settings);
    const std::uint32_t n = renderer.gpuScene().instances()[0].vertexCount;
    const OffsetKeys keys(context(), n, 5);  // columns 4 of the second vec4 too
    for (int frame : {0, 19, 33}) {
      Posed posed = poseAt(scene, frame, renderer.aspect());
      posed.frame.pose = &posed.pose;
      addLights(posed);
      render::OffsetBinding offsets{&keys.a,
                                    &keys.b,
                                    0.3f + 0.01f * float(frame),
                                    keys.columns,
                                    {4, 0, -1, 2, 1, -1, -1, -1}};
      posed.frame.offsets = {offsets};
      renderer.computePasses(posed.frame);  // uploads; deform.comp's output for the second case
      const auto got = captureVertexStage(context(), renderer, posed.frame, 0);
      EXPECT_EQ(renderer.toonDraw(posed.frame, 0).variant.source,
                inVertexStage ? gpu::layout::kVertexSkinned : gpu::layout::kVertexDeformed);
      expectStageWithin(compareStage(got, scene, posed, 0, renderer.aspect(), &offsets),
                        std::string(inVertexStage ? "vertex-stage" : "deform.comp") +
                            " skinning, frame " + std::to_string(frame));
    }
  }
}

// Rigid instances through their matrices, one offset buffer used as it is
// (one column per slot, [vertex][kOffsetSlots]: OffsetBinding's default).
TEST_F(RenderTest, VertexStageRigidInstancesMatchFp64Reference) {
  const scene::Scene scene = scene::load(testing::asset("BoxAnimated/BoxAnimated.glb"));
  render::RenderSettings settings;
  settings.width = 32;
  settings.height = 32;
  render::Renderer renderer(context(), scene, settings);
  Posed posed = poseAt(scene, 20, renderer.aspect());
  posed.frame.pose = &posed.pose;
  addLights(posed);
  std::vector<std::unique_ptr<OffsetKeys>> keys;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    keys.push_back(std::make_unique<OffsetKeys>(
        context(), renderer.gpuScene().instances()[i].vertexCount, gpu::layout::kOffsetSlots));
    posed.frame.offsets.push_back({&keys.back()->a});  // the default layout, no second key
  }
  renderer.computePasses(posed.frame);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    ASSERT_EQ(renderer.toonDraw(posed.frame, i).variant.source, gpu::layout::kVertexRigid);
    const auto got = captureVertexStage(context(), renderer, posed.frame, i);
    expectStageWithin(
        compareStage(got, scene, posed, i, renderer.aspect(), &posed.frame.offsets[i]),
        "instance " + std::to_string(i));
  }
}

// The two skinning paths draw the same frame: the vertex stage's skinning
// against deform.comp's (same arithmetic; the normal is normalised once
// instead of twice, so at most a few threshold pixels may flip).
TEST_F(RenderTest, VertexStageAndComputeSkinningDrawTheSameFrame) {
  const scene::Scene scene = scene::load(testing::asset("CesiumMan/CesiumMan.gltf"));
  render::RenderSettings settings;
  settings.width = 320;
  settings.height = 240;
  render::Renderer stage(context(), scene, settings);
  settings.skinInVertexStage = false;
  render::Renderer compute(context(), scene, settings);
  for (int frame : {0, 24}) {
    Posed posed = poseAt(scene, frame, stage.aspect());
    posed.frame.pose = &posed.pose;
    const render::FrameImage a = stage.render(posed.frame);
    const render::FrameImage b = compute.render(posed.frame);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    std::size_t differ = 0, maxDiff = 0;
    for (std::size_t p = 0; p < a.pixels.size(); ++p) {
      const std::size_t d = std::size_t(std::abs(int(a.pixels[p]) - int(b.pixels[p])));
      differ += d > 1;
      maxDiff = std::max(maxDiff, d);
    }
    // 1 channel value in 10,000 (a handful of pixels on a shading boundary).
    EXPECT_LE(differ, a.pixels.size() / 10000) << "frame " << frame << ", max diff " << maxDiff;
  }
}

// The palette (render/palette.h: each pixel's colour made once per frame in
// double) against toon.frag's per-pixel shade() in fp32 on flat-coloured
// assets, with one and with three lights. Tolerance: one 8-bit step on a
// channel (the two round the same colour differently only when it lies
// within ~1e-6 of a rounding boundary), on at most 1 channel value in 1,000.
TEST_F(RenderTest, PaletteMatchesPerPixelShading) {
  for (const char* asset : {"RiggedFigure/RiggedFigure.gltf", "BoxAnimated/BoxAnimated.glb"}) {
    const scene::Scene scene = scene::load(testing::asset(asset));
    render::RenderSettings settings;
    settings.width = 160;
    settings.height = 120;
    render::Renderer palette(context(), scene, settings);
    settings.flatColorPalette = false;
    render::Renderer perPixel(context(), scene, settings);
    for (const bool threeLights : {false, true}) {
      Posed posed = poseAt(scene, 10, palette.aspect());
      posed.frame.pose = &posed.pose;
      if (threeLights) addLights(posed);
      bool anyPalette = false;
      for (std::size_t i = 0; i < scene.instances.size(); ++i)
        anyPalette = anyPalette || palette.toonDraw(posed.frame, i).variant.palette;
      ASSERT_TRUE(anyPalette) << asset << " has no flat-coloured instance";
      const render::FrameImage a = palette.render(posed.frame);
      const render::FrameImage b = perPixel.render(posed.frame);
      ASSERT_EQ(a.pixels.size(), b.pixels.size());
      std::size_t differ = 0, maxDiff = 0, drawn = 0;
      for (std::size_t p = 0; p < a.pixels.size(); ++p) {
        const std::size_t d = std::size_t(std::abs(int(a.pixels[p]) - int(b.pixels[p])));
        differ += d > 0;
        maxDiff = std::max(maxDiff, d);
        drawn += p % 4 == 3 && a.pixels[p] == 255;
      }
      EXPECT_GT(drawn, a.pixels.size() / 4 / 50) << asset;
      EXPECT_LE(maxDiff, 1u) << asset << (threeLights ? ", three lights" : ", one light");
      EXPECT_LE(differ, a.pixels.size() / 1000)
          << asset << (threeLights ? ", three lights" : ", one light");
    }
  }
}

// Tipsify keeps every triangle with its winding and, on a mesh whose
// triangles come in no useful order, cuts the vertices lavapipe shades again.
// Pixels covered when one triangle in the z = 0 plane, seen from +z by the
// default camera, is drawn: wound `indices` (0, 1, 2 faces the camera), its
// material single- or double-sided, its node scaled by `scaleX`.
std::size_t coveredPixels(gpu::Context& context, const std::vector<std::uint16_t>& indices,
                          bool doubleSided, float scaleX, const std::string& name,
                          bool morphed = false) {
  testing::GltfBuilder b = testing::triangleBuilder(testing::kTriangle, indices);
  if (morphed) {  // a morph target of zero deltas: deform.comp places the vertices
    const int deltas = b.addAccessor(std::vector<float>(9, 0.0f), testing::kFloat, "VEC3", 3);
    b.doc()["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", deltas}}};
    b.doc()["meshes"][0]["weights"] = {0.5};
  }
  b.doc()["materials"] = {{{"doubleSided", doubleSided}}};
  b.doc()["meshes"][0]["primitives"][0]["material"] = 0;
  b.doc()["nodes"][0]["scale"] = {scaleX, 1.0f, 1.0f};
  const std::filesystem::path path = testing::tempDir() / (name + ".gltf");
  std::ofstream(path) << b.gltf().dump();
  const scene::Scene scene = scene::load(path);
  render::RenderSettings settings;
  settings.width = 64;
  settings.height = 64;
  render::Renderer renderer(context, scene, settings);
  Posed posed = poseAt(scene, 0, renderer.aspect());
  posed.frame.pose = &posed.pose;
  const render::FrameImage image = renderer.render(posed.frame);
  EXPECT_EQ(renderer.toonDraw(posed.frame, 0).variant.source,
            morphed ? gpu::layout::kVertexDeformed : gpu::layout::kVertexRigid)
      << name;
  std::size_t covered = 0;
  for (std::size_t p = 3; p < image.pixels.size(); p += 4) covered += image.pixels[p] != 0;
  return covered;
}

// glTF's doubleSided: back faces of single-sided materials are culled, of
// double-sided ones drawn; a mirroring node (negative determinant) turns the
// front faces clockwise, so its triangle is culled exactly when unmirrored
// winding would face away.
TEST_F(RenderTest, BackFacesAreCulledUnlessTheMaterialIsDoubleSided) {
  const std::vector<std::uint16_t> front{0, 1, 2}, back{0, 2, 1};
  const std::size_t drawn = coveredPixels(context(), front, false, 1.0f, "front");
  EXPECT_GT(drawn, 200u);  // about half of the 64 x 64 frame the camera fits it in
  EXPECT_EQ(coveredPixels(context(), back, false, 1.0f, "back"), 0u);
  EXPECT_EQ(coveredPixels(context(), back, true, 1.0f, "back-double"), drawn);
  // Mirrored, the triangle covers other pixel centres: compare with itself
  // drawn double-sided.
  const std::size_t mirrored =
      coveredPixels(context(), front, true, -1.0f, "front-mirrored-double");
  EXPECT_GT(mirrored, 200u);
  EXPECT_EQ(coveredPixels(context(), front, false, -1.0f, "front-mirrored"), mirrored);
  EXPECT_EQ(coveredPixels(context(), back, false, -1.0f, "back-mirrored"), 0u);
  EXPECT_EQ(coveredPixels(context(), back, true, -1.0f, "back-mirrored-double"), mirrored);
  // A morph-only primitive, mirrored: deform.comp applies the node transform.
  EXPECT_EQ(coveredPixels(context(), front, false, -1.0f, "front-mirrored-morph", true), mirrored);
  EXPECT_EQ(coveredPixels(context(), back, false, -1.0f, "back-mirrored-morph", true), 0u);
  EXPECT_EQ(coveredPixels(context(), back, false, 1.0f, "back-morph", true), 0u);
  EXPECT_EQ(coveredPixels(context(), front, false, 1.0f, "front-morph", true), drawn);
}

TEST_F(RenderTest, TriangleOrderKeepsTrianglesAndCutsRepeatedShading) {
  // A 100 x 100 grid, its triangles shuffled deterministically.
  constexpr std::uint32_t kSide = 100;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (std::uint32_t y = 0; y + 1 < kSide; ++y)
    for (std::uint32_t x = 0; x + 1 < kSide; ++x) {
      const std::uint32_t v = y * kSide + x;
      triangles.push_back({v, v + 1, v + kSide});
      triangles.push_back({v + 1, v + kSide + 1, v + kSide});
    }
  for (std::size_t i = triangles.size() - 1; i > 0; --i)
    std::swap(triangles[i], triangles[(i * 2654435761u) % (i + 1)]);
  std::vector<std::uint32_t> indices;
  for (const auto& t : triangles) indices.insert(indices.end(), t.begin(), t.end());

  const std::vector<std::uint32_t> order =
      render::tipsify(indices, std::size_t{kSide} * kSide, render::kRasterCacheSize);
  ASSERT_EQ(order.size(), indices.size());
  // The same triangles, each as it was (rotations would keep the winding too,
  // but tipsify emits the vertices in their stored order).
  std::vector<std::array<std::uint32_t, 3>> before = triangles, after;
  for (std::size_t i = 0; i < order.size(); i += 3)
    after.push_back({order[i], order[i + 1], order[i + 2]});
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  EXPECT_EQ(before, after);

  const std::size_t shuffled = render::modelledVertexShading(indices);
  const std::size_t ordered = render::modelledVertexShading(order);
  EXPECT_LT(ordered, shuffled / 2) << shuffled << " -> " << ordered;
  EXPECT_GE(ordered, std::size_t{kSide} * kSide);  // every vertex at least once
  EXPECT_TRUE(render::tipsify({}, 0, render::kRasterCacheSize).empty());
}

}  // namespace
}  // namespace locshade
