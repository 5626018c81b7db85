#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include "clock.h"
#include "gpu/check.h"
#include "gpu/finite.h"
#include "render/check_outputs.h"
#include "render/palette.h"
#include "render/toon_pipeline.h"
#include "scene/srgb.h"
#include "shaders/deform_comp.h"
#include "shaders/layout.h"
#include "shaders/terms_comp.h"

namespace locshade::render {

namespace layout = gpu::layout;

namespace {

std::uint32_t lightsOf(const FrameState& frame) {
  return static_cast<std::uint32_t>(std::min<std::size_t>(frame.lights.size(), layout::kMaxLights));
}

}  // namespace

std::uint32_t lightTypeCode(LightState::Type type) {
  switch (type) {
    case LightState::Type::Directional:
      return layout::kLightDirectional;
    case LightState::Type::Point:
      return layout::kLightPoint;
    case LightState::Type::Spot:
      return layout::kLightSpot;
  }
  return layout::kLightDirectional;
}

// One toon pipeline variant (toon_pipeline.h) on the shared raster layout:
// binding 0 the frame block, 1 the joint block, 2 the palette, all uniform
// buffers (read as constants, or gathered at a per-vertex or per-pixel index;
// llvmpipe bounds-checks every storage-buffer load).
struct Renderer::Raster {
  gpu::GraphicsPipeline pipeline;
  Raster(gpu::Context& context, const gpu::PipelineLayout& layout,
         const gpu::GraphicsPipelineDesc& desc)
      : pipeline(context, layout, desc) {}
};

Renderer::Renderer(gpu::Context& context, const scene::Scene& scene, const RenderSettings& settings)
    : context_(context),
      scene_(scene),
      settings_(settings),
      gpuScene_(context, scene),
      frameData_(context, sizeof(layout::FrameData),
                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, "frame"),
      // Binding 10 (the joint block) is a uniform buffer.
      deform_(context.computePipeline(locshade_spv_deform_comp, 11, sizeof(layout::DeformPush),
                                      "deform", 1u << 10)),
      // The frame block stays a storage buffer here: bound as a uniform buffer
      // to a compute pass, lavapipe 22.3 kept ~0.4 MB more heap per frame.
      terms_(
          context.computePipeline(locshade_spv_terms_comp, 4, sizeof(layout::TermsPush), "terms")),
      rasterLayout_(context, 3, sizeof(layout::ToonPush),
                    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0b111u),
      target_(context, settings.width, settings.height,
              settings.floatColor ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R8G8B8A8_UNORM) {}

Renderer::~Renderer() = default;

void Renderer::writeFrameData(const FrameState& frame) {
  layout::FrameData data{};
  const std::size_t count = std::min<std::size_t>(frame.lights.size(), layout::kMaxLights);
  for (std::size_t l = 0; l < count; ++l) {
    const LightState& src = frame.lights[l];
    layout::GpuLight& dst = data.lights[l];
    dst.position = glm::vec4(glm::vec3(src.position), static_cast<float>(lightTypeCode(src.type)));
    dst.direction = glm::vec4(glm::vec3(src.direction), 0.0f);
    dst.color = glm::vec4(glm::vec3(src.color), 1.0f);
    dst.cone = glm::vec4(static_cast<float>(src.cosOuter), static_cast<float>(src.cosInner),
                         static_cast<float>(src.range), 0.0f);
  }
  data.eye = glm::vec4(glm::vec3(frame.camera.eye), 1.0f);
  data.counts = glm::uvec4(static_cast<std::uint32_t>(count),
                           frame.shading.continuous ? layout::kToneContinuous : layout::kToneToon,
                           static_cast<std::uint32_t>(frame.view), 0u);
  data.shading = glm::vec4(frame.shading.threshold, frame.shading.specularThreshold,
                           frame.shading.shininess, frame.shading.shadeLevel);
  data.specular = glm::vec4(frame.shading.specularColor, 0.0f);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&data);
  if (lastFrameData_.size() != sizeof(data) ||
      !std::equal(bytes, bytes + sizeof(data), lastFrameData_.begin())) {
    frameData_.write(&data, sizeof(data));
    lastFrameData_.assign(bytes, bytes + sizeof(data));
    ++frameDataVersion_;
  }
}

