#include "bare_raster.h"

#include <array>

#include "clock.h"
#include "shaders/bare_raster_frag.h"
#include "shaders/bare_raster_vert.h"

namespace locshade::bench {
namespace {

gpu::GraphicsPipelineDesc describe() {
  gpu::GraphicsPipelineDesc d;
  d.vertexSpirv = locshade_spv_bare_raster_vert;
  d.fragmentSpirv = locshade_spv_bare_raster_frag;
  d.bindings = {{0, 3 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX}};
  d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
  d.colorFormat = VK_FORMAT_R8G8B8A8_UNORM;  // the renderer's PNG target
  d.name = "bare raster";
  // The benchmark's meshes have no material (glTF's default: single-sided),
  // so their frames cull back faces; the yardstick draws the same triangles.
  d.cullMode = VK_CULL_MODE_BACK_BIT;
  return d;
}

}  // namespace

BareRaster::BareRaster(gpu::Context& context, std::uint32_t width, std::uint32_t height)
    : context_(context),
      layout_(context, 0, sizeof(glm::mat4), VK_SHADER_STAGE_VERTEX_BIT),
      target_(context, width, height, VK_FORMAT_R8G8B8A8_UNORM),
      pipeline_(context, layout_, describe()) {}

double BareRaster::draw(const gpu::Buffer& positions, const gpu::Buffer& indices,
                        std::uint32_t indexCount, const glm::mat4& viewProj,
                        std::vector<std::uint8_t>& pixels) {
  const auto start = Clock::now();
  context_.submit([&](VkCommandBuffer cb) {
    target_.begin(cb);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.handle());
    vkCmdPushConstants(cb, layout_.handle(), VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(viewProj),
                       &viewProj);
    const VkBuffer buffer = positions.handle();
    const VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cb, 0, 1, &buffer, &zero);
    vkCmdBindIndexBuffer(cb, indices.handle(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cb, indexCount, 1, 0, 0, 0);
    target_.endAndCopy(cb);
  });
  const auto* bytes = static_cast<const std::uint8_t*>(target_.readback().mapped());
  pixels.assign(bytes, bytes + target_.readback().size());
  return msSince(start);
}

}  // namespace locshade::bench
