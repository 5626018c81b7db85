#pragma once
// The camera and lights a frame is shaded with, resolved to world space:
// from the glTF (camera 0's node, KHR_lights_punctual nodes) or, when the
// scene has none, the stroke-log spec's defaults (a 35-degree camera looking
// along -Z at the frame-0 surface, a studio key light from its upper left).
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "render/framing.h"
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

// The spec's default camera: yfov 35 degrees, looking along -Z with +Y up
// (or along +Y with +Z up, the front view of Z-up tools such as Blender) at
// the centre of framing.box, framing.distance from it (render/framing.h).
CameraState defaultCamera(const Framing& framing, UpAxis up = UpAxis::Y);

// The camera of the first node (depth-first from the roots) that uses camera
// 0, posed; nullopt when the scene has no camera.
std::optional<CameraState> sceneCamera(const scene::Scene& scene, const scene::Pose& pose);

// The spec's default light: white, directional, a studio key from above the
// camera and to its left, travelling along normalise(forward - up + right)
// of `camera`: 54.7 degrees off the view axis (45 to the side, 35 up), so
// the terminator L.N = 0.5 crosses what the camera sees and both tones show
// (a surface facing the camera is lit at L.N 0.577, one facing right or down
// is in shade). A key nearer the camera (normalise(forward - 0.5 up + 0.5
// right), 35 degrees off) lit almost every surface a camera sees: the
// rigged figure and the cow came out all lit, with nothing for a light
// stroke to do.
inline constexpr double kKeyLightUp = 1.0;
inline constexpr double kKeyLightSide = 1.0;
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
// with the camera of `framing` (frameSubject at frame 0). Lights beyond
// kMaxLights are dropped (the caller reports it).
struct ViewSetup {
  CameraState camera;
  std::vector<LightState> lights;
};
ViewSetup sceneViewSetup(const scene::Scene& scene, const scene::Pose& pose, const Framing& framing,
                         UpAxis up = UpAxis::Y);

}  // namespace locshade::render