// Joint matrices and morph weights of this frame's pose.
void Renderer::writePerFrameInputs(const FrameState& frame, std::uint64_t& uploaded) {
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    const scene::Instance& inst = scene_.instances[i];
    InstanceBuffers& b = gpuScene_.instances()[i];
    if (b.skinned) {
      const int skin = scene_.nodes[static_cast<std::size_t>(inst.node)].skin;
      std::vector<glm::mat4> joints = scene::jointMatrices(scene_, *frame.pose, skin);
      if (joints != b.lastJoints) {
        b.jointMatrices.write(std::span<const glm::mat4>(joints));
        uploaded += joints.size() * sizeof(glm::mat4);
        b.lastJoints = std::move(joints);
        ++b.inputsVersion;
      }
    }
    if (b.morphTargets > 0) {
      const auto& w = frame.pose->weights[static_cast<std::size_t>(inst.node)];
      std::vector<float> weights(b.morphTargets, 0.0f);
      for (std::size_t t = 0; t < weights.size() && t < w.size(); ++t) weights[t] = w[t];
      if (weights != b.lastWeights) {
        b.morphWeights.write(std::span<const float>(weights));
        uploaded += weights.size() * sizeof(float);
        b.lastWeights = std::move(weights);
        ++b.inputsVersion;
      }
    }
  }
}

bool Renderer::usesPalette(const InstanceBuffers& b, const FrameState& frame) const {
  return settings_.flatColorPalette && b.flatColor && !frame.shading.continuous &&
         (frame.view == ViewMode::Toon || frame.view == ViewMode::Unedited);
}

// Palettes follow the frame data (light colours, shading parameters).
void Renderer::writePalettes(const FrameState& frame, std::uint64_t& uploaded) {
  for (InstanceBuffers& b : gpuScene_.instances()) {
    if (!usesPalette(b, frame) || b.paletteFrame == frameDataVersion_) continue;
    const Palette palette =
        toonPalette(glm::dvec3(b.baseColor), frame.lights, frame.shading, !settings_.floatColor);
    b.palette.write(palette.data(), sizeof(palette));
    uploaded += sizeof(palette);
    b.paletteFrame = frameDataVersion_;
  }
}

bool Renderer::vertexStageSkins(const InstanceBuffers& b) const {
  return settings_.skinInVertexStage && b.skinned && b.uniformJoints && b.morphTargets == 0;
}

void Renderer::runCompute(const FrameState& frame, bool deformAll, bool terms, FrameTimings& t) {
  runDeform(frame, deformAll, t);
  if (terms) runTerms(frame, t);
}

