#pragma once
// VK_CHECK: every VkResult is checked; a failure throws locshade::Error
// (Kind::Runtime) naming the call, the result and the source line.
#include <vulkan/vulkan.h>

#include <string>

#include "error.h"

namespace locshade::gpu {

const char* resultName(VkResult result);
[[noreturn]] void throwVkError(const char* call, VkResult result, const char* file, int line);

}  // namespace locshade::gpu

#define VK_CHECK(call)                                                            \
  do {                                                                            \
    const VkResult vk_check_result_ = (call);                                     \
    if (vk_check_result_ != VK_SUCCESS)                                           \
      ::locshade::gpu::throwVkError(#call, vk_check_result_, __FILE__, __LINE__); \
  } while (0)
