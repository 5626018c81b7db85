#pragma once
// The RBF sum alone, for section "loop": the editor's GPU pass
// (session::RbfPass, shaders/rbf_eval.comp) timed with and without its
// uploads, the storage-buffer shader it replaced, and the yardstick they are
// compared with, a plain two-thread C++ loop over the same fp32 sum.
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "edit/rbf.h"
#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "session/rbf_pass.h"

namespace locshade::bench {

class GpuEvaluator {
 public:
  explicit GpuEvaluator(gpu::Context& context);
  // As the editor evaluates a fit (RbfPass::evaluate: centres and targets
  // uploaded to fresh buffers, one submit + wait). targets: (index written
  // in `out`, vertex read from `positions`); model: positions -> world.
  void evaluate(const gpu::Buffer& positions, const glm::dmat4& model, const edit::RbfFit& fit,
                std::span<const glm::uvec2> targets, gpu::Buffer& out);
  // The editor's dispatches alone on buffers already uploaded (record +
  // submit + wait); u = model · p, one column.
  void dispatch(const gpu::Buffer& positions, const gpu::Buffer& targets,
                const session::RbfCentres& centres, gpu::Buffer& out, const glm::mat4& model,
                std::uint32_t targetCount);
  // The same with bench/rbf_eval_ssbo.comp: centres as vec4(x − origin, w)
  // in a storage buffer, one dispatch.
  void dispatchSsbo(const gpu::Buffer& positions, const gpu::Buffer& targets,
                    const gpu::Buffer& centres, gpu::Buffer& out, const glm::mat4& model,
                    const glm::vec4& poly, std::uint32_t targetCount, std::uint32_t centreCount);
  const session::RbfPass& pass() const { return pass_; }

 private:
  gpu::Context& context_;
  session::RbfPass pass_;
  gpu::ComputePipeline ssbo_;
};

// The RBF sum Σ_j w_j ‖p_i − c_j‖ in fp32 for every point, as a plain C++
// loop (8 points per pass over the centres, vectorised by the compiler; no
// intrinsics) split over `threads` std::threads created per call
// (bench_loop.cpp).
void cpuSumFp32(std::span<const glm::vec3> points, std::span<const glm::vec4> centres,
                std::span<float> out, unsigned threads);

}  // namespace locshade::bench
