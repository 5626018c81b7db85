#include "bake/uv_bake.h"

#include <algorithm>
#include <bit>
#include <limits>

#include "error.h"
#include "gpu/pipeline.h"
#include "gpu/target.h"
#include "shaders/bake_dilate_comp.h"
#include "shaders/bake_resolve_comp.h"
#include "shaders/bake_uv_frag.h"
#include "shaders/bake_uv_vert.h"
#include "shaders/layout.h"

namespace locshade::bake {
namespace {

namespace layout = gpu::layout;

constexpr VkFormat kTexelFormat = VK_FORMAT_R32_SFLOAT;
constexpr VkBufferUsageFlags kVertexUsage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                                            VK_BUFFER_USAGE_INDEX_BUFFER_BIT |
                                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

// The float whose order-preserving key (bake_resolve.comp, orderKey) is k.
float fromOrderKey(std::uint32_t k) {
  const std::uint32_t u = (k & 0x80000000u) ? k & 0x7FFFFFFFu : ~k;
  return std::bit_cast<float>(u);
}

gpu::Buffer upload(gpu::Context& context, const void* data, std::size_t bytes, const char* name) {
  gpu::Buffer buffer(context, std::max<VkDeviceSize>(bytes, 16), kVertexUsage, name);
  if (bytes) buffer.write(data, bytes);
  return buffer;
}

// Host writes of the stats buffer before the submit are visible to it
// (vkQueueSubmit's implicit host-write ordering); compute writes are made
// visible to the next compute pass and to the host.
void computeBarrier(VkCommandBuffer cb) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  barrier.dstAccessMask =
      VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                       &barrier, 0, nullptr, 0, nullptr);
}

}  // namespace

void checkBakeSize(std::uint32_t size) {
  if (size == 0 || size > kMaxBakeSize)
    throw Error("--bake-size: 1.." + std::to_string(kMaxBakeSize) + " texels per side, got " +
                std::to_string(size));
}

float uncoveredTexel() {
  return std::bit_cast<float>(layout::kBakeUncoveredBits);
}

bool isUncovered(float texel) {
  return std::bit_cast<std::uint32_t>(texel) == layout::kBakeUncoveredBits;
}

namespace {

// The draws' UVs and indices on the device, and a key buffer of one zero
// float for draws without offsets.
struct DeviceDraws {
  gpu::Buffer zeros;
  std::vector<gpu::Buffer> uvs, indices;
};

DeviceDraws uploadDraws(gpu::Context& context, std::span<const UvDraw> draws) {
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  DeviceDraws out{upload(context, zero, sizeof zero, "bake zero"), {}, {}};
  for (const UvDraw& d : draws) {
    out.uvs.push_back(upload(context, d.uvs.data(), d.uvs.size_bytes(), "bake uvs"));
    out.indices.push_back(
        upload(context, d.indices.data(), d.indices.size_bytes(), "bake indices"));
  }
  return out;
}

gpu::GraphicsPipelineDesc rasterDesc() {
  gpu::GraphicsPipelineDesc desc;
  desc.vertexSpirv = locshade_spv_bake_uv_vert;
  desc.fragmentSpirv = locshade_spv_bake_uv_frag;
  desc.bindings = {{0, sizeof(glm::vec2), VK_VERTEX_INPUT_RATE_VERTEX}};
  desc.attributes = {{0, 0, VK_FORMAT_R32G32_SFLOAT, 0}};
  desc.colorFormat = kTexelFormat;
  desc.name = "bake_uv";
  return desc;
}

// The bake's pipelines and its texel buffers for one texture size: the raster
// into the low and high targets (depth keeps the smallest and the largest
// offset), the resolve into `ping` with the range and conflicts in `stats`,
// and dilation between `ping` and `pong`.
struct BakePasses {
  BakePasses(gpu::Context& context, std::uint32_t texelsPerSide, bool withSpread)
      : size(texelsPerSide),
        texels(std::size_t{texelsPerSide} * texelsPerSide),
        rasterLayout(context, 2, sizeof(layout::BakeRasterPush),
                     VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT),
        raster(context, rasterLayout, rasterDesc()),
        low(context, texelsPerSide, texelsPerSide, kTexelFormat),
        high(context, texelsPerSide, texelsPerSide, kTexelFormat),
        resolve(context.computePipeline(locshade_spv_bake_resolve_comp, 5,
                                        sizeof(layout::BakeTexelPush), "bake_resolve")),
        dilate(context.computePipeline(locshade_spv_bake_dilate_comp, 2,
                                       sizeof(layout::BakeTexelPush), "bake_dilate")),
        ping(context, texels * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "bake ping"),
        pong(context, texels * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "bake pong"),
        stats(context, 32, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "bake stats"),
        spread(context, withSpread ? texels * sizeof(float) : 16,
               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "bake spread"),
        keepSpread(withSpread) {}

  void resetStats() {
    const std::uint32_t init[8] = {0xFFFFFFFFu, 0u, 0u, 0xFFFFFFFFu, 0u, 0u, 0u, 0u};
    stats.write(init, sizeof init);
  }

