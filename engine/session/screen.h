#pragma once
// Screen geometry of a shot's camera: the ray a screen point casts (what
// screen samples and picks resolve with) and the brush circle a front end
// draws under the cursor. Screen points are (u, v) in [0, 1]², from the
// image's top-left corner, for an image of the shot's aspect.
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "render/renderer.h"
#include "scene/scene.h"

namespace locshade::session {

// A world-space ray (origin on the near plane, direction to the far plane)
// through screen point uv of `camera` for an image of `aspect`.
std::pair<glm::dvec3, glm::dvec3> screenRay(const render::CameraState& camera, double aspect,
                                            const scene::Bounds& bounds, glm::dvec2 uv);

// Points of the brush circle a front end draws under the cursor.
inline constexpr int kOutlinePoints = 32;

// The brush circle of `radius` (scene units) around `centre` on the plane of
// the triangle (a, b, c), projected as the raster pass projects
// (render/view.h), so it lies on the surface: kOutlinePoints screen points
// in order, less those behind the eye.
std::vector<glm::dvec2> brushOutline(const render::CameraState& camera, double aspect,
                                     const scene::Bounds& bounds, glm::dvec3 centre,
                                     const glm::dvec3 (&triangle)[3], double radius);

}  // namespace locshade::session
