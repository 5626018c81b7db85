#include "session/shot.h"

#include <cmath>

#include "error.h"
#include "scene/pose.h"
#include "scene/reference.h"
#include "shaders/layout.h"

namespace locshade::session {
namespace {

std::string strokeField(std::size_t index, const std::string& field) {
  return "strokes[" + std::to_string(index) + "]." + field;
}

int resolveAnimation(const edit::StrokeLog& log, const scene::Scene& scene) {
  if (!log.animation) return scene.animations.empty() ? -1 : 0;
  if (const int* index = std::get_if<int>(&*log.animation)) {
    if (*index < 0 || static_cast<std::size_t>(*index) >= scene.animations.size())
      throw Error("animation: index " + std::to_string(*index) +
                  " is out of range (the scene has " + std::to_string(scene.animations.size()) +
                  " animation(s))");
    return *index;
  }
  const std::string& name = std::get<std::string>(*log.animation);
  for (std::size_t i = 0; i < scene.animations.size(); ++i)
    if (scene.animations[i].name == name) return static_cast<int>(i);
  std::string names;
  for (const auto& a : scene.animations)
    names += (names.empty() ? "" : ", ") + ("\"" + a.name + "\"");
  throw Error("animation: no animation named \"" + name +
              "\" (the scene has: " + (names.empty() ? "none" : names) + ")");
}

render::LightState fromSpec(const edit::LightSpec& spec, int frame) {
  render::LightState light;
  const glm::dvec3 value = edit::lightValueAt(spec, frame);
  if (spec.type == edit::LightSpec::Type::Directional) {
    light.type = render::LightState::Type::Directional;
    light.direction = glm::normalize(value);
  } else {
    light.type = render::LightState::Type::Point;
    light.position = value;
  }
  light.color = spec.color * spec.intensity;
  return light;
}

}  // namespace

scene::Pose Shot::poseAt(int frame) const {
  return scene::evaluatePose(*scene, animation, scene::frameTime(frame, fps));
}

void Shot::checkLight(const edit::Stroke& stroke, std::size_t index) const {
  constexpr int shaded = static_cast<int>(gpu::layout::kMaxLights);
  if (stroke.light >= lights)
    throw Error(strokeField(index, "light") + ": " + std::to_string(stroke.light) +
                " is out of range (the shot has " + std::to_string(lights) + " light(s))");
  if (stroke.light >= shaded)
    throw Error(strokeField(index, "light") + ": " + std::to_string(stroke.light) +
                " is a light the renderer does not shade (it shades the first " +
                std::to_string(shaded) + " of the shot's " + std::to_string(lights) +
                " lights, 0-" + std::to_string(shaded - 1) + ")");
}

int Shot::lightCount() const {
  if (log->lights) return static_cast<int>(log->lights->size());
  const scene::Pose pose = poseAt(0);
  return static_cast<int>(std::max<std::size_t>(render::sceneLights(*scene, pose).size(), 1));
}

render::FrameState Shot::frameState(int frame, const scene::Pose& pose) const {
  render::FrameState state;
  state.pose = &pose;
  state.bounds = bounds0;
  state.shading = shading;
  const render::ViewSetup setup = render::sceneViewSetup(*scene, pose, bounds0, aspect, up);
  state.camera = setup.camera;
  if (log->camera) {
    const edit::CameraPose cam = edit::cameraAt(*log->camera, frame);
    state.camera = render::CameraState{};
    state.camera.eye = cam.eye;
    state.camera.target = cam.target;
    state.camera.up = cam.up;
    state.camera.yfov = cam.yfovDeg * M_PI / 180.0;
  }
  if (log->lights) {
    for (const edit::LightSpec& spec : *log->lights) state.lights.push_back(fromSpec(spec, frame));
  } else {
    state.lights = render::sceneLights(*scene, pose);
    // The spec's default light follows the camera actually used.
    if (state.lights.empty()) state.lights.push_back(render::defaultLight(state.camera));
  }
  if (state.lights.size() > gpu::layout::kMaxLights) state.lights.resize(gpu::layout::kMaxLights);
  return state;
}

Shot resolveShot(const edit::StrokeLog& log, const scene::Scene& scene, double aspect,
                 std::optional<render::UpAxis> up) {
  Shot shot;
  shot.scene = &scene;
  shot.log = &log;
  shot.fps = log.fps;
  shot.aspect = aspect;
  shot.animation = resolveAnimation(log, scene);
  if (shot.animation >= 0) {
    const double duration = scene.animations[static_cast<std::size_t>(shot.animation)].duration;
    shot.frameCount = static_cast<int>(std::floor(duration * log.fps + 1e-9)) + 1;
  }
  shot.bounds0 = scene::sceneBounds(scene, shot.poseAt(0));
  shot.up = up ? *up : render::detectUpAxis(shot.bounds0);
  shot.lengthUnit = log.units == edit::Units::Diagonal ? shot.bounds0.diagonal() : 1.0;
  shot.shading.threshold = static_cast<float>(log.shading.threshold);
  shot.shading.specularThreshold = static_cast<float>(log.shading.specularThreshold);
  shot.shading.shininess = static_cast<float>(log.shading.shininess);
  shot.shading.continuous = log.shading.tone == edit::Tone::Continuous;

  const int lights = shot.lightCount();
  if (lights > static_cast<int>(gpu::layout::kMaxLights))
    shot.notes.push_back("the shot has " + std::to_string(lights) + " lights; only the first " +
                         std::to_string(gpu::layout::kMaxLights) + " are shaded");
  shot.lights = lights;
  for (std::size_t i = 0; i < log.strokes.size(); ++i) shot.checkLight(log.strokes[i], i);
  return shot;
}

}  // namespace locshade::session
