#include "replay/info.h"

#include <algorithm>
#include <cmath>

#include "mesh/coarseness.h"
#include "mesh/topology.h"
#include "scene/load.h"
#include "scene/pose.h"
#include "scene/reference.h"
#include "session/resolver.h"

namespace locshade::replay {
namespace {

using nlohmann::ordered_json;

ordered_json vec3(const glm::dvec3& v) {
  return ordered_json::array({v.x, v.y, v.z});
}

ordered_json boundsJson(const scene::Bounds& b) {
  return {{"min", vec3(b.min)}, {"max", vec3(b.max)}, {"diagonal", b.diagonal()}};
}

std::string inQuotes(const std::string& name) {
  return "\"" + name + "\"";
}

TargetInfo describeTarget(const session::Shot& shot, const scene::Pose& pose, std::size_t i,
                          std::vector<double>& allEdges) {
  const scene::Scene& scene = *shot.scene;
  const scene::Instance& inst = scene.instances[i];
  const scene::Primitive& prim = scene.primitive(inst);
  const scene::Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
  TargetInfo t;
  t.instance = i;
  t.node = scene.nodes[static_cast<std::size_t>(inst.node)].name;
  t.mesh = mesh.name;
  t.primitive = inst.primitive;
  t.vertices = prim.vertexCount();
  t.triangles = prim.triangleCount();
  t.skinned = scene::isSkinnedInstance(scene, inst);
  t.normalsComputed = prim.normalsComputed;
  for (std::size_t m = 0; m < prim.targets.size(); ++m)
    t.morphTargets.push_back(m < mesh.targetNames.size() ? mesh.targetNames[m]
                                                         : "target " + std::to_string(m));
  const std::vector<glm::dvec3> p = scene::deformReference(scene, pose, inst).positions;
  const mesh::Topology topology = mesh::buildTopology(prim.positions, prim.indices);
  t.medianEdge = mesh::medianEdgeLength(topology, p);
  t.coverRadius = mesh::coverRadius(p, prim.indices);
  t.longestEdge = mesh::longestEdge(p, prim.indices);
  for (const glm::uvec2& e : topology.edges)
    allEdges.push_back(
        glm::length(p[topology.representative[e.x]] - p[topology.representative[e.y]]));
  return t;
}

std::string cameraReason(const session::Shot& shot) {
  const std::string source = shot.cameraSource();
  if (source == "log") return "the log's \"camera\"";
  if (source == "scene") return "the scene's camera 0 (its node, posed)";
  const bool z = shot.up == render::UpAxis::Z;
  return std::string("the default (no camera in the log or the scene), looking along ") +
         (z ? "+Y with +Z up" : "-Z with +Y up") + " (" + shot.upReason +
         "), framed on the frame-0 surface; --up " + (z ? "y" : "z") +
         " turns it, a \"camera\" in the log replaces it";
}

}  // namespace

SceneInfo describeScene(const session::Shot& shot) {
  const scene::Scene& scene = *shot.scene;
  SceneInfo info;
  info.scene = scene.source;
  const scene::Pose pose = shot.poseAt(0);
  std::vector<double> allEdges;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    info.targets.push_back(describeTarget(shot, pose, i, allEdges));
    info.targets.back().target = session::targetName(scene, i);
    info.coverRadius = std::max(info.coverRadius, info.targets.back().coverRadius);
    if (info.targets.back().normalsComputed)
      info.computed.push_back("normals of " +
                              (info.targets.back().target.empty()
                                   ? "instance " + std::to_string(i)
                                   : inQuotes(info.targets.back().target)) +
                              " (the file has none: area-weighted from the triangles)");
  }
  if (!allEdges.empty()) {
    const auto middle = allEdges.begin() + std::ptrdiff_t(allEdges.size() / 2);
    std::nth_element(allEdges.begin(), middle, allEdges.end());
    info.medianEdge = *middle;
  }
  info.fps = shot.fps;
  for (std::size_t a = 0; a < scene.animations.size(); ++a) {
    const double duration = scene.animations[a].duration;
    info.clips.push_back({static_cast<int>(a), scene.animations[a].name, duration,
                          static_cast<int>(std::floor(duration * shot.fps + 1e-9)) + 1});
  }
  std::tie(info.clip, info.clipReason) = session::playedClip(*shot.log, scene);
  info.frameCount = shot.frameCount;
  for (const edit::ExpressionRef& ref : shot.morphTargets())
    info.expressions.push_back(std::holds_alternative<int>(ref)
                                   ? "target " + std::to_string(std::get<int>(ref))
                                   : std::get<std::string>(ref));
  info.sceneLights = render::lightNodes(scene).size();
  info.sceneCameras = scene.cameras.size();
  info.lightSource = shot.lightSource();
  info.cameraSource = shot.cameraSource();
  info.cameraReason = cameraReason(shot);
  const render::FrameState state = shot.frameState(0, pose);
  info.camera = state.camera;
  info.lights = state.lights;
  info.upAxis = shot.up == render::UpAxis::Z ? "z" : "y";
  info.upReason = shot.upReason;
  info.bounds = shot.bounds0;
  if (info.cameraSource == "default") info.framing = shot.framing.box;
  info.diagonal = shot.bounds0.diagonal();
  info.units = edit::describe(shot.log->units);
  info.lengthUnit = shot.lengthUnit;
  return info;
}

