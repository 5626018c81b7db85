#include "session/shot.h"

#include <algorithm>
#include <cmath>

#include "edit/spelling.h"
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

std::string clipNames(const scene::Scene& scene) {
  std::string names;
  for (std::size_t i = 0; i < scene.animations.size(); ++i)
    names +=
        (names.empty() ? "" : ", ") + std::to_string(i) + " \"" + scene.animations[i].name + "\"";
  return names.empty() ? "none" : names;
}

// The clip `option` names: a name first, else an index written in digits;
// -1 when neither.
int findClip(const scene::Scene& scene, const std::string& option) {
  for (std::size_t i = 0; i < scene.animations.size(); ++i)
    if (scene.animations[i].name == option) return static_cast<int>(i);
  if (option.empty() || option.size() > 9 ||
      option.find_first_not_of("0123456789") != std::string::npos)
    return -1;
  const int index = std::stoi(option);
  return static_cast<std::size_t>(index) < scene.animations.size() ? index : -1;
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

scene::Pose Shot::poseAt(int frame, const std::optional<edit::ExpressionRef>& solo) const {
  scene::Pose pose = scene::evaluatePose(*scene, animation, scene::frameTime(frame, fps));
  if (log->expressions.empty() && !solo) return pose;
  for (std::size_t n = 0; n < scene->nodes.size(); ++n) {
    const int m = scene->nodes[n].mesh;
    if (m < 0) continue;
    const scene::Mesh& mesh = scene->meshes[static_cast<std::size_t>(m)];
    std::vector<float>& weights = pose.weights[n];
    for (std::size_t t = 0; t < weights.size(); ++t) {
      if (solo) {
        weights[t] = names(mesh, t, *solo) ? 1.0f : 0.0f;
        continue;
      }
      for (const edit::ExpressionTrack& track : log->expressions)
        if (names(mesh, t, track.expression))
          weights[t] = static_cast<float>(edit::weightAt(track, frame));
    }
  }
  return pose;
}

bool Shot::names(const scene::Mesh& mesh, std::size_t target, const edit::ExpressionRef& ref) {
  if (const int* index = std::get_if<int>(&ref)) return static_cast<std::size_t>(*index) == target;
  return target < mesh.targetNames.size() && mesh.targetNames[target] == std::get<std::string>(ref);
}

int Shot::expressionTarget(std::size_t instance, const edit::ExpressionRef& ref) const {
  const scene::Mesh& mesh =
      scene->meshes[static_cast<std::size_t>(scene->instances[instance].mesh)];
  const std::size_t targets = scene->primitive(scene->instances[instance]).targets.size();
  for (std::size_t t = 0; t < targets; ++t)
    if (names(mesh, t, ref)) return static_cast<int>(t);
  return -1;
}

std::vector<edit::ExpressionRef> Shot::morphTargets() const {
  std::vector<edit::ExpressionRef> refs;
  for (const scene::Mesh& mesh : scene->meshes) {
    const std::size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    for (std::size_t t = 0; t < targets; ++t) {
      const edit::ExpressionRef ref = t < mesh.targetNames.size()
                                          ? edit::ExpressionRef(mesh.targetNames[t])
                                          : edit::ExpressionRef(static_cast<int>(t));
      if (std::find(refs.begin(), refs.end(), ref) == refs.end()) refs.push_back(ref);
    }
  }
  return refs;
}

std::string Shot::expressionNames() const {
  std::string text;
  for (const edit::ExpressionRef& ref : morphTargets())
    text +=
        (text.empty() ? "" : ", ") +
        (std::holds_alternative<int>(ref) ? "target " + edit::describe(ref) : edit::describe(ref));
  return text.empty() ? "none" : text;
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

PosedFrame Shot::frame(int frame, const std::optional<edit::ExpressionRef>& solo) const {
  return PosedFrame(*this, frame, solo);
}

PosedFrame::PosedFrame(const Shot& shot, int frame, const std::optional<edit::ExpressionRef>& solo)
    : frame_(frame),
      solo_(solo),
      pose_(std::make_unique<scene::Pose>(shot.poseAt(frame, solo))),
      state_(shot.frameState(frame, *pose_)) {}

edit::StrokeLog withAnimation(edit::StrokeLog log, const std::string& option,
                              const scene::Scene& scene, const std::string& source) {
  const int clip = findClip(scene, option);
  if (clip < 0) {
    std::vector<std::string_view> names;
    for (const scene::Animation& a : scene.animations) names.push_back(a.name);
    const std::string close = edit::closestWord(option, names);
    throw Error("--animation: the scene has no clip \"" + option + "\"" +
                (close.empty() ? "" : " (did you mean \"" + close + "\"?)") +
                "; its clips: " + clipNames(scene) + " (locshade-replay info SCENE lists them)");
  }
  if (!log.animation) {
    log.animation = scene.animations[static_cast<std::size_t>(clip)].name.empty()
                        ? edit::AnimationRef(clip)
                        : edit::AnimationRef(scene.animations[static_cast<std::size_t>(clip)].name);
    return log;
  }
  const int own = resolveAnimation(log, scene);
  if (own != clip)
    throw Error("--animation " + option + " (clip " + std::to_string(clip) +
                ") conflicts with the log's \"animation\" (clip " + std::to_string(own) + " \"" +
                scene.animations[static_cast<std::size_t>(own)].name + "\") in " + source +
                ": its strokes were painted on that clip; drop --animation, or change the log's "
                "\"animation\"");
  return log;
}

std::pair<int, std::string> playedClip(const edit::StrokeLog& log, const scene::Scene& scene) {
  if (log.animation) return {resolveAnimation(log, scene), "the log's \"animation\""};
  if (scene.animations.empty()) return {-1, "no clip (the scene has no animation)"};
  return {0, "the first of the scene's " + std::to_string(scene.animations.size()) + " clip(s)"};
}

int lastKeyFrame(const edit::StrokeLog& log) {
  int last = 0;
  if (log.lights)
    for (const edit::LightSpec& light : *log.lights)
      for (const edit::LightKey& key : light.keys) last = std::max(last, key.frame);
  if (log.camera)
    for (const edit::CameraKey& key : log.camera->keys) last = std::max(last, key.frame);
  for (const edit::ExpressionTrack& track : log.expressions)
    for (const edit::WeightKey& key : track.keys) last = std::max(last, key.frame);
  return last;
}

int Shot::lastMovingFrame() const {
  return std::max(frameCount - 1, lastKeyFrame(*log));
}

std::string Shot::cameraSource() const {
  return log->camera ? "log" : scene->cameras.empty() ? "default" : "scene";
}

std::string Shot::lightSource() const {
  return log->lights ? "log" : render::lightNodes(*scene).empty() ? "default" : "scene";
}

std::vector<std::pair<edit::ExpressionRef, double>> Shot::expressionWeights(int frame) const {
  std::vector<std::pair<edit::ExpressionRef, double>> weights;
  for (const edit::ExpressionTrack& track : log->expressions)
    weights.emplace_back(track.expression, edit::weightAt(track, frame));
  return weights;
}

render::FrameState Shot::frameState(int frame, const scene::Pose& pose) const {
  render::FrameState state;
  state.pose = &pose;
  state.bounds = bounds0;
  state.shading = shading;
  const render::ViewSetup setup = render::sceneViewSetup(*scene, pose, framing, up);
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
  } else {
    // A static scene's shot lasts to the last key the log animates (lights,
    // camera, expression weights): a turntable of a static head is a shot.
    // It cannot depend on the strokes: a live session's shot is resolved
    // before any is painted.
    shot.frameCount = lastKeyFrame(log) + 1;
  }
  const scene::Pose pose0 = shot.poseAt(0);
  shot.bounds0 = scene::sceneBounds(scene, pose0);
  const render::UpChoice choice = render::chooseUpAxis(scene, shot.bounds0);
  shot.up = up ? *up : choice.axis;
  shot.upReason = up ? std::string("--up ") + (*up == render::UpAxis::Z ? "z" : "y") + ", given"
                     : choice.reason;
  // Only the default camera needs it (a pass over every posed vertex).
  if (!log.camera && scene.cameras.empty())
    shot.framing = render::frameSubject(scene, pose0, shot.bounds0, aspect, shot.up);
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
  for (std::size_t i = 0; i < log.expressions.size(); ++i) {
    const edit::ExpressionRef& ref = log.expressions[i].expression;
    bool found = false;
    for (const scene::Mesh& mesh : scene.meshes) {
      const std::size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
      for (std::size_t t = 0; t < targets && !found; ++t) found = Shot::names(mesh, t, ref);
    }
    if (!found)
      throw Error("expressions[" + std::to_string(i) + "].expression: no mesh has morph target " +
                  edit::describe(ref) + " (the scene's morph targets: " + shot.expressionNames() +
                  ")");
  }
  return shot;
}

}  // namespace locshade::session