void Renderer::runDeform(const FrameState& frame, bool deformAll, FrameTimings& t) {
  const gpu::Buffer& dummy = gpuScene_.dummy();
  auto& instances = gpuScene_.instances();
  // Which instances need a pass, decided before recording: no submit at all
  // when none does (a frame the vertex stage poses entirely).
  std::vector<std::pair<std::size_t, layout::DeformPush>> deforms;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    InstanceBuffers& b = instances[i];
    if (!b.deforms()) continue;  // rigid primitives are never dispatched
    if (!deformAll && vertexStageSkins(b)) continue;
    layout::DeformPush push{};
    push.model = scene::instanceMatrix(scene_, *frame.pose, scene_.instances[i]);
    if (b.deformValid && b.deformedInputs == b.inputsVersion && push.model == b.deformedModel) {
      ++t.passesSkipped;  // same joints, weights and matrix: pos/nrm already hold the result
      continue;
    }
    b.deformValid = true;
    b.deformedInputs = b.inputsVersion;
    b.deformedModel = push.model;
    ++b.geometryVersion;
    const std::uint32_t skin = !b.skinned        ? layout::kSkinNone
                               : b.uniformJoints ? layout::kSkinUniform
                                                 : layout::kSkinStorage;
    push.counts = glm::uvec4(b.vertexCount, b.morphTargets, skin, b.morphNormals ? 1u : 0u);
    deforms.emplace_back(i, push);
  }
  if (!deforms.empty()) {
    const auto start = Clock::now();
    context_.submit([&](VkCommandBuffer cb) {
      for (const auto& [i, push] : deforms) {
        const InstanceBuffers& b = instances[i];
        deform_.dispatch(
            cb,
            {&b.restPos, &b.restNrm, b.skinned ? &b.joints : &dummy,
             b.skinned ? &b.weights : &dummy, b.skinned ? &b.jointMatrices : &dummy,
             b.morphTargets ? &b.morphPos : &dummy, b.morphNormals ? &b.morphNrm : &dummy,
             b.morphTargets ? &b.morphWeights : &dummy, &b.pos, &b.nrm,
             b.uniformJoints ? &b.jointMatrices : &gpuScene_.uniformDummy()},
            &push, gpu::groupsFor(b.vertexCount, layout::kGroupSize));
      }
      gpu::passBarrier(cb);  // for the terms pass; the raster pass has its own
    });
    t.deformMs = msSince(start);
    t.deformDispatches += static_cast<std::uint32_t>(deforms.size());
    poseGeneration_ += deforms.size();
    for (const auto& d : deforms) checkDeformOutputs(context_, instances[d.first], d.first);
  }
}

void Renderer::runTerms(const FrameState& frame, FrameTimings& t) {
  auto& instances = gpuScene_.instances();
  const std::uint32_t lights = lightsOf(frame);
  std::vector<std::pair<std::size_t, layout::TermsPush>> shades;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    InstanceBuffers& b = instances[i];
    layout::TermsPush push{};
    push.model = b.deforms() ? glm::mat4(1.0f)
                             : scene::instanceMatrix(scene_, *frame.pose, scene_.instances[i]);
    if (!b.deforms() && push.model != b.rigidModel) {
      b.rigidModel = push.model;
      ++b.geometryVersion;
    }
    if (b.termsValid && b.termsGeometry == b.geometryVersion && b.termsFrame == frameDataVersion_) {
      ++t.passesSkipped;  // same geometry, lights and eye: the terms are current
      continue;
    }
    b.termsValid = true;
    b.termsGeometry = b.geometryVersion;
    b.termsFrame = frameDataVersion_;
    push.counts = glm::uvec4(b.vertexCount, lights, 0u, 0u);
    shades.emplace_back(i, push);
  }
  if (shades.empty()) return;
  const auto start = Clock::now();
  context_.submit([&](VkCommandBuffer cb) {
    for (const auto& [i, push] : shades) {
      const InstanceBuffers& b = instances[i];
      terms_.dispatch(cb, {&b.shadedPos(), &b.shadedNrm(), &frameData_, &b.terms}, &push,
                      gpu::groupsFor(b.vertexCount, layout::kGroupSize));
    }
    gpu::passBarrier(cb);
  });
  t.termsMs = msSince(start);
  t.termDispatches += static_cast<std::uint32_t>(shades.size());
  poseGeneration_ += shades.size();
  for (const auto& s : shades) checkTermsOutputs(context_, instances[s.first], s.first, lights);
}

const Renderer::Raster& Renderer::rasterFor(const ToonVariant& variant) {
  std::unique_ptr<Raster>& slot = rasters_[variant.specialization()];
  if (!slot)
    slot = std::make_unique<Raster>(context_, rasterLayout_,
                                    toonPipelineDesc(variant, target_.colorFormat()));
  return *slot;
}

