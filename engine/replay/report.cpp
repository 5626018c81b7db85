#include "replay/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/finite_json.h"
#include "replay/export_face_map.h"
#include "replay/export_mtoon.h"
#include "replay/version.h"

namespace locshade::replay {
using nlohmann::json;

json strokeJson(const StrokeRecord& s) {
  json out = {
      {"index", s.index},
      {"frame", s.frame},
      {"brush", edit::describe(s.brush)},
      {"channel", edit::describe(s.channel)},
      {"light", s.light},
      {"instance", s.instance},
      {"c_vertices", s.cVertices},
      {"d_vertices", s.dVertices},
      {"constraint_points", s.constraintPoints},
      {"constraints", s.constraints},
      {"solver", s.solver},
      {"refine_passes", s.refinePasses},
      {"refinement", s.refinement},
      // null where not finite (no solve, or none that conditions):
      // the report holds finite numbers only (io/finite_json.h).
      {"residual", io::numberOrNull(s.residual)},
      {"condition", io::numberOrNull(s.condition)},
      // Region fidelity applies to the boundary brushes only; an
      // error over a C of no area is infinite: null, as documented.
      {"frac_C_ok", edit::isBoundary(s.brush) ? io::numberOrNull(s.fracCOk) : json(nullptr)},
      {"region_error", edit::isBoundary(s.brush) ? io::numberOrNull(s.regionError) : json(nullptr)},
      {"skipped", s.skipped},
      // The stroke's sample points in the painted state (a mesh
      // coarser than the brush leaves some as they were).
      {"samples_checked", s.samplesChecked},
      {"samples_wrong", s.samplesWrong},
      {"samples_coarse", s.samplesCoarse},
      {"sample_edge", s.samplesWrong ? json(s.sampleEdge) : json(nullptr)},
      {"reach_radius", s.samplesCoarse ? json(s.reachRadius) : json(nullptr)},
      {"warning", s.samplesWrong ? json(session::coarseStrokeWarning(s)) : json(nullptr)},
      {"pose_reused", !s.posed},
      {"bvh_reused", !s.bvhBuilt},
      {"undo_bytes", s.undoBytes},
      {"note", s.note},
      {"ms",
       {{"pose", s.poseMs},
        {"footprint", s.footprintMs},
        {"constraints", s.constraintsMs},
        {"solve", s.solveMs},
        {"evaluation", s.evalMs},
        {"smoothing", s.smoothMs},
        {"transfer", s.transferMs},
        {"total", s.totalMs}}}};
  out["key"] = edit::describe(s.key);
  if (s.key == edit::KeyKind::Light)
    out["light_direction"] = {s.lightDirection.x, s.lightDirection.y, s.lightDirection.z};
  if (s.key == edit::KeyKind::Expression) out["morph_target"] = s.morphTarget;
  return out;
}

namespace {

json frameJson(const FrameRecord& f) {
  json out = {{"frame", f.frame},
              {"reused", f.reused},
              // CPU walls (report "clocks"; no GPU timestamps: lavapipe writes
              // them when its rasterizer thread reaches them).
              {"ms",
               {{"blend", f.blendMs},
                {"deform", f.gpu.deformMs},
                {"raster", f.gpu.rasterMs},
                {"readback", f.gpu.readbackMs},
                {"renderer", f.gpu.submitWaitMs},
                {"render", f.renderMs},
                {"write", f.writeMs}}},
              {"deform_dispatches", f.gpu.deformDispatches},
              {"passes_skipped", f.gpu.passesSkipped},
              {"uploaded_bytes", f.gpu.uploadedBytes}};
  if (!f.sha256.empty()) out["sha256"] = f.sha256;  // chunks: what the assemble step checks
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// "1.3.230" from VK_MAKE_API_VERSION's packing.
std::string vulkanVersion(std::uint32_t packed) {
  return std::to_string(VK_API_VERSION_MAJOR(packed)) + "." +
         std::to_string(VK_API_VERSION_MINOR(packed)) + "." +
         std::to_string(VK_API_VERSION_PATCH(packed));
}

json paths(const std::vector<std::filesystem::path>& files) {
  json out = json::array();
  for (const auto& f : files) out.push_back(f.string());
  return out;
}

json vec3(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// One range of frames with the camera and lights they were rendered with.
json viewJson(const ViewRange& v, const ReplayResult& r) {
  const render::CameraState& c = v.camera;
  json camera = {{"source", r.cameraSource},
                 {"eye", vec3(c.eye)},
                 {"target", vec3(c.target)},
                 {"up", vec3(c.up)},
                 {"yfov_deg", c.yfov * 180.0 / M_PI}};
  if (r.cameraSource == "default") camera["up_axis"] = r.upAxis;
  json lights = json::array();
  for (const render::LightState& l : v.lights) {
    using Type = render::LightState::Type;
    json light = {{"source", r.lightSource},
                  {"type", l.type == Type::Point  ? "point"
                           : l.type == Type::Spot ? "spot"
                                                  : "directional"},
                  {"color", vec3(l.color)}};
    if (l.type != Type::Point) light["direction"] = vec3(l.direction);
    if (l.type != Type::Directional) light["position"] = vec3(l.position);
    lights.push_back(std::move(light));
  }
  return {{"frames", {v.first, v.last}}, {"camera", camera}, {"lights", lights}};
}

}  // namespace

std::string describeBackground(const glm::vec4& c) {
  if (c.a == 0.0f) return "transparent";
  const auto byte = [](float v) {
    return static_cast<unsigned>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  char text[16];
  if (c.a >= 1.0f)
    std::snprintf(text, sizeof text, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  else
    std::snprintf(text, sizeof text, "#%02x%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b),
                  byte(c.a));
  return text;
}

std::string describeFrames(const FrameSelection& f) {
  switch (f.kind) {
    case FrameSelection::Kind::All:
      return "all";
    case FrameSelection::Kind::Keys:
      return "keys";
    case FrameSelection::Kind::Range:
      break;
  }
  std::string text = std::to_string(f.first);
  if (f.last != f.first || f.step != 1) text += "-" + std::to_string(f.last);
  if (f.step != 1) text += ":" + std::to_string(f.step);
  return text;
}

json frameIdentity(const ReplayOptions& o, const ReplayResult& r) {
  return {{"strokes_sha256", r.strokesSha256},
          {"scene_sha256", r.sceneSha256},
          {"width", o.width},
          {"height", o.height},
          {"view", session::describeView(o.view)},
          {"format", o.format == ImageFormat::Exr ? "exr" : "png"},
          {"background", describeBackground(o.background)},
          {"up", r.upAxis},
          {"animation", o.animation ? json(*o.animation) : json(nullptr)},
          {"cpu_reference", o.editor.cpuReference},
          {"skip_noop_strokes", o.editor.skipNoopStrokes}};
}

std::string reportJson(const ReplayResult& r, const ReplayOptions& o) {
  json strokes = json::array();
  for (const auto& s : r.strokes) strokes.push_back(strokeJson(s));
  json frames = json::array();
  std::vector<double> renderMs, writeMs;
  for (const auto& f : r.frames) {
    frames.push_back(frameJson(f));
    renderMs.push_back(f.renderMs);
    writeMs.push_back(f.writeMs);
  }
  json views = json::array();
  for (const ViewRange& v : r.views) views.push_back(viewJson(v, r));
  json report = {{"locshade_version", kVersion},
                 // 1: the first; 2: settings, views, files, warnings, the
                 // Vulkan version as text; 3: frames[].ms renamed for what
                 // they measure (CPU walls) and "clocks" added; 4: "scene",
                 // strokes' sample checks, settings.animation.
                 {"report_format", 4},
                 {"device",
                  {{"name", r.device.name},
                   {"driver", r.device.driverName},
                   {"driver_info", r.device.driverInfo},
                   {"type", r.device.type},
                   {"vulkan", vulkanVersion(r.device.apiVersion)}}},
                 {"inputs",
                  {{"strokes", o.strokes.string()},
                   {"strokes_sha256", r.strokesSha256},
                   {"scene", o.scene.string()},
                   {"scene_sha256", r.sceneSha256}}},
                 {"settings",
                  {{"out", o.outDir.string()},
                   {"frames", describeFrames(o.frames)},
                   {"width", o.width},
                   {"height", o.height},
                   {"view", session::describeView(o.view)},
                   {"format", o.format == ImageFormat::Exr ? "exr" : "png"},
                   {"background", describeBackground(o.background)},
                   {"export", o.exportPath ? json(o.exportPath->string()) : json(nullptr)},
                   {"bake", o.mtoon     ? json("mtoon")
                            : o.faceMap ? json("face-map")
                                        : json(nullptr)},
                   {"bake_frame", o.mtoon     ? json(o.mtoon->frame)
                                  : o.faceMap ? json(o.faceMap->frame)
                                              : json(nullptr)},
                   {"up", o.up ? json(*o.up == render::UpAxis::Z ? "z" : "y") : json("auto")},
                   {"animation", o.animation ? json(*o.animation) : json(nullptr)},
                   {"strict", o.strict},
                   {"overwrite", o.overwrite},
                   {"chunk", o.chunk},
                   {"skip_noop_strokes", o.editor.skipNoopStrokes},
                   {"cpu_reference", o.editor.cpuReference}}},
                 {"identity", frameIdentity(o, r)},
                 {"frame_count", r.frameCount},
                 // What the scene holds and how the shot sees it (replay/info.h).
                 {"scene", json::parse(sceneInfoJson(r.scene).dump())},
                 {"keyframes", r.keyframes},
                 {"views", views},
                 {"mtoon", r.mtoon ? mtoonReportJson(*r.mtoon) : json(nullptr)},
                 {"face_map", r.faceMap ? faceMapReportJson(*r.faceMap) : json(nullptr)},
                 {"warnings", r.warnings},
                 {"notes", r.notes},
                 {"files", paths(r.outputs)},
                 {"other_frames_kept", paths(r.keptFrames)},
                 {"other_frames_removed", paths(r.removedFrames)},
                 {"strokes", strokes},
                 {"frames", frames},
                 {"totals",
                  {{"load_ms", r.loadMs},
                   {"strokes_ms", r.strokesMs},
                   {"frames_ms", r.framesMs},
                   {"total_ms", r.totalMs},
                   {"frames", r.frames.size()},
                   {"frames_reused", std::count_if(r.frames.begin(), r.frames.end(),
                                                   [](const FrameRecord& f) { return f.reused; })},
                   {"median_frame_render_ms", median(renderMs)},
                   {"median_frame_write_ms", median(writeMs)}}}};
  // Format 3: frames[].ms renamed for what they measure, all CPU walls.
  report["clocks"] = {
      {"every ms figure", "CPU wall time (std::chrono::steady_clock) around the step it names"},
      {"frames[].ms",
       "blend: choosing the two keyframes the frame mixes (no GPU work: the raster pass's vertex "
       "stage mixes them); deform: "
       "the deform.comp submit (0 when the "
       "vertex stage poses every instance); raster: the raster submit (vertex stage, "
       "rasterisation, copy to host memory); readback: copying the pixels out; renderer: the "
       "whole Renderer::render call; render: the frame (pose, blend, renderer); write: encoding "
       "and writing it, on a writer thread"}};
  io::requireFiniteJson(report, (o.outDir / "report.json").string());
  return report.dump(2) + "\n";
}

}  // namespace locshade::replay
