#include "replay/pick.h"

#include <nlohmann/json.hpp>

#include <algorithm>

#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"
#include "scene/pose.h"

namespace locshade::replay {
namespace {

using nlohmann::ordered_json;

ordered_json vec3(const glm::dvec3& v) {
  return ordered_json::array({v.x, v.y, v.z});
}

}  // namespace

std::string PointPick::sampleJson() const {
  return ordered_json{{"triangle", triangle}, {"barycentric", vec3(barycentric)}}.dump();
}

std::string PickResult::samplesJson() const {
  std::string text = "[";
  for (std::size_t i = 0; i < strokePoints.size(); ++i)
    text += (i ? ",\n " : "") + points[strokePoints[i]].sampleJson();
  return text + "]";
}

namespace {

ordered_json pointJson(const PointPick& p, const PickResult& r) {
  ordered_json out = {{"screen", ordered_json::array({p.uv.x, p.uv.y})}, {"hit", p.hit}};
  if (!p.hit) return out;
  out["target"] = p.target.empty() ? ordered_json(nullptr) : ordered_json(p.target);
  out["node"] = p.node;
  out["mesh"] = p.mesh;
  out["instance"] = p.instance;
  out["triangle"] = p.triangle;
  out["barycentric"] = vec3(p.barycentric);
  out["nearest_vertex"] = p.nearestVertex;
  out["position"] = vec3(p.position);
  ordered_json lightsJson = ordered_json::array();
  for (const PickedLight& l : p.lights) {
    const bool lit = l.lDotN + l.diffuseOffset >= r.threshold;
    lightsJson.push_back({{"light", l.light},
                          {"l_dot_n", l.lDotN},
                          {"h_dot_n", l.hDotN},
                          {"diffuse_offset", l.diffuseOffset},
                          {"specular_offset", l.specularOffset},
                          {"lit", lit},
                          {"highlight", lit && l.hDotN + l.specularOffset >= r.specularThreshold}});
  }
  out["lights"] = std::move(lightsJson);
  out["sample"] = ordered_json::parse(p.sampleJson());
  return out;
}

}  // namespace

std::string PickResult::json() const {
  ordered_json out = {{"frame", frame},
                      {"frame_count", frameCount},
                      {"camera",
                       {{"source", cameraSource},
                        {"eye", vec3(camera.eye)},
                        {"target", vec3(camera.target)},
                        {"up", vec3(camera.up)},
                        {"yfov_deg", camera.yfov * 180.0 / M_PI}}}};
  // The first point's fields at the top level, as a pick of one point has them.
  const ordered_json first = pointJson(points.front(), *this);
  for (const auto& [key, value] : first.items()) out[key] = value;
  ordered_json all = ordered_json::array();
  for (const PointPick& p : points) all.push_back(pointJson(p, *this));
  out["points"] = std::move(all);
  out["stroke"] = {
      {"target", strokeTarget.empty() ? ordered_json(nullptr) : ordered_json(strokeTarget)},
      {"samples", ordered_json::parse(samplesJson())}};
  out["warnings"] = warnings;
  return out.dump(2) + "\n";
}

namespace {

PointPick pickPoint(session::Session& session, const scene::Scene& scene, int frame, glm::dvec2 uv,
                    std::vector<std::string>& warnings) {
  if (!(uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 && uv.y <= 1.0))
    throw Error("--screen: u and v must be in [0, 1] (from the image's top-left corner), got " +
                std::to_string(uv.x) + "," + std::to_string(uv.y));
  PointPick p;
  p.uv = uv;
  const auto hit = session.pick(frame, uv);
  if (!hit) return p;
  p.hit = true;
  p.instance = hit->instance;
  p.triangle = hit->triangle;
  p.barycentric = hit->barycentric;
  p.position = hit->position;
  const scene::Instance& inst = scene.instances[p.instance];
  p.node = scene.nodes[static_cast<std::size_t>(inst.node)].name;
  p.mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)].name;
  p.target = session.targetName(p.instance);
  const std::string unnamed =
      "the primitive hit has no node or mesh name that selects it, so a triangle sample cannot "
      "name its target; use a screen or world sample";
  if (!session.selectable(p.instance) &&
      std::find(warnings.begin(), warnings.end(), unnamed) == warnings.end())
    warnings.push_back(unnamed);
  const auto& indices = scene.primitive(inst).indices;
  int best = 0;
  for (int c = 1; c < 3; ++c)
    if (p.barycentric[c] > p.barycentric[best]) best = c;
  p.nearestVertex = indices[3 * p.triangle + static_cast<std::uint32_t>(best)];
  p.lights = session.shadingAt(frame, *hit);
  return p;
}

// The points on the first hit's primitive, as one stroke's samples.
void chooseStroke(PickResult& r) {
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const PointPick& p = r.points[i];
    if (!p.hit) continue;
    if (r.strokePoints.empty()) r.strokeTarget = p.target;
    if (r.strokePoints.empty() || p.instance == r.points[r.strokePoints[0]].instance) {
      r.strokePoints.push_back(i);
      continue;
    }
    r.warnings.push_back("--screen point " + std::to_string(i + 1) + " lands on " +
                         (p.target.empty() ? "another primitive" : "\"" + p.target + "\"") +
                         ", not on the first point's primitive: left out of the stroke's "
                         "samples (a stroke paints one primitive)");
  }
  if (r.points.size() > 1)
    for (std::size_t i = 0; i < r.points.size(); ++i)
      if (!r.points[i].hit)
        r.warnings.push_back("--screen point " + std::to_string(i + 1) +
                             " hits no surface: left out of the stroke's samples");
}

}  // namespace

PickResult pick(const PickOptions& o) {
  if (o.uvs.empty()) throw Error("--screen: at least one point is required");
  if (o.frame < 0) throw Error("--frame: must be >= 0, got " + std::to_string(o.frame));
  edit::StrokeLog log = o.strokes ? edit::loadStrokeLog(*o.strokes)
                                  : edit::parseStrokeLog(R"({"locshade":1,"strokes":[]})", "");
  const scene::Scene scene = scene::load(o.scene);
  if (o.animation)
    log = session::withAnimation(std::move(log), *o.animation, scene,
                                 o.strokes ? o.strokes->string() : "the log");
  gpu::ContextOptions contextOptions;
  contextOptions.validation = o.validation;
  contextOptions.deviceName = o.device;
  gpu::Context context(contextOptions);
  session::SessionSettings settings;
  settings.render.width = o.width;
  settings.render.height = o.height;
  settings.up = o.up;
  session::Session session(context, scene, log, settings);
  session.applyLog(log, o.strokes ? o.strokes->string() : "");
  const session::Shot& shot = session.shot();
  PickResult r;
  r.frame = o.frame;
  r.frameCount = shot.frameCount;
  r.threshold = log.shading.threshold;
  r.specularThreshold = log.shading.specularThreshold;
  r.camera = shot.frame(o.frame).state().camera;
  r.cameraSource = shot.cameraSource();
  if (o.frame >= r.frameCount && shot.animation >= 0)
    r.warnings.push_back("--frame: " + std::to_string(o.frame) +
                         " is past the animation's last frame " + std::to_string(r.frameCount - 1) +
                         ": its pose is held");
  for (const glm::dvec2& uv : o.uvs)
    r.points.push_back(pickPoint(session, scene, o.frame, uv, r.warnings));
  chooseStroke(r);
  return r;
}

}  // namespace locshade::replay
