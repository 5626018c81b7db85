#pragma once
// The camera and lights a frame is shaded with, resolved to world space:
// from the glTF (camera 0's node, KHR_lights_punctual nodes) or, when the
// scene has none, the stroke-log spec's defaults (a 35-degree camera looking
// along -Z at the frame-0 bounds, a key light from its upper left).
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "scene/pose.h"
#include "scene/reference.h"

namespace locshade::render {

struct CameraState {
  glm::dvec3 eye{0.0, 0.0, 1.0};
  glm::dvec3 target{0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double yfov = 0.6108652382;  // radians (35 degrees)
  double znear = 0.0;          // 0: derived from the scene bounds
  double zfar = 0.0;           // 0: derived from the scene bounds
};

struct LightState {
  enum class Type : std::uint32_t { Directional = 0, Point = 1, Spot = 2 };
  Type type = Type::Directional;
  glm::dvec3 position{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};  // unit, the way the light travels
  glm::dvec3 color{1.0};                 // colour x intensity
  double cosOuter = 0.0;                 // spot only
  double cosInner = 1.0;                 // spot only
  double range = 0.0;                    // 0: infinite
};

// Which way is up in a scene with no camera of its own. glTF is +Y up, so
// Y unless the scene looks like a +Z-up asset (converted without the axis
// swap, as OBJ and CAD exports often are): its frame-0 bounds are tallest
// along Z, kZUpRatio times their Y extent or more. A long Y-up object (a
// horse seen from the side) meets that test too: pass the axis explicitly
// then (locshade-replay --up y). 1.25 separates the busts and standing
// figures measured here (Z/Y 1.37 for a Z-up bust, at most 1.02 for the
// Y-up sample assets) with room either side.
enum class UpAxis { Y, Z };
inline constexpr double kZUpRatio = 1.25;
UpAxis detectUpAxis(const scene::Bounds& bounds);

// The spec's default camera: yfov 35 degrees, looking along -Z (+Y up) at the
// centre of `bounds`, back far enough that the bounding sphere fits both the
// vertical and the horizontal field of view at `aspect` (width / height). For
// a +Z-up scene the same view turned to its axes: looking along +Y with +Z up
// (the front view of Z-up tools such as Blender).
CameraState defaultCamera(const scene::Bounds& bounds, double aspect, UpAxis up = UpAxis::Y);

// The camera of the first node (depth-first from the roots) that uses camera
// 0, posed; nullopt when the scene has no camera.
std::optional<CameraState> sceneCamera(const scene::Scene& scene, const scene::Pose& pose);

// The spec's default light: white, directional, travelling along
// normalise(forward - 0.5 up + 0.5 right) of `camera`.
LightState defaultLight(const CameraState& camera);

// The nodes carrying a KHR_lights_punctual light, depth-first from the roots:
// the one home of the light order (light i of a shot is the i-th of these,
// in the renderer, the report and the export).
std::vector<int> lightNodes(const scene::Scene& scene);

// Every KHR_lights_punctual light of the default scene, posed, in the order
// of lightNodes.
std::vector<LightState> sceneLights(const scene::Scene& scene, const scene::Pose& pose);

// The near and far planes a frame is projected with: the camera's own, or,
// where it leaves them at 0, derived from `bounds` (everything within twice
// the bounding sphere stays between them). Scene units from the eye.
struct ClipPlanes {
  double znear = 0.0;
  double zfar = 0.0;
};
ClipPlanes clipPlanes(const CameraState& camera, const scene::Bounds& bounds);

// View and projection matrices (Vulkan clip space: y down, depth 0..1).
// `bounds` gives near/far planes when the camera leaves them at 0.
glm::dmat4 viewMatrix(const CameraState& camera);
glm::dmat4 projectionMatrix(const CameraState& camera, double aspect, const scene::Bounds& bounds);

}  // namespace locshade::render

namespace locshade::render {

// The camera and lights of a frame when the stroke log sets none: the
// scene's (camera 0, its KHR_lights_punctual lights), else the defaults above
// computed from the frame-0 bounds. Lights beyond kMaxLights are dropped (the
// caller reports it).
struct ViewSetup {
  CameraState camera;
  std::vector<LightState> lights;
};
ViewSetup sceneViewSetup(const scene::Scene& scene, const scene::Pose& pose,
                         const scene::Bounds& frame0Bounds, double aspect, UpAxis up = UpAxis::Y);

}  // namespace locshade::render
