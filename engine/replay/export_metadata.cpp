#include "replay/export_metadata.h"

#include <sstream>
#include <string>
#include <vector>

#include "edit/light_keys.h"
#include "render/view.h"
#include "replay/gltf_source.h"
#include "replay/version.h"
#include "scene/pose.h"

namespace locshade::replay {
namespace {

using nlohmann::json;

json vec3(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// Per-frame values (frame 0 .. n-1) as keys {"frame": f, ...value}: a frame
// is kept where its value differs from a neighbour's, so runs of equal values
// keep only their first and last frame and linear interpolation between the
// keys gives every frame's value exactly.
json runKeys(const std::vector<json>& values) {
  json keys = json::array();
  for (std::size_t f = 0; f < values.size(); ++f) {
    const bool edge = f == 0 || f + 1 == values.size();
    if (!edge && values[f] == values[f - 1] && values[f] == values[f + 1]) continue;
    json key = {{"frame", f}};
    key.update(values[f]);
    keys.push_back(std::move(key));
  }
  return keys;
}

// The frames' states, resolved as the replay resolves them.
std::vector<render::FrameState> frameStates(const session::Shot& shot) {
  std::vector<render::FrameState> states;
  for (int frame = 0; frame < shot.frameCount; ++frame) {
    const scene::Pose pose = shot.poseAt(frame);
    states.push_back(shot.frameState(frame, pose));
    states.back().pose = nullptr;  // the pose dies here
  }
  return states;
}

json cameraJson(const session::Shot& shot, const std::vector<render::FrameState>& states) {
  const bool sceneCamera =
      !shot.scene->cameras.empty() && render::sceneCamera(*shot.scene, shot.poseAt(0)).has_value();
  const char* source = shot.log->camera ? "log" : sceneCamera ? "scene" : "default";
  std::vector<json> values;
  for (const render::FrameState& state : states) {
    const render::CameraState& c = state.camera;
    const render::ClipPlanes planes = render::clipPlanes(c, shot.bounds0);
    values.push_back({{"eye", vec3(c.eye)},
                      {"target", vec3(c.target)},
                      {"up", vec3(c.up)},
                      {"yfov", c.yfov},
                      {"znear", planes.znear},
                      {"zfar", planes.zfar}});
  }
  return {{"source", source}, {"aspect", shot.aspect}, {"keys", runKeys(values)}};
}

const char* typeName(render::LightState::Type type) {
  using Type = render::LightState::Type;
  return type == Type::Point ? "point" : type == Type::Spot ? "spot" : "directional";
}

json lightsJson(const session::Shot& shot, const std::vector<render::FrameState>& states) {
  const std::vector<int> nodes = render::lightNodes(*shot.scene);
  const char* source = shot.log->lights ? "log" : nodes.empty() ? "default" : "scene";
  json lights = json::array();
  const std::size_t count = states.empty() ? 0 : states.front().lights.size();
  for (std::size_t l = 0; l < count; ++l) {
    using Type = render::LightState::Type;
    const render::LightState& first = states.front().lights[l];
    json entry = {{"source", source}, {"type", typeName(first.type)}};
    if (std::string(source) == "scene" && l < nodes.size()) entry["node"] = nodes[l];
    if (first.type == Type::Spot) {
      entry["cos_outer"] = first.cosOuter;
      entry["cos_inner"] = first.cosInner;
    }
    std::vector<json> values;
    for (const render::FrameState& state : states) {
      const render::LightState& light = state.lights[l];
      json value = {{"color", vec3(light.color)}};
      if (light.type != Type::Point) value["direction"] = vec3(light.direction);
      if (light.type != Type::Directional) value["position"] = vec3(light.position);
      values.push_back(std::move(value));
    }
    entry["keys"] = runKeys(values);
    lights.push_back(std::move(entry));
  }
  return lights;
}

json shadingJson(const session::Shot& shot) {
  const edit::Shading& s = shot.log->shading;
  const render::ShadingParams& p = shot.shading;
  return {{"threshold", s.threshold},
          {"specular_threshold", s.specularThreshold},
          {"shininess", s.shininess},
          {"tone", edit::describe(s.tone)},
          {"shade_level", p.shadeLevel},
          {"highlight_color", vec3(glm::dvec3(p.specularColor))},
          {"terms",
           "per vertex, world space: L.N and H.N, H = normalize(L + V), V towards the eye; "
           "spot lights times smoothstep(cos_outer, cos_inner, cos); term + offset "
           "interpolated across the triangle"},
          {"base_color",
           "per vertex: baseColorFactor times baseColorTexture (sRGB decoded, bilinear at "
           "texel centres unless magFilter is NEAREST, wrap modes honoured, no mipmaps) at "
           "the vertex's texture coordinates; interpolated across the triangle"},
          {"background", {0.0, 0.0, 0.0, 0.0}},
          {"output", "clamped to [0, 1], sRGB-encoded, 8 bits per channel"}};
}

// owner.extras as an object: created when absent; any other value (glTF
// allows one) is kept under "original".
json& extrasOf(json& owner) {
  if (!owner.contains("extras")) owner["extras"] = json::object();
  json& extras = owner["extras"];
  if (!extras.is_object()) extras = json{{"original", extras}};
  return extras;
}

}  // namespace

int defaultSceneIndex(const json& gltf) {
  const auto scenes = gltf.find("scenes");
  if (scenes == gltf.end() || !scenes->is_array() || scenes->empty()) return -1;
  const auto chosen = gltf.find("scene");
  return chosen != gltf.end() && chosen->is_number_integer() ? chosen->get<int>() : 0;
}

json exportMetadata(const session::Shot& shot, const session::OffsetStore& store,
                    int defaultScene) {
  json keyframes = json::array();
  for (const int frame : store.keyframes()) {
    keyframes.push_back({{"frame", frame}, {"time", double(frame) / shot.fps}});
  }
  json columns = json::array();
  for (const edit::ColumnKey& column : store.columns().keys()) {
    columns.push_back({{"light", column.light}, {"channel", edit::describe(column.channel)}});
  }
  const std::vector<render::FrameState> states = frameStates(shot);
  json out = {
      {"version", 1},
      {"attribute_prefix", detail::kOffsetPrefix},
      {"attribute_index", "keyframe * columns.length + column"},
      {"fps", shot.fps},
      {"animation", shot.animation >= 0 ? json(shot.animation) : json(nullptr)},
      {"scene", defaultScene >= 0 ? json(defaultScene) : json(nullptr)},
      {"frame_count", shot.frameCount},
      {"keyframes", std::move(keyframes)},
      {"interpolation", "linear between keyframes, held before the first and after the last"},
      {"columns", std::move(columns)},
      {"camera", cameraJson(shot, states)},
      {"lights", lightsJson(shot, states)},
      {"keys",
       "camera and lights as shaded at each frame 0 .. frame_count-1; a run of equal values "
       "keeps its first and last frame; linear between keys, held outside"},
      {"shading", shadingJson(shot)}};
  if (store.layered()) {
    // Keys beyond time; absent when the log has none, so an export of a
    // time-keyed log reads as one without these fields.
    out["attribute_index"] =
        "key * columns.length + column; keys: the keyframes, then light_keys, then the "
        "primitive's expression deltas (its extras.locshade_deltas)";
    json lightKeys = json::array();
    for (std::size_t k = 0; k < store.lightKeys().size(); ++k) {
      const session::KeyRef& key = store.lightKeys()[k];
      lightKeys.push_back({{"light", key.light},
                           {"direction", vec3(key.direction)},
                           {"frame", key.frame},
                           {"key", store.keyframes().size() + k}});
    }
    out["light_keys"] = std::move(lightKeys);
    // The exponent as a number for readers, and in the formula for people;
    // both from the one constant the compose pass blends with.
    std::ostringstream p;
    p << edit::kLightKeyPower;
    out["light_key_blend"] =
        "per light, over its light keys: w_k = |d - k|^-" + p.str() + " / sum_j |d - k_j|^-" +
        p.str() +
        ", d the light's direction at the frame (the lights' keys above), k the keys' unit "
        "directions; w = 1 exactly for a key d equals; the weight applies to the columns of the "
        "key's light";
    out["light_key_power"] = edit::kLightKeyPower;
    out["expression_deltas"] =
        "per primitive, extras.locshade_deltas [{target, key}]: the offset gains weight(target) "
        "x that key's offsets, weight(target) the node's morph weight at the frame";
    out["layers"] = "offset = keyframe blend + light key blend + expression deltas";
  }
  if (!shot.log->expressions.empty()) {
    // The log's morph weight tracks override the animation's weights of the
    // targets they name (by the mesh's extras.targetNames, or index).
    json tracks = json::array();
    for (const edit::ExpressionTrack& track : shot.log->expressions) {
      json keys = json::array();
      for (const edit::WeightKey& key : track.keys)
        keys.push_back({{"frame", key.frame}, {"weight", key.weight}});
      const int* index = std::get_if<int>(&track.expression);
      tracks.push_back(
          {{"expression", index ? json(*index) : json(std::get<std::string>(track.expression))},
           {"keys", std::move(keys)}});
    }
    out["expressions"] = std::move(tracks);
    out["expressions_rule"] =
        "each track sets the morph weight of every target it names, on every mesh (by "
        "extras.targetNames, or index), over the animation's: linear between keys, held outside";
  }
  return out;
}

void attachMetadata(json& gltf, const json& locshade) {
  extrasOf(gltf)["locshade"] = locshade;
  if (auto scenes = gltf.find("scenes"); scenes != gltf.end() && scenes->is_array()) {
    for (json& scene : *scenes) {
      if (scene.is_object()) extrasOf(scene)["locshade"] = locshade;
    }
  }
  json& asset = gltf["asset"];
  const std::string ours = std::string("locshade-replay ") + kVersion;
  if (const auto generator = asset.find("generator"); generator != asset.end()) {
    // A re-export of an export: the generator is an earlier locshade's.
    const bool earlier =
        generator->is_string() && generator->get<std::string>().starts_with("locshade-replay");
    json& extras = extrasOf(asset);
    if (!earlier && !extras.contains("source_generator")) extras["source_generator"] = *generator;
  }
  asset["generator"] = ours;
}

}  // namespace locshade::replay
