#include "gpu/check.h"

#include <filesystem>

namespace locshade::gpu {

const char* resultName(VkResult result) {
  switch (result) {
#define LOCSHADE_RESULT(r) \
  case r:                  \
    return #r;
    LOCSHADE_RESULT(VK_SUCCESS)
    LOCSHADE_RESULT(VK_NOT_READY)
    LOCSHADE_RESULT(VK_TIMEOUT)
    LOCSHADE_RESULT(VK_INCOMPLETE)
    LOCSHADE_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    LOCSHADE_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    LOCSHADE_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    LOCSHADE_RESULT(VK_ERROR_DEVICE_LOST)
    LOCSHADE_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    LOCSHADE_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    LOCSHADE_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    LOCSHADE_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    LOCSHADE_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    LOCSHADE_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    LOCSHADE_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    LOCSHADE_RESULT(VK_ERROR_FRAGMENTED_POOL)
    LOCSHADE_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    LOCSHADE_RESULT(VK_ERROR_UNKNOWN)
#undef LOCSHADE_RESULT
    default:
      return "VkResult(unknown)";
  }
}

void throwVkError(const char* call, VkResult result, const char* file, int line) {
  throw Error(std::string("Vulkan call failed: ") + call + " returned " + resultName(result) +
                  " (" + std::filesystem::path(file).filename().string() + ":" +
                  std::to_string(line) + ")",
              Error::Kind::Runtime);
}

}  // namespace locshade::gpu
