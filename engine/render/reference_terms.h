#pragma once
// fp64 CPU twin of shaders/terms.comp: per vertex and light, L.N and H.N
// (H = normalize(L + V), V towards the eye), times the spot-cone factor.
#include <vector>

#include "render/view.h"
#include "scene/reference.h"

namespace locshade::render {

// Returns terms[(v * lights.size() + l) * 2 + c], c = 0 for L.N, 1 for H.N.
std::vector<double> shadingTermsReference(const scene::DeformedVertices& vertices,
                                          const std::vector<LightState>& lights, glm::dvec3 eye);

}  // namespace locshade::render
