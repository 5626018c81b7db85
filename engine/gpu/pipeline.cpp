#include "gpu/pipeline.h"

#include <array>
#include <cassert>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/check.h"
#include "gpu/context.h"
#include "gpu/target.h"

namespace locshade::gpu {
namespace {

void nameObject(Context& context, VkPipeline pipeline, const std::string& name) {
  if (!context.setObjectName || name.empty()) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = VK_OBJECT_TYPE_PIPELINE;
  info.objectHandle = reinterpret_cast<std::uint64_t>(pipeline);
  info.pObjectName = name.c_str();
  VK_CHECK(context.setObjectName(context.device(), &info));
}

}  // namespace

PipelineLayout::PipelineLayout(Context& context, std::uint32_t bindings, std::uint32_t pushBytes,
                               VkShaderStageFlags stages, std::uint32_t uniformMask)
    : context_(context),
      bindings_(bindings),
      pushBytes_(pushBytes),
      uniformMask_(uniformMask),
      stages_(stages) {
  std::vector<VkDescriptorSetLayoutBinding> slots(bindings);
  for (std::uint32_t i = 0; i < bindings; ++i) {
    slots[i].binding = i;
    slots[i].descriptorType = (uniformMask >> i) & 1u ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                      : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    slots[i].descriptorCount = 1;
    slots[i].stageFlags = stages;
  }
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.bindingCount = bindings;
  setInfo.pBindings = slots.data();
  VK_CHECK(vkCreateDescriptorSetLayout(context.device(), &setInfo, nullptr, &setLayout_));

  VkPushConstantRange range{stages, 0, pushBytes};
  VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  info.setLayoutCount = 1;
  info.pSetLayouts = &setLayout_;
  info.pushConstantRangeCount = pushBytes ? 1u : 0u;
  info.pPushConstantRanges = &range;
  const VkResult result = vkCreatePipelineLayout(context.device(), &info, nullptr, &layout_);
  if (result != VK_SUCCESS) {
    vkDestroyDescriptorSetLayout(context.device(), setLayout_, nullptr);
    throwVkError("vkCreatePipelineLayout", result, __FILE__, __LINE__);
  }
}

PipelineLayout::~PipelineLayout() {
  vkDestroyPipelineLayout(context_.device(), layout_, nullptr);
  vkDestroyDescriptorSetLayout(context_.device(), setLayout_, nullptr);
}

void PipelineLayout::bind(VkCommandBuffer cb, VkPipelineBindPoint point,
                          std::initializer_list<const Buffer*> buffers, const void* push,
                          std::uint32_t pushBytes) const {
  bind(cb, point, std::span<const Buffer* const>(buffers.begin(), buffers.size()), push, pushBytes);
}

void PipelineLayout::bind(VkCommandBuffer cb, VkPipelineBindPoint point,
                          std::span<const Buffer* const> buffers, const void* push,
                          std::uint32_t pushBytes) const {
  assert(buffers.size() == bindings_);
  assert(pushBytes == pushBytes_);
  std::vector<VkDescriptorBufferInfo> infos;
  infos.reserve(buffers.size());
  for (const Buffer* b : buffers) infos.push_back({b->handle(), 0, VK_WHOLE_SIZE});
  const VkDescriptorSet set = context_.transientDescriptorSet(setLayout_);
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (std::uint32_t i = 0; i < writes.size(); ++i) {
    writes[i] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = (uniformMask_ >> i) & 1u ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                        : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  if (!writes.empty())
    vkUpdateDescriptorSets(context_.device(), static_cast<std::uint32_t>(writes.size()),
                           writes.data(), 0, nullptr);
  vkCmdBindDescriptorSets(cb, point, layout_, 0, 1, &set, 0, nullptr);
  if (pushBytes) vkCmdPushConstants(cb, layout_, stages_, 0, pushBytes, push);
}

ShaderModule::ShaderModule(VkDevice device, std::span<const std::uint32_t> spirv)
    : device_(device) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = spirv.size_bytes();
  info.pCode = spirv.data();
  VK_CHECK(vkCreateShaderModule(device, &info, nullptr, &module_));
}

ShaderModule::~ShaderModule() {
  vkDestroyShaderModule(device_, module_, nullptr);
}

ComputePipeline::ComputePipeline(Context& context, std::span<const std::uint32_t> spirv,
                                 std::uint32_t bindings, std::uint32_t pushBytes,
                                 const std::string& name, std::uint32_t uniformMask)
    : context_(context),
      layout_(context, bindings, pushBytes, VK_SHADER_STAGE_COMPUTE_BIT, uniformMask),
      pushBytes_(pushBytes) {
  ShaderModule module(context.device(), spirv);
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = VkPipelineShaderStageCreateInfo{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module.handle();
  info.stage.pName = "main";
  info.layout = layout_.handle();
  VK_CHECK(
      vkCreateComputePipelines(context.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_));
  nameObject(context, pipeline_, name);
}

ComputePipeline::~ComputePipeline() {
  vkDestroyPipeline(context_.device(), pipeline_, nullptr);
}

void ComputePipeline::dispatch(VkCommandBuffer cb, std::initializer_list<const Buffer*> buffers,
                               const void* push, std::uint32_t groups) const {
  if (groups == 0) return;
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  layout_.bind(cb, VK_PIPELINE_BIND_POINT_COMPUTE, buffers, push, pushBytes_);
  constexpr std::uint32_t kMaxGroups = 65535;
  const std::uint32_t y = (groups + kMaxGroups - 1) / kMaxGroups;
  const std::uint32_t x = (groups + y - 1) / y;
  vkCmdDispatch(cb, x, y, 1);
}

void ComputePipeline::warm(VkCommandBuffer cb, const Buffer& scratch) const {
  const std::vector<const Buffer*> buffers(layout_.bindings(), &scratch);
  const std::vector<std::uint8_t> zeros(pushBytes_, 0);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  layout_.bind(cb, VK_PIPELINE_BIND_POINT_COMPUTE, buffers, zeros.data(), pushBytes_);
  vkCmdDispatch(cb, 1, 1, 1);
}

GraphicsPipeline::GraphicsPipeline(Context& context, const PipelineLayout& layout,
                                   const GraphicsPipelineDesc& desc)
    : device_(context.device()) {
  ShaderModule vert(device_, desc.vertexSpirv);
  ShaderModule frag(device_, desc.fragmentSpirv);
  std::vector<VkSpecializationMapEntry> entries;
  for (std::uint32_t i = 0; i < desc.specialization.size(); ++i)
    entries.push_back({i, i * std::uint32_t{sizeof(std::uint32_t)}, sizeof(std::uint32_t)});
  const VkSpecializationInfo specialization{
      static_cast<std::uint32_t>(entries.size()), entries.data(),
      desc.specialization.size() * sizeof(std::uint32_t), desc.specialization.data()};
  std::array<VkPipelineShaderStageCreateInfo, 2> stages{};
  for (auto& s : stages) {
    s.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    s.pName = "main";
    s.pSpecializationInfo = entries.empty() ? nullptr : &specialization;
  }
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vert.handle();
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = frag.handle();

  VkPipelineVertexInputStateCreateInfo vertexInput{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertexInput.vertexBindingDescriptionCount = static_cast<std::uint32_t>(desc.bindings.size());
  vertexInput.pVertexBindingDescriptions = desc.bindings.data();
  vertexInput.vertexAttributeDescriptionCount = static_cast<std::uint32_t>(desc.attributes.size());
  vertexInput.pVertexAttributeDescriptions = desc.attributes.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = desc.topology;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = desc.cullMode;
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
  const std::array<VkDynamicState, 4> dynamicStates{
      VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR, VK_DYNAMIC_STATE_CULL_MODE,
      VK_DYNAMIC_STATE_FRONT_FACE};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = desc.dynamicCulling ? 4u : 2u;
  dynamic.pDynamicStates = dynamicStates.data();
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachmentFormats = &desc.colorFormat;
  rendering.depthAttachmentFormat = RenderTarget::kDepthFormat;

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
  VK_CHECK(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_));
  nameObject(context, pipeline_, desc.name);
}

GraphicsPipeline::~GraphicsPipeline() {
  vkDestroyPipeline(device_, pipeline_, nullptr);
}

void passBarrier(VkCommandBuffer cb) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask =
      VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                          VK_ACCESS_INDEX_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                          VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cb,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                           VK_PIPELINE_STAGE_HOST_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_VERTEX_INPUT_BIT |
                           VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                           VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                           VK_PIPELINE_STAGE_HOST_BIT,
                       0, 1, &barrier, 0, nullptr, 0, nullptr);
}

}  // namespace locshade::gpu
