#pragma once
// The headless Vulkan context: instance, one physical device picked by
// capability, one device with one graphics+compute queue, a command pool.
// No window or surface. Optionally the Khronos validation layer with a
// VK_EXT_debug_utils messenger that records every message (tests fail on any).
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

namespace locshade::gpu {

class ComputePipeline;

enum class Validation {
  Off,
  Core,             // the layer's core checks
  Synchronization,  // core + synchronization validation (hazards, missing barriers)
  GpuAssisted,      // core + GPU-assisted validation (out-of-bounds shader access)
};

struct ContextOptions {
  Validation validation = Validation::Off;
  // Substring of the device name to choose (case-sensitive). Empty: the
  // LOCSHADE_DEVICE environment variable if set, else by capability: a
  // discrete GPU, else an integrated one, else any (lavapipe).
  std::string deviceName;
  // Check the output buffers of every GPU pass for NaN and Inf once it has
  // finished (gpu/finite.h). Unset: on when validation is on or in builds
  // without NDEBUG (debug and test builds), off in release runs.
  std::optional<bool> checkFinite;
};

struct DeviceInfo {
  std::string name;        // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string driverName;  // e.g. "llvmpipe"
  std::string driverInfo;  // e.g. "Mesa 22.3.6 (LLVM 15.0.6)"
  std::string type;        // "discrete", "integrated", "cpu", "virtual", "other"
  std::uint32_t apiVersion = 0;
  std::uint32_t vendorId = 0;
  std::uint32_t deviceId = 0;
  VkDeviceSize maxStorageBufferRange = 0;
  std::string describe() const;  // one line for reports
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  const DeviceInfo& info() const { return info_; }
  Validation validation() const { return validation_; }
  // Whether passes check their outputs for NaN/Inf (ContextOptions::checkFinite).
  bool checkFinite() const { return checkFinite_; }

  // Messages the validation layer sent so far (warnings and errors).
  std::vector<std::string> validationMessages() const;
  void clearValidationMessages();

  // A memory type with all `required` property bits among `typeBits`; throws
  // when none exists.
  std::uint32_t memoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required) const;
  // Memory type for buffers the CPU maps: device-local and host-visible when
  // the device has it (lavapipe, ReBAR GPUs), else host-visible coherent.
  VkMemoryPropertyFlags mappableProperties(std::uint32_t typeBits) const;

  // Records commands with `record` into a fresh primary command buffer,
  // submits it and waits for it to finish. Descriptor sets allocated while
  // recording are freed afterwards.
  void submit(const std::function<void(VkCommandBuffer)>& record);

  // A descriptor set of `layout` that lives until the current submit() has
  // finished. (Push descriptors would need no pool, but the Debian 1.3.239
  // validation layer's GPU-assisted mode mis-tracks them: KhronosGroup/
  // Vulkan-ValidationLayers#5321, fixed in a later release.)
  VkDescriptorSet transientDescriptorSet(VkDescriptorSetLayout layout);
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName = nullptr;

  // The compute pipeline of `spirv` with this layout (as ComputePipeline's
  // constructor takes them), made on the first request and shared by every
  // later one on this context: a session, editor or renderer made again (a
  // test fixture, the painter re-opening a log) reuses compiled pipelines.
  // llvmpipe compiles a pipeline on first use, and under GPU-assisted
  // validation the instrumented shaders differ per pipeline object, so
  // Mesa's disk cache cannot help: a fresh rbf_eval pipeline cost ~3 s there.
  // The pipelines live until the context is destroyed.
  const ComputePipeline& computePipeline(std::span<const std::uint32_t> spirv,
                                         std::uint32_t bindings, std::uint32_t pushBytes,
                                         const std::string& name, std::uint32_t uniformMask = 0);
  // Dispatches every pipeline made so far that has not run yet once, doing
  // nothing (ComputePipeline::warm), in one submit: the compile llvmpipe does
  // at a pipeline's first dispatch happens here, not in the first stroke.
  // Returns the pipelines warmed. A session calls it when it opens.
  std::size_t warmComputePipelines();

 private:
  void release();
  void createInstance(Validation validation);
  void pickPhysicalDevice(const std::string& wanted);
  void createDevice();
  static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                  VkDebugUtilsMessageTypeFlagsEXT types,
                                                  const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                  void* user);

  Validation validation_ = Validation::Off;
  bool checkFinite_ = false;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queueFamily_ = 0;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorPool> descriptorPools_;  // all reset after each submit
  std::size_t currentPool_ = 0;
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
  mutable std::mutex messagesMutex_;
  std::vector<std::string> messages_;
  // computePipeline(): keyed by the SPIR-V's address and the layout.
  std::map<std::tuple<const std::uint32_t*, std::uint32_t, std::uint32_t, std::uint32_t>,
           std::unique_ptr<ComputePipeline>>
      pipelines_;
  std::vector<const ComputePipeline*> cold_;  // made, never warmed (warmComputePipelines)
};

}  // namespace locshade::gpu
