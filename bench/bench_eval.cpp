#include "bench_eval.h"

#include "shaders/layout.h"
#include "shaders/rbf_eval_ssbo_comp.h"

namespace locshade::bench {

namespace layout = gpu::layout;

GpuEvaluator::GpuEvaluator(gpu::Context& context)
    : context_(context),
      pass_(context),
      ssbo_(context, locshade_spv_rbf_eval_ssbo_comp, 4, sizeof(layout::RbfPush),
            "bench rbf_eval_ssbo") {}

void GpuEvaluator::evaluate(const gpu::Buffer& positions, const glm::dmat4& model,
                            const edit::RbfFit& fit, std::span<const glm::uvec2> targets,
                            gpu::Buffer& out) {
  pass_.evaluate(positions, model, fit, targets, out, 1, 0);
}

void GpuEvaluator::dispatch(const gpu::Buffer& positions, const gpu::Buffer& targets,
                            const session::RbfCentres& centres, gpu::Buffer& out,
                            const glm::mat4& model, std::uint32_t targetCount) {
  context_.submit([&](VkCommandBuffer cb) {
    pass_.record(cb, positions, glm::dmat4(model), targets, targetCount, centres, out, 1, 0);
  });
}

void GpuEvaluator::dispatchSsbo(const gpu::Buffer& positions, const gpu::Buffer& targets,
                                const gpu::Buffer& centres, gpu::Buffer& out,
                                const glm::mat4& model, const glm::vec4& poly,
                                std::uint32_t targetCount, std::uint32_t centreCount) {
  layout::RbfPush push{};
  push.model = model;
  push.poly = poly;
  push.counts = glm::uvec4(targetCount, centreCount, 0u, 1u);
  const std::uint32_t invocations = gpu::groupsFor(targetCount, layout::kRbfPointsPerInvocation);
  context_.submit([&](VkCommandBuffer cb) {
    ssbo_.dispatch(cb, {&positions, &targets, &centres, &out}, &push,
                   gpu::groupsFor(invocations, layout::kGroupSize));
    gpu::passBarrier(cb);
  });
}

}  // namespace locshade::bench
