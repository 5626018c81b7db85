#pragma once
// Strokes measured through session::Editor, the product's own stroke path:
// a variant is an EditorSettings (solver knobs, SolveSettings::thin, the
// fp64 CPU twins) plus a stroke log (band, refine, a smoothing stroke after
// the measured one). Every figure is the editor's StrokeRecord; offsets are
// read back with Editor::keyframeOffsets.
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench_common.h"
#include "edit/constraints.h"
#include "edit/stroke_log.h"
#include "gpu/context.h"
#include "session/editor.h"
#include "session/record.h"
#include "session/settings.h"
#include "session/shot.h"

namespace locshade::bench {

// A session::Editor over an in-memory stroke log on a rig's renderer (one
// editor per rig at a time: two would re-pose each other's frames). The
// log's first `timed` strokes are applied once, when it is made; each
// trial then applies strokes timed .. timed + extra and undoes them, so
// every trial starts from the same offsets with the stroke's frame posed and
// its BVH built, as any later stroke on that frame of a session.
class StrokeTrials {
 public:
  StrokeTrials(gpu::Context& context, SceneRig& rig, edit::StrokeLog log, std::size_t timed,
               std::size_t extra, const session::EditorSettings& settings);
  StrokeTrials(const StrokeTrials&) = delete;
  StrokeTrials& operator=(const StrokeTrials&) = delete;

  struct Trial {
    session::StrokeRecord stroke;                // the measured stroke
    std::optional<session::StrokeRecord> extra;  // the stroke after it (smoothing), if any
    // With keepOffsets: the measured stroke's keyframe on its instance after
    // the last stroke of the trial ([glTF vertex][columns]).
    std::vector<float> offsets;
    // CPU time of the whole process (every thread: ours, lavapipe's) over the
    // applied strokes: steadier than the walls when others share the cores.
    double cpuMs = 0.0;
    double totalMs() const { return stroke.totalMs + (extra ? extra->totalMs : 0.0); }
  };
  Trial run(bool keepOffsets = false);
  // The same for `strokes` in place of the log's (as strokes timed, ... of
  // the log). Throws locshade::Error when the editor refuses one; what the
  // trial applied before it is undone.
  Trial run(std::span<const edit::Stroke> strokes, bool keepOffsets);

  session::Editor& editor() { return *editor_; }

 private:
  edit::StrokeLog log_;
  session::Shot shot_;  // points at log_
  std::unique_ptr<session::Editor> editor_;
  std::size_t timed_, extra_;
};

// One measured variant of one stroke.
struct StrokeCase {
  std::string section, caseName, variant;
  SceneRig* rig = nullptr;
  edit::StrokeLog log;
  std::size_t timed = 0;  // the measured stroke
  std::size_t extra = 0;  // strokes after it in each trial (a smoothing stroke)
  session::EditorSettings settings;
};

struct Measured {
  Row row;
  session::StrokeRecord record;  // of the warm-up trial
  std::vector<float> offsets;    // of the warm-up trial, with keepOffsets
};

// A warm-up trial, then `reps` trials (fewer above `budgetMs`, repsFor);
// the row holds the medians of the phases and the record's sizes and
// fidelity. The smoothing column adds the extra stroke's footprint and
// smoothing, the total its total.
Measured measure(gpu::Context& context, const StrokeCase& c, std::size_t reps, double budgetMs,
                 bool keepOffsets = false);
// The same for cases on distinct rigs whose trials run interleaved (case 0,
// 1, ..., then again), so that a change of machine load hits them alike.
std::vector<Row> measureInterleaved(gpu::Context& context, const std::vector<StrokeCase>& cases,
                                    std::size_t reps, double budgetMs);
// The offsets after one untimed trial of `c` (a reference for max |Δo|).
std::vector<float> offsetsAfter(gpu::Context& context, const StrokeCase& c);

// ---- thinning variants (SolveSettings::thin; measurement only) ----
using ThinFn = decltype(session::SolveSettings::thin);
// Every k-th extracted point, in extraction order.
ThinFn thinEvery(std::size_t k);
// A farthest-point subset of ceil(fraction · l) of the l points (at least 1).
ThinFn thinFarthest(double fraction);
// A farthest-point subset of min(count, l) points.
ThinFn thinFarthestTo(std::size_t count);
// Farthest-point subset of `count` constraint points, first the one farthest
// from their centroid; in the order chosen.
std::vector<edit::ConstraintPoint> farthestSubset(std::span<const edit::ConstraintPoint> points,
                                                  std::size_t count);

}  // namespace locshade::bench
