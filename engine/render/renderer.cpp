#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include "gpu/check.h"
#include "render/check_outputs.h"
#include "shaders/deform_comp.h"
#include "shaders/layout.h"
#include "shaders/terms_comp.h"
#include "shaders/toon_frag.h"
#include "shaders/toon_vert.h"

namespace locshade::render {

namespace layout = gpu::layout;

// Timestamps written per frame: start, after deform, after terms, after
// raster, after readback copy.
constexpr std::uint32_t kQueries = 5;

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

// The toon graphics pipeline. Vertex inputs (toon.vert): binding 0 positions
// (3 floats), 1 base colours (vec4), 2 shading terms (2 floats per light of the
// frame), 3 offsets ([vertex][kOffsetSlots], render::OffsetBinding).
constexpr std::uint32_t kOffsetStride = layout::kOffsetSlots * sizeof(float);

struct Renderer::Raster {
  gpu::PipelineLayout layout;
  VkDevice device;
  VkPipeline pipeline = VK_NULL_HANDLE;

  // view, tone and the light count are specialization constants 0, 1 and 2 of
  // both stages: each variant compiles only its own branch with its light
  // loops unrolled, and the varyings it never reads are removed when the
  // stages are linked. The terms stride depends on the light count.
  Raster(gpu::Context& context, VkFormat colorFormat, std::uint32_t view, std::uint32_t tone,
         std::uint32_t lights)
      : layout(context, 1, sizeof(layout::ToonPush),
               VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 1u),
        device(context.device()) {
    gpu::ShaderModule vert(device, locshade_spv_toon_vert);
    gpu::ShaderModule frag(device, locshade_spv_toon_frag);
    std::array<VkPipelineShaderStageCreateInfo, 2> stages{};
    for (auto& s : stages) s.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vert.handle();
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = frag.handle();
    stages[1].pName = "main";
    const std::array<std::uint32_t, 3> constants{view, tone, lights};
    constexpr std::uint32_t u32 = sizeof(std::uint32_t);
    const std::array<VkSpecializationMapEntry, 3> entries{
        {{0, 0, u32}, {1, u32, u32}, {2, 2 * u32, u32}}};
    VkSpecializationInfo specialization{static_cast<std::uint32_t>(entries.size()), entries.data(),
                                        sizeof(constants), constants.data()};
    for (auto& st : stages) st.pSpecializationInfo = &specialization;

    const std::uint32_t termStride = 2 * sizeof(float) * std::max(lights, 1u);
    const std::array<VkVertexInputBindingDescription, 4> bindings{{
        {0, 3 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX},
        {1, 4 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX},
        {2, termStride, VK_VERTEX_INPUT_RATE_VERTEX},
        {3, kOffsetStride, VK_VERTEX_INPUT_RATE_VERTEX},
    }};
    // Terms and offsets as two vec4 each (lights 0-1, 2-3). Below 3 lights the
    // second terms vec4 reads the next vertex's terms (never used); it stays
    // inside the buffer, which is sized for kMaxLights.
    const std::array<VkVertexInputAttributeDescription, 6> attributes{{
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
        {1, 1, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
        {2, 2, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
        {3, 2, VK_FORMAT_R32G32B32A32_SFLOAT, 4 * sizeof(float)},
        {4, 3, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
        {5, 3, VK_FORMAT_R32G32B32A32_SFLOAT, 4 * sizeof(float)},
    }};
    VkPipelineVertexInputStateCreateInfo vertexInput{
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertexInput.vertexBindingDescriptionCount = static_cast<std::uint32_t>(bindings.size());
    vertexInput.pVertexBindingDescriptions = bindings.data();
    vertexInput.vertexAttributeDescriptionCount = static_cast<std::uint32_t>(attributes.size());
    vertexInput.pVertexAttributeDescriptions = attributes.data();
    VkPipelineInputAssemblyStateCreateInfo assembly{
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport{
        VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;  // glTF meshes are often open or single-sided
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = VK_TRUE;
    depth.depthWriteEnable = VK_TRUE;
    depth.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState blendAttachment{};
    blendAttachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                     VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    VkPipelineColorBlendStateCreateInfo blend{
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = 1;
    blend.pAttachments = &blendAttachment;
    const std::array<VkDynamicState, 2> dynamicStates{VK_DYNAMIC_STATE_VIEWPORT,
                                                      VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = static_cast<std::uint32_t>(dynamicStates.size());
    dynamic.pDynamicStates = dynamicStates.data();
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachmentFormats = &colorFormat;
    rendering.depthAttachmentFormat = gpu::RenderTarget::kDepthFormat;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = static_cast<std::uint32_t>(stages.size());
    info.pStages = stages.data();
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = layout.handle();
    VK_CHECK(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  }
  ~Raster() { vkDestroyPipeline(device, pipeline, nullptr); }
};

Renderer::Renderer(gpu::Context& context, const scene::Scene& scene, const RenderSettings& settings)
    : context_(context),
      scene_(scene),
      settings_(settings),
      gpuScene_(context, scene),
      frameData_(context, sizeof(layout::FrameData),
                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, "frame"),
      // Binding 10 (the joint block) is a uniform buffer.
      deform_(context, locshade_spv_deform_comp, 11, sizeof(layout::DeformPush), "deform",
              1u << 10),
      // The frame block stays a storage buffer here: bound as a uniform buffer
      // to a compute pass, lavapipe 22.3 kept ~0.4 MB more heap per frame.
      terms_(context, locshade_spv_terms_comp, 4, sizeof(layout::TermsPush), "terms"),
      target_(context, settings.width, settings.height,
              settings.floatColor ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R8G8B8A8_UNORM) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(context.physicalDevice(), &props);
  if (props.limits.timestampComputeAndGraphics) {
    timestampPeriodNs_ = static_cast<double>(props.limits.timestampPeriod);
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = kQueries;
    VK_CHECK(vkCreateQueryPool(context.device(), &info, nullptr, &queries_));
  }
}

Renderer::~Renderer() {
  if (queries_) vkDestroyQueryPool(context_.device(), queries_, nullptr);
}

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
  frameDataChanged_ = lastFrameData_.size() != sizeof(data) ||
                      !std::equal(bytes, bytes + sizeof(data), lastFrameData_.begin());
  if (frameDataChanged_) {
    frameData_.write(&data, sizeof(data));
    lastFrameData_.assign(bytes, bytes + sizeof(data));
  }
}

// Joint matrices and morph weights of this frame's pose.
void Renderer::writePerFrameInputs(const FrameState& frame, std::uint64_t& uploaded) {
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    const scene::Instance& inst = scene_.instances[i];
    InstanceBuffers& b = gpuScene_.instances()[i];
    b.inputsChanged = false;
    if (b.skinned) {
      const int skin = scene_.nodes[static_cast<std::size_t>(inst.node)].skin;
      std::vector<glm::mat4> joints = scene::jointMatrices(scene_, *frame.pose, skin);
      if (joints != b.lastJoints) {
        b.jointMatrices.write(std::span<const glm::mat4>(joints));
        uploaded += joints.size() * sizeof(glm::mat4);
        b.lastJoints = std::move(joints);
        b.inputsChanged = true;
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
        b.inputsChanged = true;
      }
    }
  }
}

void Renderer::recordCompute(VkCommandBuffer cb, const FrameState& frame, FrameTimings& t) {
  if (queries_) {
    vkCmdResetQueryPool(cb, queries_, 0, kQueries);
    vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
  }
  const gpu::Buffer& dummy = gpuScene_.dummy();
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    InstanceBuffers& b = gpuScene_.instances()[i];
    if (!b.deforms()) continue;  // rigid primitives are never dispatched
    layout::DeformPush push{};
    push.model = scene::instanceMatrix(scene_, *frame.pose, scene_.instances[i]);
    if (b.deformValid && !b.inputsChanged && push.model == b.lastModel) {
      ++t.passesSkipped;  // same joints, weights and matrix: pos/nrm already hold the result
      continue;
    }
    b.lastModel = push.model;
    b.deformValid = true;
    b.termsValid = false;
    const std::uint32_t skin = !b.skinned        ? layout::kSkinNone
                               : b.uniformJoints ? layout::kSkinUniform
                                                 : layout::kSkinStorage;
    push.counts = glm::uvec4(b.vertexCount, b.morphTargets, skin, b.morphNormals ? 1u : 0u);
    deform_.dispatch(
        cb,
        {&b.restPos, &b.restNrm, b.skinned ? &b.joints : &dummy, b.skinned ? &b.weights : &dummy,
         b.skinned ? &b.jointMatrices : &dummy, b.morphTargets ? &b.morphPos : &dummy,
         b.morphNormals ? &b.morphNrm : &dummy, b.morphTargets ? &b.morphWeights : &dummy, &b.pos,
         &b.nrm, b.uniformJoints ? &b.jointMatrices : &gpuScene_.uniformDummy()},
        &push, gpu::groupsFor(b.vertexCount, layout::kGroupSize));
    ++t.deformDispatches;
    ++poseGeneration_;
  }
  gpu::passBarrier(cb);
  if (queries_) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries_, 1);
  const auto lights =
      static_cast<std::uint32_t>(std::min<std::size_t>(frame.lights.size(), layout::kMaxLights));
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    InstanceBuffers& b = gpuScene_.instances()[i];
    layout::TermsPush push{};
    push.model = b.deforms() ? glm::mat4(1.0f)
                             : scene::instanceMatrix(scene_, *frame.pose, scene_.instances[i]);
    if (!b.deforms()) {
      if (push.model != b.lastModel) b.termsValid = false;
      b.lastModel = push.model;
    }
    if (b.termsValid && !frameDataChanged_) {
      ++t.passesSkipped;  // same geometry, lights and eye: the terms are current
      continue;
    }
    b.termsValid = true;
    push.counts = glm::uvec4(b.vertexCount, lights, 0u, 0u);
    terms_.dispatch(cb, {&b.shadedPos(), &b.shadedNrm(), &frameData_, &b.terms}, &push,
                    gpu::groupsFor(b.vertexCount, layout::kGroupSize));
    ++t.termDispatches;
    ++poseGeneration_;
  }
  gpu::passBarrier(cb);
  if (queries_) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries_, 2);
}

const Renderer::Raster& Renderer::rasterFor(const FrameState& frame, std::uint32_t lights) {
  const std::uint32_t view = static_cast<std::uint32_t>(frame.view);
  const std::uint32_t tone = frame.shading.continuous ? layout::kToneContinuous : layout::kToneToon;
  std::unique_ptr<Raster>& slot = rasters_[{view, tone, lights}];
  if (!slot)
    slot = std::make_unique<Raster>(
        context_, settings_.floatColor ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R8G8B8A8_UNORM,
        view, tone, lights);
  return *slot;
}

void Renderer::recordRaster(VkCommandBuffer cb, const FrameState& frame) {
  const glm::dmat4 viewProj =
      projectionMatrix(frame.camera, aspect(), frame.bounds) * viewMatrix(frame.camera);
  const auto lights =
      static_cast<std::uint32_t>(std::min<std::size_t>(frame.lights.size(), layout::kMaxLights));
  // The offsets (blended by the editor's compute pass) are fetched as they are.
  std::vector<const gpu::Buffer*> offsets(scene_.instances.size(), nullptr);
  const bool withOffsets = frame.view != ViewMode::Unedited;
  for (std::size_t i = 0; withOffsets && i < scene_.instances.size() && i < frame.offsets.size();
       ++i)
    offsets[i] = frame.offsets[i].buffer;
  // The compute passes' positions, terms and offsets are fetched as vertex
  // attributes.
  VkMemoryBarrier fetch{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  fetch.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  fetch.dstAccessMask = VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT;
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_VERTEX_INPUT_BIT,
                       0, 1, &fetch, 0, nullptr, 0, nullptr);
  target_.begin(cb, clearColor());
  const Raster& raster = rasterFor(frame, lights);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, raster.pipeline);
  for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
    const InstanceBuffers& b = gpuScene_.instances()[i];
    if (b.indexCount == 0) continue;
    const glm::dmat4 model =
        b.deforms() ? glm::dmat4(1.0)
                    : glm::dmat4(scene::instanceMatrix(scene_, *frame.pose, scene_.instances[i]));
    layout::ToonPush push{};
    push.viewProjModel = glm::mat4(viewProj * model);
    push.diffuseSlot = glm::ivec4(-1);
    push.specularSlot = glm::ivec4(-1);
    push.counts.x = lights;
    push.counts.y = offsets[i] ? 1u : 0u;  // 0: no offsets (unread)
    push.counts.z = static_cast<std::uint32_t>(frame.view);
    push.counts.w = settings_.floatColor ? 0u : 1u;
    raster.layout.bind(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, {&frameData_}, &push, sizeof(push));
    // Unedited: the terms buffer stands in for the offsets (kOffsetStride per
    // vertex fits in it, sized for kMaxLights); toon.vert does not use them.
    const std::array<VkBuffer, 4> buffers{b.shadedPos().handle(), b.colors.handle(),
                                          b.terms.handle(),
                                          offsets[i] ? offsets[i]->handle() : b.terms.handle()};
    const std::array<VkDeviceSize, 4> zero{};
    vkCmdBindVertexBuffers(cb, 0, static_cast<std::uint32_t>(buffers.size()), buffers.data(),
                           zero.data());
    vkCmdBindIndexBuffer(cb, b.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cb, b.indexCount, 1, 0, 0, 0);
  }
  if (queries_) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, queries_, 3);
  target_.endAndCopy(cb);
  if (queries_) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, queries_, 4);
}

