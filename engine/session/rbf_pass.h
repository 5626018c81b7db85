#pragma once
// The GPU evaluation of an RBF fit (shaders/rbf_eval.comp) at the vertices of
// a stroke region: the editor's pass, and the one the benchmark times.
//
// Centres are uploaded relative to the fit's centre (subtracted in double) as
// vec4(x, y, z, weight) in uniform-buffer chunks of kRbfCentresPerChunk; the
// positions buffer is mapped to world space minus that centre by one matrix
// composed in double, so a rigid instance far from the origin loses no
// precision. One dispatch per chunk, each after the first adding to the
// column; the result is bit-identical run to run.
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>
#include <glm/glm.hpp>

#include "edit/rbf.h"
#include "gpu/buffer.h"
#include "gpu/pipeline.h"

namespace locshade::session {

// A fit's centres as the pass reads them.
struct RbfCentres {
  std::vector<gpu::Buffer> chunks;  // kRbfCentresPerChunk vec4 each (the last zero-padded)
  std::uint32_t count = 0;          // centres in all
  glm::vec4 poly{0.0f};             // the fit's linear tail relative to its centre
  glm::dvec3 origin{0.0};           // the fit's centre, subtracted from the centres
};

class RbfPass {
 public:
  explicit RbfPass(gpu::Context& context);

  RbfCentres upload(const edit::RbfFit& fit) const;

  // Records the dispatches (one per chunk, a barrier after each) writing
  // column `column` of `out` (`columns` floats per written index) at
  // targets[k].x with f evaluated at the position of vertex targets[k].y.
  // model maps the positions buffer (3 floats per vertex) to world space.
  void record(VkCommandBuffer cb, const gpu::Buffer& positions, const glm::dmat4& model,
              const gpu::Buffer& targets, std::uint32_t targetCount, const RbfCentres& centres,
              gpu::Buffer& out, std::uint32_t columns, std::uint32_t column) const;

  // Uploads the centres and targets, records and submits, and waits.
  void evaluate(const gpu::Buffer& positions, const glm::dmat4& model, const edit::RbfFit& fit,
                std::span<const glm::uvec2> targets, gpu::Buffer& out, std::uint32_t columns,
                std::uint32_t column) const;

 private:
  gpu::Context& context_;
  const gpu::ComputePipeline& pipeline_;  // shared per context (Context::computePipeline)
};

}  // namespace locshade::session
