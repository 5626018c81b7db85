#include "gpu/context.h"

#include "gpu/pipeline.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>

#include "gpu/buffer.h"
#include "gpu/check.h"

namespace locshade::gpu {
namespace {

const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool hasLayer(const char* name) {
  std::uint32_t count = 0;
  VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
    return std::strcmp(l.layerName, name) == 0;
  });
}

std::string typeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual";
    default:
      return "other";
  }
}

// Higher is preferred: a real GPU when present, else lavapipe.
int typeRank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 3;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 1;
    default:
      return 0;
  }
}

std::string versionString(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

// NaN/Inf checks after each pass: always in debug builds, else with validation.
bool checkFiniteByDefault(Validation validation) {
#ifdef NDEBUG
  return validation != Validation::Off;
#else
  (void)validation;
  return true;
#endif
}

}  // namespace

std::string DeviceInfo::describe() const {
  return name + " [" + type + "], driver " + driverName + " " + driverInfo + ", Vulkan " +
         versionString(apiVersion);
}

Context::Context(const ContextOptions& options)
    : validation_(options.validation),
      checkFinite_(options.checkFinite.value_or(checkFiniteByDefault(options.validation))) {
  try {
    createInstance(options.validation);
    std::string wanted = options.deviceName;
    if (wanted.empty()) {
      if (const char* env = std::getenv("LOCSHADE_DEVICE")) wanted = env;
    }
    pickPhysicalDevice(wanted);
    createDevice();
  } catch (...) {
    release();
    throw;
  }
}

Context::~Context() {
  release();
}

const ComputePipeline& Context::computePipeline(std::span<const std::uint32_t> spirv,
                                                std::uint32_t bindings, std::uint32_t pushBytes,
                                                const std::string& name,
                                                std::uint32_t uniformMask) {
  auto& slot = pipelines_[{spirv.data(), bindings, pushBytes, uniformMask}];
  if (!slot) {
    slot = std::make_unique<ComputePipeline>(*this, spirv, bindings, pushBytes, name, uniformMask);
    cold_.push_back(slot.get());
  }
  return *slot;
}

std::size_t Context::warmComputePipelines() {
  if (cold_.empty()) return 0;
  // Larger than every uniform block a compute shader declares (the joint
  // block: kUniformJoints matrices, 16 KiB) and within lavapipe's 64 KiB
  // uniform range.
  constexpr VkDeviceSize kScratchBytes = VkDeviceSize{32} << 10;
  const Buffer scratch(*this, kScratchBytes,
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                       "warm-up scratch");
  submit([&](VkCommandBuffer cb) {
    // The layer tracks what each binding may access, run or not: a barrier
    // between the dispatches, as between any passes.
    for (const ComputePipeline* pipeline : cold_) {
      pipeline->warm(cb, scratch);
      passBarrier(cb);
    }
  });
  const std::size_t warmed = cold_.size();
  cold_.clear();
  return warmed;
}

void Context::release() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    cold_.clear();
    pipelines_.clear();
    if (fence_) vkDestroyFence(device_, fence_, nullptr);
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    for (VkDescriptorPool p : descriptorPools_) vkDestroyDescriptorPool(device_, p, nullptr);
    descriptorPools_.clear();
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance_) {
    vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
  }
}

