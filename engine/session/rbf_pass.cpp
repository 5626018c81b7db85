#include "session/rbf_pass.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/context.h"
#include "shaders/layout.h"
#include "shaders/rbf_eval_comp.h"

namespace locshade::session {

namespace layout = gpu::layout;

RbfPass::RbfPass(gpu::Context& context)
    : context_(context),
      pipeline_(context.computePipeline(locshade_spv_rbf_eval_comp, 4, sizeof(layout::RbfPush),
                                        "rbf_eval", 1u << 2)) {}

RbfCentres RbfPass::upload(const edit::RbfFit& fit) const {
  RbfCentres c;
  c.count = static_cast<std::uint32_t>(fit.centres.size());
  c.poly = glm::vec4(fit.polyCentred);
  c.origin = fit.centre;
  constexpr std::size_t kChunk = layout::kRbfCentresPerChunk;
  std::vector<glm::vec4> chunk(kChunk);
  // at least one chunk, so a pass always binds a buffer and writes the tail
  const std::size_t chunks = std::max<std::size_t>(1, (fit.centres.size() + kChunk - 1) / kChunk);
  for (std::size_t k = 0; k < chunks; ++k) {
    const std::size_t begin = k * kChunk;
    const std::size_t n =
        std::min(kChunk, fit.centres.size() - std::min(fit.centres.size(), begin));
    std::fill(chunk.begin(), chunk.end(), glm::vec4(0.0f));
    for (std::size_t i = 0; i < n; ++i)
      chunk[i] = glm::vec4(glm::vec3(fit.centres[begin + i] - fit.centre),
                           static_cast<float>(fit.weights[begin + i]));
    gpu::Buffer b(context_, sizeof(glm::vec4) * kChunk, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                  "rbf centres");
    b.write(std::span<const glm::vec4>(chunk));
    c.chunks.push_back(std::move(b));
  }
  return c;
}

void RbfPass::record(VkCommandBuffer cb, const gpu::Buffer& positions, const glm::dmat4& model,
                     const gpu::Buffer& targets, std::uint32_t targetCount,
                     const RbfCentres& centres, gpu::Buffer& out, std::uint32_t columns,
                     std::uint32_t column) const {
  if (targetCount == 0) return;
  layout::RbfPush push{};
  push.model = glm::mat4(glm::translate(glm::dmat4(1.0), -centres.origin) * model);
  const std::uint32_t invocations = gpu::groupsFor(targetCount, layout::kRbfPointsPerInvocation);
  for (std::size_t k = 0; k < centres.chunks.size(); ++k) {
    const std::uint32_t first = static_cast<std::uint32_t>(k) * layout::kRbfCentresPerChunk;
    push.poly = k == 0 ? centres.poly : glm::vec4(0.0f);
    push.counts = glm::uvec4(
        targetCount,
        std::min(centres.count - std::min(centres.count, first), layout::kRbfCentresPerChunk),
        column, columns);
    push.flags = glm::uvec4(k == 0 ? 0u : 1u, 0u, 0u, 0u);
    pipeline_.dispatch(cb, {&positions, &targets, &centres.chunks[k], &out}, &push,
                       gpu::groupsFor(invocations, layout::kGroupSize));
    gpu::passBarrier(cb);
  }
}

void RbfPass::evaluate(const gpu::Buffer& positions, const glm::dmat4& model,
                       const edit::RbfFit& fit, std::span<const glm::uvec2> targets,
                       gpu::Buffer& out, std::uint32_t columns, std::uint32_t column) const {
  if (targets.empty()) return;
  const RbfCentres centres = upload(fit);
  gpu::Buffer targetBuffer(context_, targets.size_bytes(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                           "rbf targets");
  targetBuffer.write(targets);
  context_.submit([&](VkCommandBuffer cb) {
    record(cb, positions, model, targetBuffer, static_cast<std::uint32_t>(targets.size()), centres,
           out, columns, column);
  });
}

}  // namespace locshade::session
