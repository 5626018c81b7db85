#include "session/screen.h"

#include <cmath>
#include <numbers>

#include "render/view.h"

namespace locshade::session {

std::pair<glm::dvec3, glm::dvec3> screenRay(const render::CameraState& camera, double aspect,
                                            const scene::Bounds& bounds, glm::dvec2 uv) {
  const glm::dmat4 viewProj =
      render::projectionMatrix(camera, aspect, bounds) * render::viewMatrix(camera);
  const glm::dmat4 inverse = glm::inverse(viewProj);
  const glm::dvec2 ndc = 2.0 * uv - 1.0;  // Vulkan: y down, so v = 0 is the top
  glm::dvec4 nearPoint = inverse * glm::dvec4(ndc, 0.0, 1.0);
  glm::dvec4 farPoint = inverse * glm::dvec4(ndc, 1.0, 1.0);
  nearPoint /= nearPoint.w;
  farPoint /= farPoint.w;
  return {glm::dvec3(nearPoint), glm::dvec3(farPoint) - glm::dvec3(nearPoint)};
}

std::vector<glm::dvec2> brushOutline(const render::CameraState& camera, double aspect,
                                     const scene::Bounds& bounds, glm::dvec3 centre,
                                     const glm::dvec3 (&triangle)[3], double radius) {
  const auto& [a, b, c] = triangle;
  glm::dvec3 n = glm::cross(b - a, c - a);
  n = glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0.0, 0.0, 1.0);
  const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 t1 = glm::normalize(glm::cross(n, helper));
  const glm::dvec3 t2 = glm::cross(n, t1);
  const glm::dmat4 viewProj =
      render::projectionMatrix(camera, aspect, bounds) * render::viewMatrix(camera);
  std::vector<glm::dvec2> outline;
  for (int i = 0; i < kOutlinePoints; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / kOutlinePoints;
    const glm::dvec3 p = centre + radius * (std::cos(angle) * t1 + std::sin(angle) * t2);
    const glm::dvec4 clip = viewProj * glm::dvec4(p, 1.0);
    if (clip.w <= 0.0) continue;  // behind the eye
    outline.push_back({0.5 * (clip.x / clip.w + 1.0), 0.5 * (clip.y / clip.w + 1.0)});
  }
  return outline;
}

}  // namespace locshade::session