SceneInfo inspect(const InfoOptions& o) {
  edit::StrokeLog log = o.strokes ? edit::loadStrokeLog(*o.strokes)
                                  : edit::parseStrokeLog(R"({"locshade":1,"strokes":[]})", "");
  const scene::Scene scene = scene::load(o.scene);
  if (o.animation)
    log = session::withAnimation(std::move(log), *o.animation, scene,
                                 o.strokes ? o.strokes->string() : "the log");
  const session::Shot shot =
      session::resolveShot(log, scene, double(o.width) / double(o.height), o.up);
  return describeScene(shot);
}

ordered_json sceneInfoJson(const SceneInfo& info) {
  // A length in scene units, and as a fraction of the diagonal ("units": "diagonal").
  const auto length = [&](double v) {
    return ordered_json{{"scene_units", v},
                        {"diagonal", info.diagonal > 0.0 ? v / info.diagonal : 0.0}};
  };
  ordered_json targets = ordered_json::array();
  for (const TargetInfo& t : info.targets)
    targets.push_back(
        {{"instance", t.instance},
         {"target", t.target.empty() ? ordered_json(nullptr) : ordered_json(t.target)},
         {"node", t.node},
         {"mesh", t.mesh},
         {"primitive", t.primitive},
         {"vertices", t.vertices},
         {"triangles", t.triangles},
         {"skinned", t.skinned},
         {"morph_targets", t.morphTargets},
         {"normals_computed", t.normalsComputed},
         {"median_edge", length(t.medianEdge)},
         {"cover_radius", length(t.coverRadius)},
         {"longest_edge", length(t.longestEdge)}});
  ordered_json clips = ordered_json::array();
  for (const ClipInfo& c : info.clips)
    clips.push_back({{"index", c.index},
                     {"name", c.name},
                     {"duration_s", c.duration},
                     {"frames", c.frames},
                     {"played", c.index == info.clip}});
  ordered_json lights = ordered_json::array();
  for (const render::LightState& l : info.lights) {
    using Type = render::LightState::Type;
    ordered_json light = {{"type", l.type == Type::Point  ? "point"
                                   : l.type == Type::Spot ? "spot"
                                                          : "directional"},
                          {"color", vec3(l.color)}};
    if (l.type != Type::Point) light["direction"] = vec3(l.direction);
    if (l.type != Type::Directional) light["position"] = vec3(l.position);
    lights.push_back(std::move(light));
  }
  const render::CameraState& c = info.camera;
  ordered_json out = {
      {"file", info.scene.filename().string()},
      {"targets", std::move(targets)},
      {"morph_targets", info.expressions},
      {"clips", std::move(clips)},
      {"clip", info.clip < 0 ? ordered_json(nullptr)
                             : ordered_json{{"index", info.clip},
                                            {"name", info.clips[std::size_t(info.clip)].name},
                                            {"why", info.clipReason}}},
      {"fps", info.fps},
      {"frame_count", info.frameCount},
      {"scene_lights", info.sceneLights},
      {"scene_cameras", info.sceneCameras},
      {"camera",
       {{"source", info.cameraSource},
        {"why", info.cameraReason},
        {"eye", vec3(c.eye)},
        {"target", vec3(c.target)},
        {"up", vec3(c.up)},
        {"yfov_deg", c.yfov * 180.0 / M_PI}}},
      {"lights", {{"source", info.lightSource}, {"frame_0", std::move(lights)}}},
      {"up_axis", {{"axis", info.upAxis}, {"why", info.upReason}}},
      {"bounds", boundsJson(info.bounds)},
      {"framing", info.framing ? boundsJson(*info.framing) : ordered_json(nullptr)},
      {"units", info.units},
      {"median_edge", length(info.medianEdge)},
      {"cover_radius", length(info.coverRadius)},
      {"computed", info.computed},
      // The toon shading needs no tangent frame; a file's TANGENT is not read.
      {"tangents", "not used"}};
  return out;
}

}  // namespace locshade::replay
