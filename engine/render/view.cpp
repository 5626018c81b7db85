#include "render/view.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace locshade::render {
namespace {

glm::dvec3 safeNormalize(glm::dvec3 v, glm::dvec3 fallback) {
  const double len = glm::length(v);
  return len > 0.0 ? v / len : fallback;
}

}  // namespace

CameraState defaultCamera(const Framing& framing, UpAxis up) {
  CameraState camera;
  camera.target = framing.box.centre();
  if (up == UpAxis::Z) {
    camera.eye = camera.target - glm::dvec3(0.0, framing.distance, 0.0);
    camera.up = glm::dvec3(0.0, 0.0, 1.0);
  } else {
    camera.eye = camera.target + glm::dvec3(0.0, 0.0, framing.distance);
  }
  return camera;
}

std::optional<CameraState> sceneCamera(const scene::Scene& scene, const scene::Pose& pose) {
  if (scene.cameras.empty()) return std::nullopt;
  // Depth-first from the roots, as the instances are ordered.
  std::vector<int> stack(scene.roots.rbegin(), scene.roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const scene::Node& node = scene.nodes[static_cast<std::size_t>(n)];
    if (node.camera == 0) {
      const glm::dmat4 world(pose.world[static_cast<std::size_t>(n)]);
      const scene::Camera& cam = scene.cameras[0];
      CameraState state;
      state.eye = glm::dvec3(world[3]);
      const glm::dvec3 forward = safeNormalize(-glm::dvec3(world[2]), {0.0, 0.0, -1.0});
      state.target = state.eye + forward;
      state.up = safeNormalize(glm::dvec3(world[1]), {0.0, 1.0, 0.0});
      state.yfov = cam.yfov;
      state.znear = cam.znear;
      state.zfar = cam.zfar;
      return state;
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
  }
  return std::nullopt;
}

LightState defaultLight(const CameraState& camera) {
  const glm::dvec3 forward = safeNormalize(camera.target - camera.eye, {0.0, 0.0, -1.0});
  const glm::dvec3 right = safeNormalize(glm::cross(forward, camera.up), {1.0, 0.0, 0.0});
  const glm::dvec3 up = glm::cross(right, forward);
  LightState light;
  light.direction = glm::normalize(forward - kKeyLightUp * up + kKeyLightSide * right);
  return light;
}

std::vector<int> lightNodes(const scene::Scene& scene) {
  std::vector<int> found;
  std::vector<int> stack(scene.roots.rbegin(), scene.roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const scene::Node& node = scene.nodes[static_cast<std::size_t>(n)];
    if (node.light >= 0) found.push_back(n);
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
  }
  return found;
}

std::vector<LightState> sceneLights(const scene::Scene& scene, const scene::Pose& pose) {
  std::vector<LightState> lights;
  for (const int n : lightNodes(scene)) {
    const scene::Node& node = scene.nodes[static_cast<std::size_t>(n)];
    const scene::Light& src = scene.lights[static_cast<std::size_t>(node.light)];
    const glm::dmat4 world(pose.world[static_cast<std::size_t>(n)]);
    LightState light;
    light.type = src.type == scene::Light::Type::Directional ? LightState::Type::Directional
                 : src.type == scene::Light::Type::Point     ? LightState::Type::Point
                                                             : LightState::Type::Spot;
    light.position = glm::dvec3(world[3]);
    light.direction = safeNormalize(-glm::dvec3(world[2]), {0.0, 0.0, -1.0});
    light.color = glm::dvec3(src.color) * static_cast<double>(src.intensity);
    light.cosOuter = std::cos(static_cast<double>(src.outerConeAngle));
    light.cosInner = std::cos(static_cast<double>(src.innerConeAngle));
    light.range = src.range;
    lights.push_back(light);
  }
  return lights;
}

glm::dmat4 viewMatrix(const CameraState& camera) {
  return glm::lookAtRH(camera.eye, camera.target, camera.up);
}

ClipPlanes clipPlanes(const CameraState& camera, const scene::Bounds& bounds) {
  const double radius = std::max(0.5 * bounds.diagonal(), 1e-9);
  const double distance = glm::length(bounds.centre() - camera.eye);
  ClipPlanes planes{camera.znear, camera.zfar};
  // Derived planes: everything within the bounding sphere (doubled, since the
  // animation can leave the frame-0 bounds) stays between them.
  if (planes.znear <= 0.0) planes.znear = std::max(distance - 2.0 * radius, 1e-3 * radius);
  if (planes.zfar <= 0.0 || planes.zfar <= planes.znear)
    planes.zfar = std::max(distance + 2.0 * radius, 2.0 * planes.znear);
  return planes;
}

glm::dmat4 projectionMatrix(const CameraState& camera, double aspect, const scene::Bounds& bounds) {
  const ClipPlanes planes = clipPlanes(camera, bounds);
  glm::dmat4 proj = glm::perspectiveRH_ZO(camera.yfov, aspect, planes.znear, planes.zfar);
  proj[1][1] *= -1.0;  // Vulkan's clip space has y pointing down
  return proj;
}

}  // namespace locshade::render

namespace locshade::render {

ViewSetup sceneViewSetup(const scene::Scene& scene, const scene::Pose& pose, const Framing& framing,
                         UpAxis up) {
  ViewSetup setup;
  const std::optional<CameraState> camera = sceneCamera(scene, pose);
  setup.camera = camera ? *camera : defaultCamera(framing, up);
  setup.lights = sceneLights(scene, pose);
  if (setup.lights.empty()) setup.lights.push_back(defaultLight(setup.camera));
  return setup;
}

}  // namespace locshade::render