void Context::createInstance(Validation validation) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "locshade";
  app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
  app.pEngineName = "locshade";
  app.apiVersion = VK_API_VERSION_1_3;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation != Validation::Off) {
    if (!hasLayer(kValidationLayer))
      throw Error(
          "validation requested but VK_LAYER_KHRONOS_validation is not installed "
          "(Debian package vulkan-validationlayers)",
          Error::Kind::Runtime);
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  std::vector<VkValidationFeatureEnableEXT> enables;
  if (validation == Validation::Synchronization)
    enables.push_back(VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT);
  if (validation == Validation::GpuAssisted) {
    enables.push_back(VK_VALIDATION_FEATURE_ENABLE_GPU_ASSISTED_EXT);
    enables.push_back(VK_VALIDATION_FEATURE_ENABLE_GPU_ASSISTED_RESERVE_BINDING_SLOT_EXT);
  }
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = static_cast<std::uint32_t>(enables.size());
  features.pEnabledValidationFeatures = enables.data();

  VkDebugUtilsMessengerCreateInfoEXT messenger{
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = &Context::onMessage;
  messenger.pUserData = this;
  if (!enables.empty()) messenger.pNext = &features;

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  // The messenger in pNext also reports instance creation and destruction.
  if (validation != Validation::Off) info.pNext = &messenger;
  VK_CHECK(vkCreateInstance(&info, nullptr, &instance_));

  if (validation != Validation::Off) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw Error("vkCreateDebugUtilsMessengerEXT is unavailable", Error::Kind::Runtime);
    messenger.pNext = nullptr;
    VK_CHECK(create(instance_, &messenger, nullptr, &messenger_));
  }
}

void Context::pickPhysicalDevice(const std::string& wanted) {
  std::uint32_t count = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));

  std::string available;
  int bestRank = -1;
  for (VkPhysicalDevice device : devices) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(device, &props);
    available += std::string(available.empty() ? "" : ", ") + props.deviceName;
    if (props.apiVersion < VK_API_VERSION_1_3) continue;
    if (!wanted.empty()) {
      if (std::string(props.deviceName).find(wanted) == std::string::npos) continue;
      physical_ = device;
      break;
    }
    const int rank = typeRank(props.deviceType);
    if (rank > bestRank) {
      bestRank = rank;
      physical_ = device;
    }
  }
  if (!physical_) {
    if (!wanted.empty())
      throw Error("no Vulkan 1.3 device matches '" + wanted +
                      "' (available: " + (available.empty() ? "none" : available) + ")",
                  Error::Kind::InvalidInput);
    throw Error(
        "no Vulkan 1.3 device found (available: " +
            (available.empty() ? "none; install mesa-vulkan-drivers for lavapipe" : available) +
            ")",
        Error::Kind::Runtime);
  }

  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props2.pNext = &driver;
  vkGetPhysicalDeviceProperties2(physical_, &props2);
  info_.name = props2.properties.deviceName;
  info_.driverName = driver.driverName;
  info_.driverInfo = driver.driverInfo;
  info_.type = typeName(props2.properties.deviceType);
  info_.apiVersion = props2.properties.apiVersion;
  info_.vendorId = props2.properties.vendorID;
  info_.deviceId = props2.properties.deviceID;
  info_.maxStorageBufferRange = props2.properties.limits.maxStorageBufferRange;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
}

void Context::createDevice() {
  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, families.data());
  const VkQueueFlags needed = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
  bool found = false;
  for (std::uint32_t i = 0; i < count; ++i) {
    if ((families[i].queueFlags & needed) == needed) {
      queueFamily_ = i;
      found = true;
      break;
    }
  }
  if (!found) throw Error("the device has no graphics+compute queue", Error::Kind::Runtime);

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  // GPU-assisted validation instruments shaders with stores: it needs these
  // features when the device has them.
  VkPhysicalDeviceFeatures supported;
  vkGetPhysicalDeviceFeatures(physical_, &supported);
  VkPhysicalDeviceFeatures features{};
  features.vertexPipelineStoresAndAtomics = supported.vertexPipelineStoresAndAtomics;
  features.fragmentStoresAndAtomics = supported.fragmentStoresAndAtomics;
  features.shaderInt64 = supported.shaderInt64;

  VkPhysicalDeviceVulkan12Features supported12{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceFeatures2 supported2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  supported2.pNext = &supported12;
  vkGetPhysicalDeviceFeatures2(physical_, &supported2);
  VkPhysicalDeviceVulkan12Features features12{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  features12.timelineSemaphore = supported12.timelineSemaphore;
  features12.bufferDeviceAddress = supported12.bufferDeviceAddress;

  // Dynamic rendering: headless passes need no VkRenderPass or framebuffer.
  VkPhysicalDeviceVulkan13Features features13{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  features13.dynamicRendering = VK_TRUE;
  features12.pNext = &features13;
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.pNext = &features12;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  info.pEnabledFeatures = &features;
  VK_CHECK(vkCreateDevice(physical_, &info, nullptr, &device_));
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);

  if (validation_ != Validation::Off)
    setObjectName = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetDeviceProcAddr(device_, "vkSetDebugUtilsObjectNameEXT"));

  VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = queueFamily_;
  VK_CHECK(vkCreateCommandPool(device_, &poolInfo, nullptr, &pool_));
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(device_, &fenceInfo, nullptr, &fence_));
}

