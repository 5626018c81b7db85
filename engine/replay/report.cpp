#include "replay/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>

#include "replay/version.h"

namespace locshade::replay {
namespace {

using nlohmann::json;

json strokeJson(const StrokeRecord& s) {
  return {{"index", s.index},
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
          {"residual", s.residual},
          {"condition", s.condition},
          // Region fidelity applies to the boundary brushes only.
          {"frac_C_ok", edit::isBoundary(s.brush) ? json(s.fracCOk) : json(nullptr)},
          {"region_error", edit::isBoundary(s.brush) ? json(s.regionError) : json(nullptr)},
          {"skipped", s.skipped},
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
}

json frameJson(const FrameRecord& f) {
  return {{"frame", f.frame},
          {"reused", f.reused},
          {"ms",
           {{"blend", f.blendMs},
            {"deform_gpu", f.gpu.deformMs},
            {"terms_gpu", f.gpu.termsMs},
            {"raster_gpu", f.gpu.rasterMs},
            {"readback_gpu", f.gpu.readbackMs},
            {"submit_wait", f.gpu.submitWaitMs},
            {"render", f.renderMs},
            {"write", f.writeMs}}},
          {"deform_dispatches", f.gpu.deformDispatches},
          {"passes_skipped", f.gpu.passesSkipped},
          {"uploaded_bytes", f.gpu.uploadedBytes}};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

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
  json report = {{"locshade_version", kVersion},
                 {"report_format", 1},
                 {"device",
                  {{"name", r.device.name},
                   {"driver", r.device.driverName},
                   {"driver_info", r.device.driverInfo},
                   {"type", r.device.type},
                   {"vulkan", r.device.apiVersion}}},
                 {"inputs",
                  {{"strokes", o.strokes.string()},
                   {"strokes_sha256", r.strokesSha256},
                   {"scene", o.scene.string()},
                   {"scene_sha256", r.sceneSha256}}},
                 {"settings",
                  {{"width", o.width},
                   {"height", o.height},
                   {"format", o.format == ImageFormat::Exr ? "exr" : "png"},
                   {"cpu_reference", o.editor.cpuReference}}},
                 {"frame_count", r.frameCount},
                 {"keyframes", r.keyframes},
                 {"notes", r.notes},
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
  return report.dump(2) + "\n";
}

}  // namespace locshade::replay
