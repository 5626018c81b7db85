#include "render/reference_terms.h"

#include <algorithm>
#include <cmath>

namespace locshade::render {
namespace {

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

glm::dvec3 normalizeOr(glm::dvec3 v, glm::dvec3 fallback) {
  const double len = glm::length(v);
  return len > 0.0 ? v / len : fallback;
}

}  // namespace

std::vector<double> shadingTermsReference(const scene::DeformedVertices& vertices,
                                          const std::vector<LightState>& lights, glm::dvec3 eye) {
  const std::size_t n = vertices.positions.size();
  std::vector<double> terms(n * lights.size() * 2);
  for (std::size_t v = 0; v < n; ++v) {
    const glm::dvec3 p = vertices.positions[v];
    const glm::dvec3 nrm = normalizeOr(vertices.normals[v], {0.0, 0.0, 1.0});
    const glm::dvec3 view = normalizeOr(eye - p, nrm);
    for (std::size_t l = 0; l < lights.size(); ++l) {
      const LightState& light = lights[l];
      double cone = 1.0;
      glm::dvec3 L;
      if (light.type == LightState::Type::Directional) {
        L = -light.direction;
      } else {
        L = normalizeOr(light.position - p, {0.0, 0.0, 1.0});
        if (light.type == LightState::Type::Spot)
          cone = smoothstep(light.cosOuter, std::max(light.cosInner, light.cosOuter + 1e-6),
                            glm::dot(-L, light.direction));
      }
      const glm::dvec3 h = normalizeOr(L + view, nrm);
      terms[(v * lights.size() + l) * 2] = cone * glm::dot(L, nrm);
      terms[(v * lights.size() + l) * 2 + 1] = cone * glm::dot(h, nrm);
    }
  }
  return terms;
}

}  // namespace locshade::render
