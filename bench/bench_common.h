#pragma once
// Shared pieces of the stroke benchmark: a scene on the GPU with its welded
// topology, stroke resolution as the editor does it, the editor driven from
// an in-memory stroke log, medians, tables and CSV rows.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench_pipeline.h"
#include "edit/stroke_log.h"
#include "mesh/topology.h"
#include "render/renderer.h"
#include "replay/replay.h"
#include "scene/pose.h"
#include "scene/scene.h"
#include "session/shot.h"

namespace locshade::bench {

double median(std::vector<double> v);

// A scene uploaded once, with the same welded topology the editor builds.
struct SceneRig {
  scene::Scene scene;
  std::unique_ptr<render::Renderer> renderer;
  std::vector<mesh::Topology> topologies;  // per instance
  SceneRig(gpu::Context& context, scene::Scene s);
  std::size_t vertexCount() const;  // glTF vertices of every instance
};

// The fields a stroke of `stroke` at its frame reads, after running the
// renderer's compute passes at that frame. `offsets`: the keyframe offsets
// before the stroke ([vertex][columns]), or null for none yet.
struct PosedFields {
  scene::Pose pose;
  std::size_t instance = 0;
  StrokeFields fields;
};
PosedFields poseFields(SceneRig& rig, const session::Shot& shot, const edit::Stroke& stroke,
                       std::size_t instance, const float* offsets, std::size_t columns,
                       std::size_t column);

// Resolves a stroke's samples as Editor::resolveSamples does (vertex and
// triangle samples on the target or only instance, screen rays and world
// points snapped to the nearest surface) at the pose in `rig`'s renderer.
// Returns the instance and the geometry (radius and band in scene units).
struct Resolved {
  std::size_t instance = 0;
  StrokeGeometry geometry;
};
Resolved resolveStroke(SceneRig& rig, const session::Shot& shot, const edit::Stroke& stroke);

// One editor session over `log` (fresh Editor): strokes 0 .. timed−1 are
// applied untimed, then timed .. timed+extra; their records are returned.
// With keep, the keyframe offsets of the timed stroke's instance at its
// frame are read before and after.
struct EditorRun {
  session::StrokeRecord stroke;                // the timed stroke
  std::optional<session::StrokeRecord> extra;  // the stroke after it (smoothing), if any
  std::vector<float> before, after;            // [vertex][columns] with keep
  std::size_t columns = 1, column = 0;
};
EditorRun runEditor(gpu::Context& context, SceneRig& rig, const session::Shot& shot,
                    std::size_t timed, std::size_t extra, bool cpuReference, bool keep);

// A printed table row / CSV row of one measured variant.
struct Row {
  std::string section, caseName, variant, path;  // path: editor | pieces | loop
  std::size_t meshVertices = 0, dVertices = 0, cVertices = 0, extracted = 0, centres = 0,
              refinePasses = 0, reps = 0;
  PhaseMs ms;
  double poseMs = 0.0;
  double residual = -1.0, fracCOk = -1.0, regionError = -1.0, maxDeltaO = -1.0;
  std::string method;
};

class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path);
  void write(const Row& row);
  bool ok() const { return static_cast<bool>(out_); }

 private:
  std::ofstream out_;
};

// Repetition count for a measurement whose warm-up run took `warmupMs`:
// `reps`, fewer when reps runs would exceed `budgetMs`: at least 3 while 3
// runs take at most twice the budget, else 1; 0 (report the warm-up run
// itself) when one run takes more than twice the budget.
std::size_t repsFor(double warmupMs, std::size_t reps, double budgetMs);

}  // namespace locshade::bench