ToonDraw Renderer::toonDraw(const FrameState& frame, std::size_t instance) const {
  const InstanceBuffers& b = gpuScene_.instances()[instance];
  const gpu::Buffer& zero = gpuScene_.dummy();
  ToonDraw d;
  ToonVariant& v = d.variant;
  v.view = static_cast<std::uint32_t>(frame.view);
  v.tone = frame.shading.continuous ? layout::kToneContinuous : layout::kToneToon;
  v.lights = std::max(lightsOf(frame), 1u);
  v.encodeSrgb = !settings_.floatColor;
  v.palette = usesPalette(b, frame);
  for (std::uint32_t l = 0; l < lightsOf(frame); ++l)
    v.lightTypes |= lightTypeCode(frame.lights[l].type) << (2 * l);
  v.source = !b.deforms()          ? layout::kVertexRigid
             : vertexStageSkins(b) ? layout::kVertexSkinned
                                   : layout::kVertexDeformed;
  // The unedited view draws with the offsets left out.
  const OffsetBinding* offsets = frame.view != ViewMode::Unedited &&
                                         instance < frame.offsets.size() &&
                                         frame.offsets[instance].buffer
                                     ? &frame.offsets[instance]
                                     : nullptr;
  if (offsets) {
    v.offsetColumns = offsets->columns;
    v.offsetKeys = offsets->next ? 2u : 1u;
    v.slotColumn = offsets->slotColumn;
  }

  const glm::dmat4 viewProj =
      projectionMatrix(frame.camera, aspect(), frame.bounds) * viewMatrix(frame.camera);
  // The node transform places rigid and morph-only primitives (here or in
  // deform.comp); a skin's joints place skinned ones, and glTF ignores the
  // skinned mesh's node transform.
  const glm::dmat4 model =
      b.skinned
          ? glm::dmat4(1.0)
          : glm::dmat4(scene::instanceMatrix(scene_, *frame.pose, scene_.instances[instance]));
  if (v.source == layout::kVertexRigid) {
    d.push.clipFromLocal = glm::mat4(viewProj * model);  // composed in double
    const glm::mat4 rows = glm::transpose(glm::mat4(model));
    for (int r = 0; r < 3; ++r) d.push.worldFromLocal[r] = rows[r];
  } else {
    d.push.clipFromLocal = glm::mat4(viewProj);  // skinned and deformed vertices are world space
    for (int r = 0; r < 3; ++r) d.push.worldFromLocal[r] = glm::mat4(1.0f)[r];
  }
  d.push.params.x = offsets ? offsets->weight : 0.0f;
  if (b.doubleSided) d.cull = VK_CULL_MODE_NONE;
  // A mirroring transform turns the front faces clockwise (glTF's winding).
  if (glm::determinant(glm::dmat3(model)) < 0.0) d.frontFace = VK_FRONT_FACE_CLOCKWISE;

  const bool skinned = v.source == layout::kVertexSkinned;
  const bool rest = v.source != layout::kVertexDeformed;
  d.jointBlock = skinned ? &b.jointMatrices : &gpuScene_.uniformDummy();
  d.palette = v.palette ? &b.palette : &gpuScene_.uniformDummy();
  d.streams[kStreamPosition] = rest ? &b.restPos : &b.pos;
  d.streams[kStreamNormal] = rest ? &b.restNrm : &b.nrm;
  d.streams[kStreamColor] = &b.colors;
  d.streams[kStreamJoints] = skinned ? &b.joints : &zero;
  d.streams[kStreamWeights] = skinned ? &b.weights : &zero;
  d.streams[kStreamKeyA] = offsets ? offsets->buffer : &zero;
  d.streams[kStreamKeyB] = offsets && offsets->next ? offsets->next : &zero;
  d.streams[kStreamZero] = &zero;
  return d;
}

