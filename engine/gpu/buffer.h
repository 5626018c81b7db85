#pragma once
// A storage/transfer buffer with its memory: one RAII owner, move-only.
// Buffers are host-mappable (device-local + host-visible where the device has
// it, which lavapipe and ReBAR GPUs do), so uploads and readbacks are memcpy.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstring>
#include <span>
#include <string>

namespace locshade::gpu {

class Context;

class Buffer {
 public:
  Buffer() = default;
  // size in bytes (> 0); usage: VK_BUFFER_USAGE_* bits.
  Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage,
         const std::string& name = {});
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  bool valid() const { return buffer_ != VK_NULL_HANDLE; }
  void* mapped() const { return mapped_; }

  template <class T>
  std::span<T> as() const {
    return {static_cast<T*>(mapped_), static_cast<std::size_t>(size_ / sizeof(T))};
  }
  // Copies `bytes` into the buffer at `offset` (bytes).
  void write(const void* data, std::size_t bytes, std::size_t offset = 0);
  template <class T>
  void write(std::span<const T> data, std::size_t offset = 0) {
    write(data.data(), data.size_bytes(), offset);
  }

 private:
  void release();
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

}  // namespace locshade::gpu
