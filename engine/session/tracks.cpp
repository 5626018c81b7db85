#include "session/tracks.h"

#include <algorithm>
#include <numbers>

#include "error.h"
#include "shaders/layout.h"

namespace locshade::session {
namespace {

// Puts `key` into a track of keys ordered by frame, replacing the key at its frame.
template <typename Key>
void setKey(std::vector<Key>& keys, Key key) {
  auto at =
      std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return k.frame >= key.frame; });
  if (at != keys.end() && at->frame == key.frame)
    *at = key;
  else
    keys.insert(at, key);
}

[[noreturn]] void refuse(const std::string& path, const std::string& message) {
  throw Error(path + ": " + message);
}

}  // namespace

edit::StrokeLog withCamera(edit::StrokeLog header, const render::CameraState& camera) {
  edit::CameraSpec spec;
  spec.eye = camera.eye;
  spec.target = camera.target;
  spec.up = camera.up;
  spec.yfovDeg = camera.yfov * 180.0 / std::numbers::pi;
  header.camera = spec;
  return header;
}

edit::StrokeLog withLightKey(edit::StrokeLog header, const Shot& shot, int timelineFrames,
                             int light, int frame, glm::dvec3 direction,
                             const std::string& request) {
  const int shaded = std::min(shot.lights, static_cast<int>(gpu::layout::kMaxLights));
  if (light < 0 || light >= shaded)
    refuse(request + ".light",
           "must be in 0 .. " + std::to_string(shaded - 1) + ", got " + std::to_string(light));
  if (direction == glm::dvec3(0.0)) refuse(request + ".direction", "must be non-zero");
  if (!header.lights) header.lights = shotLights(shot, timelineFrames, request);
  if (static_cast<std::size_t>(light) >= header.lights->size())
    refuse(request + ".light", std::to_string(light) + " is out of range (the log has " +
                                   std::to_string(header.lights->size()) + " light(s))");
  edit::LightSpec& spec = (*header.lights)[static_cast<std::size_t>(light)];
  if (spec.type != edit::LightSpec::Type::Directional)
    refuse(request + ".light",
           std::to_string(light) + " is a point light; only a directional light has a direction");
  setKey(spec.keys, edit::LightKey{frame, direction});
  if (spec.keys.size() == 1) spec.value = direction;
  return header;
}

edit::StrokeLog withExpressionKey(edit::StrokeLog header, const edit::ExpressionRef& expression,
                                  int frame, double weight) {
  auto track =
      std::find_if(header.expressions.begin(), header.expressions.end(),
                   [&](const edit::ExpressionTrack& e) { return e.expression == expression; });
  if (track == header.expressions.end()) {
    header.expressions.push_back({expression, {}});
    track = std::prev(header.expressions.end());
  }
  setKey(track->keys, edit::WeightKey{frame, weight});
  return header;
}

std::vector<edit::LightSpec> shotLights(const Shot& shot, int timelineFrames,
                                        const std::string& request) {
  const PosedFrame first = shot.frame(0);
  const std::vector<render::LightState>& lights = first.state().lights;
  const auto cannot = [&](const std::string& why) {
    refuse(request, why +
                        ", which a stroke log's lights cannot describe; give the log its "
                        "own \"lights\" first");
  };
  if (shot.lights > static_cast<int>(lights.size()))
    cannot("the shot has " + std::to_string(shot.lights) + " lights, more than the " +
           std::to_string(lights.size()) + " shaded");
  // Copied as frame 0 shades them, so they must not move over the shot.
  for (int frame = 1; frame < timelineFrames; ++frame) {
    const PosedFrame other = shot.frame(frame);
    for (std::size_t l = 0; l < lights.size(); ++l) {
      const render::LightState &a = lights[l], &b = other.state().lights[l];
      if (a.direction != b.direction || a.position != b.position || a.color != b.color)
        cannot("the shot's light " + std::to_string(l) + " moves (it differs at frame " +
               std::to_string(frame) + " from frame 0)");
    }
  }
  std::vector<edit::LightSpec> specs;
  for (std::size_t l = 0; l < lights.size(); ++l) {
    const render::LightState& light = lights[l];
    edit::LightSpec spec;
    if (light.type == render::LightState::Type::Spot)
      cannot("the shot's light " + std::to_string(l) + " is a spot light (from the scene)");
    if (light.range > 0.0)
      cannot("the shot's light " + std::to_string(l) + " has a range (from the scene)");
    spec.type = light.type == render::LightState::Type::Point ? edit::LightSpec::Type::Point
                                                              : edit::LightSpec::Type::Directional;
    spec.value = spec.type == edit::LightSpec::Type::Point ? light.position : light.direction;
    spec.color = light.color;
    specs.push_back(spec);
  }
  return specs;
}

}  // namespace locshade::session
