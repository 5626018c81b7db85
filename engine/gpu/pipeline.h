#pragma once
// The one pipeline helper. A compute pass is a shader plus one line:
//   ComputePipeline blend(ctx, locshade_spv_blend_comp, 3, sizeof(BlendPush));
//   blend.dispatch(cb, {&a, &b, &out}, &push, groups);
// Every binding is a storage buffer, in a descriptor set taken from the
// context's transient pool (Context::transientDescriptorSet). A raster pass
// is a GraphicsPipeline: its two shaders, vertex streams and colour format.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace locshade::gpu {

class Buffer;
class Context;

// Owns a descriptor set layout (`bindings` storage buffers
// at bindings 0..n-1, visible to `stages`) and a pipeline layout with one
// push-constant range of `pushBytes`.
class PipelineLayout {
 public:
  // uniformMask: bit i makes binding i a uniform buffer instead of a storage
  // buffer (small per-frame blocks read per fragment: llvmpipe bounds-checks
  // every storage load but reads uniform blocks as constants, ~3x faster).
  PipelineLayout(Context& context, std::uint32_t bindings, std::uint32_t pushBytes,
                 VkShaderStageFlags stages, std::uint32_t uniformMask = 0);
  ~PipelineLayout();
  PipelineLayout(const PipelineLayout&) = delete;
  PipelineLayout& operator=(const PipelineLayout&) = delete;

  VkPipelineLayout handle() const { return layout_; }
  // Binds `buffers` (whole ranges) at bindings 0..n-1 and pushes constants.
  void bind(VkCommandBuffer cb, VkPipelineBindPoint point,
            std::initializer_list<const Buffer*> buffers, const void* push,
            std::uint32_t pushBytes) const;
  void bind(VkCommandBuffer cb, VkPipelineBindPoint point, std::span<const Buffer* const> buffers,
            const void* push, std::uint32_t pushBytes) const;
  std::uint32_t bindings() const { return bindings_; }
  std::uint32_t pushBytes() const { return pushBytes_; }

 private:
  Context& context_;
  std::uint32_t bindings_;
  std::uint32_t pushBytes_;
  std::uint32_t uniformMask_;
  VkShaderStageFlags stages_;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
};

// A shader module that lives only while pipelines are created.
class ShaderModule {
 public:
  ShaderModule(VkDevice device, std::span<const std::uint32_t> spirv);
  ~ShaderModule();
  ShaderModule(const ShaderModule&) = delete;
  ShaderModule& operator=(const ShaderModule&) = delete;
  VkShaderModule handle() const { return module_; }

 private:
  VkDevice device_;
  VkShaderModule module_ = VK_NULL_HANDLE;
};

class ComputePipeline {
 public:
  // uniformMask: as for PipelineLayout (bit i: binding i is a uniform buffer).
  ComputePipeline(Context& context, std::span<const std::uint32_t> spirv, std::uint32_t bindings,
                  std::uint32_t pushBytes, const std::string& name = {},
                  std::uint32_t uniformMask = 0);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  // Binds, pushes and dispatches `groups` workgroups in x (split over y when
  // above the device's 65535 per dimension; shaders fold gl_WorkGroupID.y in).
  void dispatch(VkCommandBuffer cb, std::initializer_list<const Buffer*> buffers, const void* push,
                std::uint32_t groups) const;
  // One workgroup with `scratch` at every binding and push constants of
  // zeros. llvmpipe compiles a pipeline at its first dispatch (17-200 ms
  // each with an empty shader cache), so a session dispatches every pipeline
  // it can use this way when it opens instead of in its first stroke. Every
  // shader returns when the count in its first push-constant word is 0, so
  // this reads and writes nothing. `scratch` needs storage and uniform usage
  // and at least the size of the largest uniform block (the joint block).
  void warm(VkCommandBuffer cb, const Buffer& scratch) const;

 private:
  Context& context_;
  PipelineLayout layout_;
  std::uint32_t pushBytes_;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

// What a raster pipeline differs in; everything else is fixed for a
// RenderTarget: no culling (glTF meshes are often open or
// single-sided), depth test LESS with writes, one colour attachment without
// blending, viewport and scissor dynamic, one sample.
struct GraphicsPipelineDesc {
  std::span<const std::uint32_t> vertexSpirv;
  std::span<const std::uint32_t> fragmentSpirv;
  // constant_id i of both stages is specialization[i] (uint32 each).
  std::vector<std::uint32_t> specialization;
  std::vector<VkVertexInputBindingDescription> bindings;
  std::vector<VkVertexInputAttributeDescription> attributes;
  VkFormat colorFormat = VK_FORMAT_R8G8B8A8_UNORM;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  // Faces culled (front faces counter-clockwise); with dynamicCulling the
  // command buffer sets both before each draw instead (vkCmdSetCullMode,
  // vkCmdSetFrontFace: core in Vulkan 1.3).
  VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
  bool dynamicCulling = false;
  std::string name;  // debug-utils object name (validation messages)
};

class GraphicsPipeline {
 public:
  // For dynamic rendering into a RenderTarget of `desc.colorFormat` (depth:
  // RenderTarget::kDepthFormat); `layout` must outlive the pipeline.
  GraphicsPipeline(Context& context, const PipelineLayout& layout,
                   const GraphicsPipelineDesc& desc);
  ~GraphicsPipeline();
  GraphicsPipeline(const GraphicsPipeline&) = delete;
  GraphicsPipeline& operator=(const GraphicsPipeline&) = delete;
  VkPipeline handle() const { return pipeline_; }

 private:
  VkDevice device_;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

// A full barrier between passes inside one command buffer: compute/transfer
// writes made visible to later shader reads/writes, vertex/index reads and
// transfers. Passes are few per frame, so precision buys nothing here.
void passBarrier(VkCommandBuffer cb);

// Number of workgroups of `groupSize` invocations covering `count` items.
inline std::uint32_t groupsFor(std::uint64_t count, std::uint32_t groupSize) {
  return static_cast<std::uint32_t>((count + groupSize - 1) / groupSize);
}

}  // namespace locshade::gpu
