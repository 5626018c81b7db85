#pragma once
// The NaN/Inf check of a frame's compute passes (gpu/finite.h), kept out of
// renderer.cpp so the renderer calls it in one line after its submit.
#include <cstddef>

#include "gpu/context.h"
#include "render/gpu_scene.h"

namespace locshade::render {

// When context.checkFinite(): the deformed positions and normals of every
// deforming instance (pass "deform") and the shading terms of every instance
// for `lights` lights (pass "terms", at most kMaxLights) hold only finite
// floats; else throws locshade::Error naming the pass, instance and vertex.
void checkComputeOutputs(const gpu::Context& context, const GpuScene& scene, std::size_t lights);

}  // namespace locshade::render