std::vector<std::string> Context::validationMessages() const {
  std::lock_guard lock(messagesMutex_);
  return messages_;
}

void Context::clearValidationMessages() {
  std::lock_guard lock(messagesMutex_);
  messages_.clear();
}

VkBool32 Context::onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                            VkDebugUtilsMessageTypeFlagsEXT,
                            const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Context*>(user);
  std::string text =
      (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error: " : "warning: ";
  if (data && data->pMessage) text += data->pMessage;
  std::lock_guard lock(self->messagesMutex_);
  self->messages_.push_back(std::move(text));
  return VK_FALSE;
}

std::uint32_t Context::memoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required) const {
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & required) == required)
      return i;
  }
  throw Error("no Vulkan memory type with properties " + std::to_string(required),
              Error::Kind::Runtime);
}

VkMemoryPropertyFlags Context::mappableProperties(std::uint32_t typeBits) const {
  const VkMemoryPropertyFlags best = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT |
                                     VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                     VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & best) == best)
      return best;
  }
  return VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
}

void Context::submit(const std::function<void(VkCommandBuffer)>& record) {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cb = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cb));
  struct Free {
    VkDevice device;
    VkCommandPool pool;
    VkCommandBuffer cb;
    ~Free() { vkFreeCommandBuffers(device, pool, 1, &cb); }
  } freeOnExit{device_, pool_, cb};

  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cb, &begin));
  record(cb);
  VK_CHECK(vkEndCommandBuffer(cb));

  VkSubmitInfo submitInfo{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submitInfo.commandBufferCount = 1;
  submitInfo.pCommandBuffers = &cb;
  VK_CHECK(vkResetFences(device_, 1, &fence_));
  VK_CHECK(vkQueueSubmit(queue_, 1, &submitInfo, fence_));
  const VkResult waited = vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX);
  for (VkDescriptorPool p : descriptorPools_) VK_CHECK(vkResetDescriptorPool(device_, p, 0));
  currentPool_ = 0;
  VK_CHECK(waited);
}

VkDescriptorSet Context::transientDescriptorSet(VkDescriptorSetLayout layout) {
  // Pools of 1024 sets with up to 16 storage buffers each; a frame of a
  // scene with a few hundred primitives uses a few hundred sets.
  constexpr std::uint32_t kSets = 1024;
  for (;; ++currentPool_) {
    if (currentPool_ == descriptorPools_.size()) {
      const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSets * 16},
                                             {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kSets}};
      VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
      info.maxSets = kSets;
      info.poolSizeCount = 2;
      info.pPoolSizes = sizes;
      VkDescriptorPool pool = VK_NULL_HANDLE;
      VK_CHECK(vkCreateDescriptorPool(device_, &info, nullptr, &pool));
      descriptorPools_.push_back(pool);
    }
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = descriptorPools_[currentPool_];
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    const VkResult result = vkAllocateDescriptorSets(device_, &alloc, &set);
    if (result == VK_SUCCESS) return set;
    if (result != VK_ERROR_OUT_OF_POOL_MEMORY && result != VK_ERROR_FRAGMENTED_POOL)
      throwVkError("vkAllocateDescriptorSets", result, __FILE__, __LINE__);
  }
}

}  // namespace locshade::gpu
