#pragma once
// What the stroke benchmark's sections share: a scene on the GPU, medians and
// repetition counts, and the printed table row / CSV row of one measurement.
#include <cstddef>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "gpu/context.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace locshade::bench {

// Repetition count for a measurement whose warm-up run took `warmupMs`:
// `reps`, fewer when reps runs would exceed `budgetMs`: at least 3 while 3
// runs take at most twice the budget, else 1; 0 (report the warm-up run
// itself) when one run takes more than twice the budget.
std::size_t repsFor(double warmupMs, std::size_t reps, double budgetMs);

// max |a_i − b_i|; -1 when the sizes differ (nothing to compare).
double maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b);

// A scene uploaded once, with a renderer whose compute passes the editors
// made on it drive (the benchmark never rasterises: the target is tiny).
struct SceneRig {
  scene::Scene scene;
  std::unique_ptr<render::Renderer> renderer;
  SceneRig(gpu::Context& context, scene::Scene s);
  std::size_t vertexCount() const;  // glTF vertices of every instance
};

// Milliseconds per phase, as session::StrokeRecord splits a stroke.
struct PhaseMs {
  double bvh = 0.0;  // the part of pose spent on the frame's BVH
  double pose = 0.0, footprint = 0.0, constraints = 0.0, solve = 0.0, evaluation = 0.0,
         smoothing = 0.0, transfer = 0.0, total = 0.0;
  double cpu = 0.0;  // process CPU time of the trial, all threads
};

// A printed table row / CSV row of one measured variant. Sizes and fidelity
// are the editor's StrokeRecord of the measured stroke; -1: not measured.
struct Row {
  std::string section, caseName, variant, path;  // path: editor | loop | gpu
  std::size_t meshVertices = 0, dVertices = 0, cVertices = 0;
  std::size_t extracted = 0;  // constraint points extracted (before thinning and refinement)
  std::size_t solved = 0;     // constraint points of the last solve
  std::size_t centres = 0, refinePasses = 0, reps = 0;
  PhaseMs ms;  // medians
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

}  // namespace locshade::bench
