// writeStrokeLog: a StrokeLog back to version-1 JSON (stroke_log.h).
#include <nlohmann/json.hpp>

#include "edit/stroke_log.h"

namespace locshade::edit {
namespace {

// Fields in the spec's order, so a written log reads like a hand-written one.
using Json = nlohmann::ordered_json;

Json vec(const glm::dvec3& v) {
  return Json::array({v.x, v.y, v.z});
}

Json lightJson(const LightSpec& light) {
  const bool directional = light.type == LightSpec::Type::Directional;
  const char* valueName = directional ? "direction" : "position";
  Json out = {{"type", describe(light.type)}, {valueName, vec(light.value)}};
  out["color"] = vec(light.color);
  out["intensity"] = light.intensity;
  if (!light.keys.empty()) {
    Json keys = Json::array();
    for (const LightKey& key : light.keys)
      keys.push_back({{"frame", key.frame}, {valueName, vec(key.value)}});
    out["keys"] = std::move(keys);
  }
  return out;
}

Json cameraJson(const CameraSpec& camera) {
  Json out = {{"eye", vec(camera.eye)},
              {"target", vec(camera.target)},
              {"up", vec(camera.up)},
              {"yfov_deg", camera.yfovDeg}};
  if (!camera.keys.empty()) {
    Json keys = Json::array();
    for (const CameraKey& key : camera.keys) {
      Json k = {{"frame", key.frame}};
      if (key.eye) k["eye"] = vec(*key.eye);
      if (key.target) k["target"] = vec(*key.target);
      if (key.up) k["up"] = vec(*key.up);
      if (key.yfovDeg) k["yfov_deg"] = *key.yfovDeg;
      keys.push_back(std::move(k));
    }
    out["keys"] = std::move(keys);
  }
  return out;
}

Json sampleJson(const Sample& sample) {
  if (const auto* w = std::get_if<WorldPoint>(&sample)) return vec(w->position);
  if (const auto* v = std::get_if<VertexSample>(&sample)) return {{"vertex", v->vertex}};
  if (const auto* t = std::get_if<TriangleSample>(&sample))
    return {{"triangle", t->triangle}, {"barycentric", vec(t->barycentric)}};
  const auto& s = std::get<ScreenSample>(sample);
  return {{"screen", Json::array({s.uv.x, s.uv.y})}};
}

Json expressionJson(const ExpressionRef& expression) {
  if (const int* index = std::get_if<int>(&expression)) return *index;
  return std::get<std::string>(expression);
}

Json strokeJson(const Stroke& stroke) {
  Json out = {{"frame", stroke.frame},
              {"brush", describe(stroke.brush)},
              {"channel", describe(stroke.channel)},
              {"light", stroke.light}};
  if (stroke.target) out["target"] = *stroke.target;
  out["radius"] = stroke.radius;
  // The brush fields in kBrushFields order, those that apply to the brush.
  const Brush brush = stroke.brush;
  if (applies(BrushFieldId::Band, brush)) out["band"] = stroke.band;
  if (applies(BrushFieldId::Refine, brush) && stroke.refine) out["refine"] = *stroke.refine;
  if (applies(BrushFieldId::Magnitude, brush)) out["magnitude"] = stroke.magnitude.value_or(0.0);
  if (applies(BrushFieldId::Strength, brush)) out["strength"] = stroke.strength;
  if (applies(BrushFieldId::Iterations, brush)) out["iterations"] = stroke.iterations;
  if (stroke.key != KeyKind::Time) out["key"] = describe(stroke.key);
  if (stroke.expression) out["expression"] = expressionJson(*stroke.expression);
  Json samples = Json::array();
  for (const Sample& sample : stroke.samples) samples.push_back(sampleJson(sample));
  out["samples"] = std::move(samples);
  return out;
}

}  // namespace

std::string writeStrokeLog(const StrokeLog& log) {
  Json root = {{"locshade", 1}, {"fps", log.fps}};
  if (log.animation) {
    if (const int* index = std::get_if<int>(&*log.animation))
      root["animation"] = *index;
    else
      root["animation"] = std::get<std::string>(*log.animation);
  }
  root["units"] = describe(log.units);
  root["shading"] = {{"threshold", log.shading.threshold},
                     {"specular_threshold", log.shading.specularThreshold},
                     {"shininess", log.shading.shininess},
                     {"tone", describe(log.shading.tone)}};
  if (log.lights) {
    Json lights = Json::array();
    for (const LightSpec& light : *log.lights) lights.push_back(lightJson(light));
    root["lights"] = std::move(lights);
  }
  if (log.camera) root["camera"] = cameraJson(*log.camera);
  root["refine"] = log.refine;
  if (!log.expressions.empty()) {
    Json tracks = Json::array();
    for (const ExpressionTrack& track : log.expressions) {
      Json keys = Json::array();
      for (const WeightKey& key : track.keys)
        keys.push_back({{"frame", key.frame}, {"weight", key.weight}});
      tracks.push_back({{"expression", expressionJson(track.expression)}, {"keys", keys}});
    }
    root["expressions"] = std::move(tracks);
  }
  Json strokes = Json::array();
  for (const Stroke& stroke : log.strokes) strokes.push_back(strokeJson(stroke));
  root["strokes"] = std::move(strokes);
  return root.dump(2) + "\n";
}

}  // namespace locshade::edit