VkClearColorValue Renderer::clearColor() const {
  const glm::vec4 c = settings_.background;
  // The 8-bit target stores sRGB-encoded values (toon.frag encodes), the
  // float target linear ones (IEC 61966-2-1 decoding).
  const auto linear = [](float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
  };
  if (!settings_.floatColor) return {{c.r, c.g, c.b, c.a}};
  return {{linear(c.r), linear(c.g), linear(c.b), c.a}};
}

void Renderer::readTimestamps(FrameTimings& t, bool raster) {
  if (!queries_) return;
  std::array<std::uint64_t, kQueries> stamps{};
  const std::uint32_t count = raster ? kQueries : 3;
  VK_CHECK(vkGetQueryPoolResults(
      context_.device(), queries_, 0, count, sizeof(std::uint64_t) * count, stamps.data(),
      sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const auto ms = [&](std::uint32_t a, std::uint32_t b) {
    return static_cast<double>(stamps[b] - stamps[a]) * timestampPeriodNs_ * 1e-6;
  };
  t.deformMs = ms(0, 1);
  t.termsMs = ms(1, 2);
  if (raster) {
    t.rasterMs = ms(2, 3);
    t.readbackMs = ms(3, 4);
  }
}

FrameTimings Renderer::runFrame(const FrameState& frame, bool raster) {
  FrameTimings t;
  const auto start = std::chrono::steady_clock::now();
  writeFrameData(frame);
  writePerFrameInputs(frame, t.uploadedBytes);
  t.uploadedBytes += sizeof(layout::FrameData);
  context_.submit([&](VkCommandBuffer cb) {
    recordCompute(cb, frame, t);
    if (raster) recordRaster(cb, frame);
  });
  t.submitWaitMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  checkComputeOutputs(context_, gpuScene_, frame.lights.size());  // NaN/Inf (gpu/finite.h)
  readTimestamps(t, raster);
  return t;
}

void Renderer::computePasses(const FrameState& frame, FrameTimings* timings) {
  const FrameTimings t = runFrame(frame, false);
  if (timings) *timings = t;
}

FrameImage Renderer::render(const FrameState& frame, FrameTimings* timings) {
  const FrameTimings t = runFrame(frame, true);
  FrameImage image;
  image.width = settings_.width;
  image.height = settings_.height;
  image.isFloat = settings_.floatColor;
  const gpu::Buffer& rb = target_.readback();
  const auto* bytes = static_cast<const std::uint8_t*>(rb.mapped());
  image.pixels.assign(bytes, bytes + rb.size());
  if (timings) *timings = t;
  return image;
}

}  // namespace locshade::render