  // Every draw into the low target (depth = offset) and the high one (depth = -offset).
  void recordRaster(VkCommandBuffer cb, std::span<const UvDraw> draws, const DeviceDraws& device) {
    VkClearColorValue clear{};
    clear.float32[0] = uncoveredTexel();
    for (const auto& [target, sign] : {std::pair{&low, 1.0f}, std::pair{&high, -1.0f}}) {
      target->begin(cb, clear);
      vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, raster.handle());
      for (std::size_t i = 0; i < draws.size(); ++i) {
        const UvDraw& d = draws[i];
        if (d.indices.empty()) continue;
        layout::BakeRasterPush push{};
        push.params = {d.keyA ? d.weight : 0.0f, sign, 0.0f, 0.0f};
        push.counts = {d.keyA ? d.columns : 0u, d.keyA ? d.column : 0u, 0u, 0u};
        const gpu::Buffer* a = d.keyA ? d.keyA : &device.zeros;
        const gpu::Buffer* b = d.keyB ? d.keyB : a;
        rasterLayout.bind(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, {a, b}, &push, sizeof push);
        const VkBuffer vertex = device.uvs[i].handle();
        const VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(cb, 0, 1, &vertex, &offset);
        vkCmdBindIndexBuffer(cb, device.indices[i].handle(), 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cb, static_cast<std::uint32_t>(d.indices.size()), 1, 0, 0, 0);
      }
      target->endAndCopy(cb);
    }
    computeBarrier(cb);
  }

  void recordResolve(VkCommandBuffer cb, double tolerance) {
    layout::BakeTexelPush push{};
    push.params.x = static_cast<float>(tolerance);
    push.counts = {size, size, keepSpread ? 1u : 0u, 0};
    resolve.dispatch(cb, {&low.readback(), &high.readback(), &ping, &stats, &spread}, &push,
                     gpu::groupsFor(texels, layout::kGroupSize));
    computeBarrier(cb);
  }

  // `passes` dilation passes from `ping`; returns the buffer holding the result.
  const gpu::Buffer* recordDilation(VkCommandBuffer cb, std::uint32_t passes) {
    layout::BakeTexelPush push{};
    push.counts = {size, size, 0, 0};
    const gpu::Buffer* result = &ping;
    for (std::uint32_t pass = 0; pass < passes; ++pass) {
      const gpu::Buffer* into = result == &ping ? &pong : &ping;
      dilate.dispatch(cb, {result, into}, &push, gpu::groupsFor(texels, layout::kGroupSize));
      computeBarrier(cb);
      result = into;
    }
    return result;
  }

  std::uint32_t size;
  std::size_t texels;
  gpu::PipelineLayout rasterLayout;
  gpu::GraphicsPipeline raster;
  gpu::RenderTarget low, high;
  const gpu::ComputePipeline &resolve, &dilate;
  gpu::Buffer ping, pong, stats;
  gpu::Buffer spread;  // max - min per texel (keepSpread), else 16 unused bytes
  bool keepSpread;
};

}  // namespace

namespace {

// One texture through passes already made for its size (the raster, the
// range, the conflicts against it, dilation): two submits.
UvTexture bakeWith(gpu::Context& context, BakePasses& passes, std::span<const UvDraw> draws,
                   const UvBakeOptions& options) {
  const DeviceDraws device = uploadDraws(context, draws);
  // First submit: the raster passes and the covered range.
  passes.resetStats();
  context.submit([&](VkCommandBuffer cb) {
    passes.recordRaster(cb, draws, device);
    passes.recordResolve(cb, std::numeric_limits<float>::infinity());
  });
  UvTexture out;
  out.size = options.size;
  const auto s = passes.stats.as<std::uint32_t>();
  if (s[0] != 0xFFFFFFFFu) {
    out.lo = fromOrderKey(s[0]);
    out.hi = fromOrderKey(s[1]);
  }
  out.conflictTolerance =
      options.conflictFraction * (std::max(out.hi, 0.0f) - std::min(out.lo, 0.0f));

  // Second submit: conflicts against the range's tolerance, then dilation.
  passes.resetStats();
  const gpu::Buffer* result = nullptr;
  context.submit([&](VkCommandBuffer cb) {
    passes.recordResolve(cb, out.conflictTolerance);
    result = passes.recordDilation(cb, options.dilation);
  });
  out.covered = s[4];
  out.conflicts = s[2];
  out.firstConflict = s[3];
  const auto values = result->as<float>();
  out.texels.assign(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(passes.texels));
  if (options.keepSpread) {
    const auto spread = passes.spread.as<float>();
    out.spread.assign(spread.begin(), spread.begin() + static_cast<std::ptrdiff_t>(passes.texels));
  }
  return out;
}

}  // namespace

UvTexture bakeUv(gpu::Context& context, std::span<const UvDraw> draws,
                 const UvBakeOptions& options) {
  checkBakeSize(options.size);
  BakePasses passes(context, options.size, options.keepSpread);
  return bakeWith(context, passes, draws, options);
}

std::vector<UvTexture> bakeUvChannels(gpu::Context& context,
                                      std::span<const std::vector<UvDraw>> channels,
                                      const UvBakeOptions& options) {
  checkBakeSize(options.size);
  BakePasses passes(context, options.size, options.keepSpread);
  std::vector<UvTexture> out;
  for (const std::vector<UvDraw>& draws : channels)
    out.push_back(bakeWith(context, passes, draws, options));
  return out;
}

}  // namespace locshade::bake
