#include "bench_editor.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace locshade::bench {
namespace {

// Per-phase samples of trials, reduced to a row of medians.
struct Samples {
  std::vector<double> bvh, pose, foot, constr, solve, eval, smooth, xfer, total, cpu;
  session::StrokeRecord last;

  void add(const StrokeTrials::Trial& t) {
    const session::StrokeRecord& r = t.stroke;
    bvh.push_back(r.bvhMs);
    pose.push_back(r.poseMs);
    foot.push_back(r.footprintMs);
    constr.push_back(r.constraintsMs);
    solve.push_back(r.solveMs);
    eval.push_back(r.evalMs);
    smooth.push_back(r.smoothMs + (t.extra ? t.extra->footprintMs + t.extra->smoothMs : 0.0));
    xfer.push_back(r.transferMs);
    total.push_back(t.totalMs());
    cpu.push_back(t.cpuMs);
    last = r;
  }

  Row row(const StrokeCase& c, std::size_t reps) const {
    Row r;
    r.section = c.section;
    r.caseName = c.caseName;
    r.variant = c.variant;
    r.path = "editor";
    r.meshVertices = c.rig->vertexCount();
    r.dVertices = last.dVertices;
    r.cVertices = last.cVertices;
    r.extracted = last.constraintsExtracted;
    r.solved = last.constraintPoints;
    r.centres = last.constraints;
    r.refinePasses = last.refinePasses;
    r.reps = reps;
    r.ms = {median(bvh),  median(pose),   median(foot), median(constr), median(solve),
            median(eval), median(smooth), median(xfer), median(total),  median(cpu)};
    r.residual = last.residual;
    r.fracCOk = last.fracCOk;
    r.regionError = last.regionError;
    r.method = last.solver;
    return r;
  }
};

std::unique_ptr<StrokeTrials> trialsFor(gpu::Context& context, const StrokeCase& c) {
  return std::make_unique<StrokeTrials>(context, *c.rig, c.log, c.timed, c.extra, c.settings);
}

}  // namespace

StrokeTrials::StrokeTrials(gpu::Context& context, SceneRig& rig, edit::StrokeLog log,
                           std::size_t timed, std::size_t extra,
                           const session::EditorSettings& settings)
    : log_(std::move(log)),
      shot_(session::resolveShot(log_, rig.scene, rig.renderer->aspect())),
      editor_(std::make_unique<session::Editor>(context, *rig.renderer, shot_, settings)),
      timed_(timed),
      extra_(extra) {
  assert(timed_ <= log_.strokes.size());
  for (std::size_t j = 0; j < timed_; ++j) editor_->apply(log_.strokes[j], j);
}

StrokeTrials::Trial StrokeTrials::run(bool keepOffsets) {
  assert(timed_ + extra_ < log_.strokes.size());
  return run(std::span<const edit::Stroke>(log_.strokes).subspan(timed_, extra_ + 1), keepOffsets);
}

StrokeTrials::Trial StrokeTrials::run(std::span<const edit::Stroke> strokes, bool keepOffsets) {
  assert(!strokes.empty());
  std::vector<session::StrokeChange> changes(strokes.size());
  std::size_t applied = 0;
  const auto undoAll = [&] {
    while (applied > 0) editor_->undo(changes[--applied]);
  };
  Trial trial;
  const double cpu0 = cpuMs();
  try {
    for (; applied < strokes.size(); ++applied) {
      const session::StrokeRecord rec =
          editor_->apply(strokes[applied], timed_ + applied, &changes[applied]);
      if (applied == 0) trial.stroke = rec;
      if (applied == 1) trial.extra = rec;
    }
  } catch (...) {
    undoAll();
    throw;
  }
  trial.cpuMs = cpuMs() - cpu0;
  if (keepOffsets) {
    const auto instance = static_cast<std::size_t>(trial.stroke.instance);
    const std::size_t k = *editor_->offsets().timeline().find(trial.stroke.frame);
    trial.offsets = editor_->offsets().keyframeOffsets(instance, k);
  }
  undoAll();
  return trial;
}

Measured measure(gpu::Context& context, const StrokeCase& c, std::size_t reps, double budgetMs,
                 bool keepOffsets) {
  const std::unique_ptr<StrokeTrials> trials = trialsFor(context, c);
  StrokeTrials::Trial warm = trials->run(keepOffsets);
  const std::size_t n = repsFor(warm.totalMs(), reps, budgetMs);
  Samples samples;
  if (n == 0) samples.add(warm);  // the warm-up run is the one sample
  for (std::size_t r = 0; r < n; ++r) samples.add(trials->run());
  return {samples.row(c, n), warm.stroke, std::move(warm.offsets)};
}

std::vector<Row> measureInterleaved(gpu::Context& context, const std::vector<StrokeCase>& cases,
                                    std::size_t reps, double budgetMs) {
  std::vector<std::unique_ptr<StrokeTrials>> trials;
  double warm = 0.0;
  for (const StrokeCase& c : cases) {
    assert(std::count_if(cases.begin(), cases.end(),
                         [&](const StrokeCase& o) { return o.rig == c.rig; }) == 1);
    trials.push_back(trialsFor(context, c));
    warm = std::max(warm, trials.back()->run().totalMs());
  }
  const std::size_t n = std::max<std::size_t>(1, repsFor(warm, reps, budgetMs));
  std::vector<Samples> samples(cases.size());
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t i = 0; i < cases.size(); ++i) samples[i].add(trials[i]->run());
  std::vector<Row> rows;
  for (std::size_t i = 0; i < cases.size(); ++i) rows.push_back(samples[i].row(cases[i], n));
  return rows;
}

std::vector<float> offsetsAfter(gpu::Context& context, const StrokeCase& c) {
  return trialsFor(context, c)->run(true).offsets;
}

// ---- thinning ------------------------------------------------------------------

ThinFn thinEvery(std::size_t k) {
  k = std::max<std::size_t>(k, 1);
  return [k](std::span<const edit::ConstraintPoint> points) {
    std::vector<edit::ConstraintPoint> out;
    for (std::size_t i = 0; i < points.size(); i += k) out.push_back(points[i]);
    return out;
  };
}

ThinFn thinFarthest(double fraction) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  return [fraction](std::span<const edit::ConstraintPoint> points) {
    const auto count =
        static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(points.size())));
    return farthestSubset(points, std::max<std::size_t>(1, count));
  };
}

ThinFn thinFarthestTo(std::size_t count) {
  return [count](std::span<const edit::ConstraintPoint> points) {
    return farthestSubset(points, std::min(count, points.size()));
  };
}

std::vector<edit::ConstraintPoint> farthestSubset(std::span<const edit::ConstraintPoint> points,
                                                  std::size_t count) {
  std::vector<edit::ConstraintPoint> out;
  if (points.empty() || count == 0) return out;
  glm::dvec3 centroid(0.0);
  for (const auto& p : points) centroid += p.position;
  centroid /= static_cast<double>(points.size());
  std::vector<double> dist(points.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (glm::length(points[i].position - centroid) > glm::length(points[next].position - centroid))
      next = i;
  while (out.size() < count) {
    out.push_back(points[next]);
    dist[next] = -1.0;
    double best = -1.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (dist[i] < 0.0) continue;
      dist[i] = std::min(dist[i], glm::length(points[i].position - points[next].position));
      if (dist[i] > best) {
        best = dist[i];
        next = i;
      }
    }
    if (best < 0.0) break;
  }
  return out;
}

}  // namespace locshade::bench