void Renderer::recordRaster(VkCommandBuffer cb, const FrameState& frame) {
  // Positions and normals of deform.comp and the editor's offsets (written by
  // compute passes of earlier submits) are fetched as vertex attributes.
  VkMemoryBarrier fetch{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  fetch.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  fetch.dstAccessMask = VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT;
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_VERTEX_INPUT_BIT,
                       0, 1, &fetch, 0, nullptr, 0, nullptr);
  target_.begin(cb, clearColor());
  VkPipeline bound = VK_NULL_HANDLE;
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    const InstanceBuffers& b = gpuScene_.instances()[i];
    if (b.indexCount == 0) continue;
    const ToonDraw d = toonDraw(frame, i);
    const VkPipeline pipeline = rasterFor(d.variant).pipeline.handle();
    if (pipeline != bound) vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    bound = pipeline;
    rasterLayout_.bind(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, {&frameData_, d.jointBlock, d.palette},
                       &d.push, sizeof(d.push));
    bindToonStreams(cb, d);
    vkCmdSetCullMode(cb, d.cull);
    vkCmdSetFrontFace(cb, d.frontFace);
    vkCmdBindIndexBuffer(cb, b.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cb, b.indexCount, 1, 0, 0, 0);
  }
  target_.endAndCopy(cb);
}

VkClearColorValue Renderer::clearColor() const {
  const glm::vec4 c = settings_.background;
  // The 8-bit target stores sRGB-encoded values (toon.frag encodes), the
  // float target linear ones (IEC 61966-2-1 decoding).
  const auto linear = [](float v) { return scene::srgbToLinear(v); };
  if (!settings_.floatColor) return {{c.r, c.g, c.b, c.a}};
  return {{linear(c.r), linear(c.g), linear(c.b), c.a}};
}

void Renderer::computePasses(const FrameState& frame, FrameTimings* timings) {
  FrameTimings t;
  const auto start = Clock::now();
  writeFrameData(frame);
  writePerFrameInputs(frame, t.uploadedBytes);
  t.uploadedBytes += sizeof(layout::FrameData);
  runCompute(frame, true, true, t);
  t.submitWaitMs = msSince(start);
  if (timings) *timings = t;
}

FrameImage Renderer::render(const FrameState& frame, FrameTimings* timings) {
  FrameTimings t;
  const auto start = Clock::now();
  writeFrameData(frame);
  writePerFrameInputs(frame, t.uploadedBytes);
  writePalettes(frame, t.uploadedBytes);
  t.uploadedBytes += sizeof(layout::FrameData);
  checkVertexStageInputs(context_, gpuScene_, frameData_,
                         [&](const InstanceBuffers& b) { return vertexStageSkins(b); });
  runCompute(frame, false, false, t);
  const auto rasterStart = Clock::now();
  context_.submit([&](VkCommandBuffer cb) { recordRaster(cb, frame); });
  t.rasterMs = msSince(rasterStart);

  const auto readbackStart = Clock::now();
  FrameImage image;
  image.width = settings_.width;
  image.height = settings_.height;
  image.isFloat = settings_.floatColor;
  const gpu::Buffer& rb = target_.readback();
  const auto* bytes = static_cast<const std::uint8_t*>(rb.mapped());
  image.pixels.assign(bytes, bytes + rb.size());
  t.readbackMs = msSince(readbackStart);
  t.submitWaitMs = msSince(start);
  if (timings) *timings = t;
  return image;
}

double OffsetBinding::slotValue(std::uint32_t vertex, std::uint32_t slot) const {
  const std::int32_t c = slotColumn.at(slot);
  if (!buffer || c < 0) return 0.0;
  const std::size_t at = std::size_t{vertex} * columns + static_cast<std::size_t>(c);
  const double a = buffer->as<const float>()[at];
  if (!next) return a;
  return a + double(weight) * (double(next->as<const float>()[at]) - a);
}

}  // namespace locshade::render
