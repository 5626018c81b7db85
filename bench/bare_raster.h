#pragma once
// The frame benchmark's yardstick: what lavapipe needs at all to draw a
// frame's triangles. The same index and position buffers as the renderer,
// the same RenderTarget (clear, draw, copy to the host buffer), the same
// submit-and-wait and the same copy of the pixels out of the mapped buffer,
// but a shader that only transforms positions and writes a constant colour
// (no varyings), back faces culled as the frames cull them. A locshade
// frame's wall over this one's is the share of the frame that is ours rather
// than lavapipe's floor.
#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "gpu/target.h"

namespace locshade::bench {

class BareRaster {
 public:
  BareRaster(gpu::Context& context, std::uint32_t width, std::uint32_t height);
  // Draws `indexCount` uint32 indices of `positions` (3 floats per vertex)
  // with `viewProj`, waits and copies the pixels into `pixels`; returns the
  // CPU wall time in ms (record + submit + wait + copy).
  double draw(const gpu::Buffer& positions, const gpu::Buffer& indices, std::uint32_t indexCount,
              const glm::mat4& viewProj, std::vector<std::uint8_t>& pixels);

 private:
  gpu::Context& context_;
  gpu::PipelineLayout layout_;
  gpu::RenderTarget target_;
  gpu::GraphicsPipeline pipeline_;
};

}  // namespace locshade::bench
