#include "replay/pick.h"

#include <nlohmann/json.hpp>

#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"
#include "scene/pose.h"
#include "session/session.h"
#include "shaders/layout.h"

namespace locshade::replay {
namespace {

using nlohmann::ordered_json;

ordered_json vec3(const glm::dvec3& v) {
  return ordered_json::array({v.x, v.y, v.z});
}

void fillShading(session::Session& session, PickResult& r) {
  session::SurfaceResolver& resolver = session.editor().resolver();
  const auto& indices = session.scene().primitive(session.scene().instances[r.instance]).indices;
  const std::uint32_t corner[3] = {indices[3 * r.triangle], indices[3 * r.triangle + 1],
                                   indices[3 * r.triangle + 2]};
  const auto interpolate = [&](const edit::FloatField& f) {
    double v = 0.0;
    for (int c = 0; c < 3; ++c) v += r.barycentric[c] * f.at(corner[c]);
    return v;
  };
  const std::vector<render::OffsetBinding> offsets = session.editor().offsetsAt(r.frame);
  const render::OffsetBinding* binding =
      r.instance < offsets.size() && offsets[r.instance].buffer ? &offsets[r.instance] : nullptr;
  const auto interpolateSlot = [&](std::uint32_t slot) {
    double v = 0.0;
    for (int c = 0; c < 3; ++c) v += r.barycentric[c] * binding->slotValue(corner[c], slot);
    return v;
  };
  resolver.pose(r.frame);
  for (int l = 0; l < session.shot().lights && l < int(gpu::layout::kMaxLights); ++l) {
    PickedLight light;
    light.light = l;
    light.lDotN = interpolate(resolver.term(r.instance, {l, edit::Channel::Diffuse}));
    light.hDotN = interpolate(resolver.term(r.instance, {l, edit::Channel::Specular}));
    if (binding) {
      light.diffuseOffset = interpolateSlot(static_cast<std::uint32_t>(2 * l));
      light.specularOffset = interpolateSlot(static_cast<std::uint32_t>(2 * l + 1));
    }
    r.lights.push_back(light);
  }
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
  const scene::Scene scene = scene::load(o.scene);
  gpu::ContextOptions contextOptions;
  contextOptions.validation = o.validation;
  contextOptions.deviceName = o.device;
  gpu::Context context(contextOptions);
  session::SessionSettings settings;
  settings.render.width = o.width;
  settings.render.height = o.height;
  session::Session session(context, scene, log, settings);
  const std::string logName = o.strokes ? o.strokes->string() : "";
  for (std::size_t i = 0; i < log.strokes.size(); ++i) {
    try {
      session.apply(log.strokes[i]);
    } catch (const Error& e) {
      throw Error(logName + ": " + e.what(), e.kind());
    }
  }
  PickResult r;
  r.frame = o.frame;
  r.frameCount = session.shot().frameCount;
  r.uv = o.uv;
  r.threshold = log.shading.threshold;
  r.specularThreshold = log.shading.specularThreshold;
  const scene::Pose pose = session.shot().poseAt(o.frame);
  r.camera = session.shot().frameState(o.frame, pose).camera;
  r.cameraSource = log.camera ? "log" : scene.cameras.empty() ? "default" : "scene";
  if (o.frame >= r.frameCount && session.shot().animation >= 0)
    r.warnings.push_back("--frame: " + std::to_string(o.frame) +
                         " is past the animation's last frame " + std::to_string(r.frameCount - 1) +
                         ": its pose is held");
  const auto hit = session.editor().resolver().pick(o.frame, o.uv);
  if (!hit) return r;
  r.hit = true;
  r.instance = hit->instance;
  r.triangle = hit->triangle;
  r.barycentric = hit->barycentric;
  r.position = hit->position;
  const scene::Instance& inst = scene.instances[r.instance];
  r.node = scene.nodes[static_cast<std::size_t>(inst.node)].name;
  r.mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)].name;
  r.target = session.editor().resolver().targetName(r.instance);
  if (r.target.empty() && scene.instances.size() > 1)
    r.warnings.push_back(
        "the primitive hit has no node or mesh name that selects it, so a "
        "triangle sample cannot name its target; use a screen or world sample");
  const auto& indices = scene.primitive(inst).indices;
  int best = 0;
  for (int c = 1; c < 3; ++c)
    if (r.barycentric[c] > r.barycentric[best]) best = c;
  r.nearestVertex = indices[3 * r.triangle + static_cast<std::uint32_t>(best)];
  fillShading(session, r);
  return r;
}

}  // namespace locshade::replay
