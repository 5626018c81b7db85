#pragma once
// An offscreen colour + depth target and the host buffer it is read back
// into. Headless: no swapchain. Colour is 8-bit UNORM holding sRGB-encoded
// values (PNG frames; the shader encodes), 16-bit float linear (EXR), or
// 32-bit float R (the MToon bake, bake/uv_bake.h). The readback buffer is a
// storage buffer too, so compute passes can read what was drawn.
#include <vulkan/vulkan.h>

#include <cstdint>

#include "gpu/buffer.h"

namespace locshade::gpu {

class Context;

class RenderTarget {
 public:
  RenderTarget(Context& context, std::uint32_t width, std::uint32_t height, VkFormat color);
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  VkFormat colorFormat() const { return colorFormat_; }
  static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
  std::uint32_t bytesPerPixel() const;

  // Transitions, begins dynamic rendering with a clear to `clear` (the value
  // stored as is: sRGB-encoded for the 8-bit target, linear for the float
  // one; transparent black by default) and depth 1; endAndCopy ends it and
  // copies the colour into readback().
  void begin(VkCommandBuffer cb, const VkClearColorValue& clear = {}) const;
  void endAndCopy(VkCommandBuffer cb) const;
  const Buffer& readback() const { return readback_; }

 private:
  struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
  };
  Image createImage(VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect);
  void destroy(Image& image);

  Context& context_;
  std::uint32_t width_;
  std::uint32_t height_;
  VkFormat colorFormat_;
  Image color_;
  Image depth_;
  Buffer readback_;
};

}  // namespace locshade::gpu
