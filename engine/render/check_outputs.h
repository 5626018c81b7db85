#pragma once
// The NaN/Inf checks of a frame's passes (gpu/finite.h), kept out of
// renderer.cpp so the renderer calls each in one line. All do nothing unless
// context.checkFinite(); each throws locshade::Error naming the pass, the
// instance and the first bad float.
#include <cstddef>
#include <functional>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "render/gpu_scene.h"

namespace locshade::render {

// After deform.comp: instance `index`'s deformed positions and normals (pass "deform").
void checkDeformOutputs(const gpu::Context& context, const InstanceBuffers& b, std::size_t index);

// After terms.comp: its terms for `lights` lights (pass "terms", at most kMaxLights).
void checkTermsOutputs(const gpu::Context& context, const InstanceBuffers& b, std::size_t index,
                       std::size_t lights);

// Before the raster pass, whose vertex stage writes nothing the CPU can read:
// the frame block (lights, eye) and the joint matrices of every instance that
// `skinsInVertexStage` (pass "toon").
void checkVertexStageInputs(const gpu::Context& context, const GpuScene& scene,
                            const gpu::Buffer& frameData,
                            const std::function<bool(const InstanceBuffers&)>& skinsInVertexStage);

}  // namespace locshade::render
