#include "replay/pick.h"

#include <nlohmann/json.hpp>

#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"
#include "scene/pose.h"
#include "session/memory.h"

namespace locshade::replay {
namespace {

using nlohmann::ordered_json;

ordered_json vec3(const glm::dvec3& v) {
  return ordered_json::array({v.x, v.y, v.z});
}

}  // namespace

std::string PickResult::sampleJson() const {
  return ordered_json{{"triangle", triangle}, {"barycentric", vec3(barycentric)}}.dump();
}

std::string PickResult::json() const {
  ordered_json out = {{"frame", frame},
                      {"frame_count", frameCount},
                      {"screen", ordered_json::array({uv.x, uv.y})},
                      {"camera",
                       {{"source", cameraSource},
                        {"eye", vec3(camera.eye)},
                        {"target", vec3(camera.target)},
                        {"up", vec3(camera.up)},
                        {"yfov_deg", camera.yfov * 180.0 / M_PI}}},
                      {"hit", hit}};
  if (hit) {
    out["target"] = target.empty() ? ordered_json(nullptr) : ordered_json(target);
    out["node"] = node;
    out["mesh"] = mesh;
    out["instance"] = instance;
    out["triangle"] = triangle;
    out["barycentric"] = vec3(barycentric);
    out["nearest_vertex"] = nearestVertex;
    out["position"] = vec3(position);
    ordered_json lightsJson = ordered_json::array();
    for (const PickedLight& l : lights)
      lightsJson.push_back({{"light", l.light},
                            {"l_dot_n", l.lDotN},
                            {"h_dot_n", l.hDotN},
                            {"diffuse_offset", l.diffuseOffset},
                            {"specular_offset", l.specularOffset},
                            {"lit", l.lDotN + l.diffuseOffset >= threshold},
                            {"highlight", l.lDotN + l.diffuseOffset >= threshold &&
                                              l.hDotN + l.specularOffset >= specularThreshold}});
    out["lights"] = std::move(lightsJson);
    out["sample"] = ordered_json::parse(sampleJson());
  }
  out["warnings"] = warnings;
  return out.dump(2) + "\n";
}

PickResult pick(const PickOptions& o) {
  if (!(o.uv.x >= 0.0 && o.uv.x <= 1.0 && o.uv.y >= 0.0 && o.uv.y <= 1.0))
    throw Error("--screen: u and v must be in [0, 1] (from the image's top-left corner), got " +
                std::to_string(o.uv.x) + "," + std::to_string(o.uv.y));
  if (o.frame < 0) throw Error("--frame: must be >= 0, got " + std::to_string(o.frame));
  const edit::StrokeLog log = o.strokes
                                  ? edit::loadStrokeLog(*o.strokes)
                                  : edit::parseStrokeLog(R"({"locshade":1,"strokes":[]})", "");
  const scene::Scene scene =
      session::loadScene(o.scene, session::kDefaultMaxMemory, {o.width, o.height});
  gpu::ContextOptions contextOptions;
  contextOptions.validation = o.validation;
  contextOptions.deviceName = o.device;
  gpu::Context context(contextOptions);
  session::SessionSettings settings;
  settings.render.width = o.width;
  settings.render.height = o.height;
  session::Session session(context, scene, log, settings);
  session.applyLog(log, o.strokes ? o.strokes->string() : "");
  const session::Shot& shot = session.shot();
  PickResult r;
  r.frame = o.frame;
  r.frameCount = shot.frameCount;
  r.uv = o.uv;
  r.threshold = log.shading.threshold;
  r.specularThreshold = log.shading.specularThreshold;
  r.camera = shot.frame(o.frame).state().camera;
  r.cameraSource = shot.cameraSource();
  if (o.frame >= r.frameCount && shot.animation >= 0)
    r.warnings.push_back("--frame: " + std::to_string(o.frame) +
                         " is past the animation's last frame " + std::to_string(r.frameCount - 1) +
                         ": its pose is held");
  const auto hit = session.pick(o.frame, o.uv);
  if (!hit) return r;
  r.hit = true;
  r.instance = hit->instance;
  r.triangle = hit->triangle;
  r.barycentric = hit->barycentric;
  r.position = hit->position;
  const scene::Instance& inst = scene.instances[r.instance];
  r.node = scene.nodes[static_cast<std::size_t>(inst.node)].name;
  r.mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)].name;
  r.target = session.targetName(r.instance);
  if (!session.selectable(r.instance))
    r.warnings.push_back(
        "the primitive hit has no node or mesh name that selects it, so a "
        "triangle sample cannot name its target; use a screen or world sample");
  const auto& indices = scene.primitive(inst).indices;
  int best = 0;
  for (int c = 1; c < 3; ++c)
    if (r.barycentric[c] > r.barycentric[best]) best = c;
  r.nearestVertex = indices[3 * r.triangle + static_cast<std::uint32_t>(best)];
  r.lights = session.shadingAt(o.frame, *hit);
  return r;
}

}  // namespace locshade::replay
