#include "render/check_outputs.h"

#include <algorithm>
#include <string>

#include "gpu/finite.h"
#include "shaders/layout.h"

namespace locshade::render {

void checkComputeOutputs(const gpu::Context& context, const GpuScene& scene, std::size_t lights) {
  if (!context.checkFinite()) return;
  lights = std::min<std::size_t>(lights, gpu::layout::kMaxLights);
  const auto& instances = scene.instances();
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const InstanceBuffers& b = instances[i];
    const std::string which = " (instance " + std::to_string(i) + ")";
    if (b.deforms()) {
      gpu::checkFinite(b.pos, std::size_t{b.vertexCount} * 3, "deform" + which + " positions", 3);
      gpu::checkFinite(b.nrm, std::size_t{b.vertexCount} * 3, "deform" + which + " normals", 3);
    }
    gpu::checkFinite(b.terms, std::size_t{b.vertexCount} * lights * 2, "terms" + which, lights * 2);
  }
}

}  // namespace locshade::render
