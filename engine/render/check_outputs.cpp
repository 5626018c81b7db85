#include "render/check_outputs.h"

#include <algorithm>
#include <string>

#include "gpu/finite.h"
#include "shaders/layout.h"

namespace locshade::render {
namespace {

std::string instanceTag(std::size_t index) {
  return " (instance " + std::to_string(index) + ")";
}

}  // namespace

void checkDeformOutputs(const gpu::Context& context, const InstanceBuffers& b, std::size_t index) {
  if (!context.checkFinite()) return;
  const std::string which = instanceTag(index);
  gpu::checkFinite(b.pos, std::size_t{b.vertexCount} * 3, "deform" + which + " positions", 3);
  gpu::checkFinite(b.nrm, std::size_t{b.vertexCount} * 3, "deform" + which + " normals", 3);
}

void checkTermsOutputs(const gpu::Context& context, const InstanceBuffers& b, std::size_t index,
                       std::size_t lights) {
  if (!context.checkFinite()) return;
  lights = std::min<std::size_t>(lights, gpu::layout::kMaxLights);
  gpu::checkFinite(b.terms, std::size_t{b.vertexCount} * lights * 2, "terms" + instanceTag(index),
                   lights * 2);
}

void checkVertexStageInputs(const gpu::Context& context, const GpuScene& scene,
                            const gpu::Buffer& frameData,
                            const std::function<bool(const InstanceBuffers&)>& skinsInVertexStage) {
  if (!context.checkFinite()) return;
  gpu::checkFiniteInput(frameData, sizeof(gpu::layout::FrameData) / sizeof(float), "toon",
                        "frame block");
  const auto& instances = scene.instances();
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const InstanceBuffers& b = instances[i];
    if (!skinsInVertexStage(b)) continue;
    gpu::checkFiniteInput(b.jointMatrices, b.lastJoints.size() * 16, "toon" + instanceTag(i),
                          "joint matrices");
  }
}

}  // namespace locshade::render
