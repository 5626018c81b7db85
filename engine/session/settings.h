#pragma once
// The editor's own settings (what the CLI's flags and the painter's options
// map to), and the solve policy of the boundary brushes with the reasons for
// its defaults.
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "edit/constraints.h"
#include "edit/rbf.h"
#include "edit/refine.h"

namespace locshade::session {

// How a boundary stroke's RBF is solved (bench/: section "variants" shows
// the trade-off). Up to kDenseSolveLimit constraint points: one dense solve
// (orthogonal null-space method), exact to rounding. Above it: greedy centre
// selection (Carr et al. 2001; edit::RbfGreedySolver, incremental Cholesky)
// until every constraint point is met within kGreedyTolerance. Offsets are in
// units of L·N, so 1e-3 moves a shade boundary by about 1e-3 / |∇(L·N)|
// (0.06° of arc on a unit sphere), far below refinement's margin of 0.02
// (edit::kRefineMargin) and anything visible, while the solve costs ~m³/3
// for its m ≪ l centres instead of l³/3: a stroke with l = 2,848 points took
// 1.5 s dense and 54 ms greedy (780 centres) here. 256: below it a dense
// solve takes about a millisecond and greedy would save nothing.
inline constexpr std::size_t kDenseSolveLimit = 256;
inline constexpr double kGreedyTolerance = 1e-3;

// Above kDenseSolveLimit, by default, a two-scale fit (edit/constraint_correction.h):
// greedy centres only to kCoarseTolerance, then, unless that fit already
// meets kGreedyTolerance everywhere (smooth values, where the fine fit costs
// as little), a compactly supported correction at every constraint point
// (support kCorrectionSupport median edge lengths of D) makes the fit
// interpolate all of them (residual ≤ 1e-4, from points merged into a neighbour's
// centre, instead of 1e-3). The centres a greedy fit needs follow the
// roughness of the constraint values: a broad light stroke on a 50k-vertex
// bust (l = 2,940) kept 1,601 centres at 1e-3, 670 at 1e-2 and 483 at 2e-2
// (the stroke's solve phase, refinement included, 193 / 45 / 18 ms in one
// run under load), while the correction is a sparse solve of a few
// milliseconds. 2e-2 bounds the correction by
// about refinement's margin near the constraint points, so the vertices it
// moves across the threshold are few and refinement puts them right (region
// error stays 0). Support 2: each point's bump reaches the vertices of the
// edge it lies on and overlaps its neighbours' along the boundary curve, so
// g is a continuous band rather than isolated spikes.
inline constexpr double kCoarseTolerance = 2e-2;
inline constexpr double kCorrectionSupport = 2.0;

// Refinement stops after this many extra solves even if some vertex is still
// in the wrong state (the record then shows frac_C_ok < 1). Each pass adds the
// wrong vertices as centres; measured strokes settle in 1-3 passes, the
// 32k-vertex benchmark stroke reaches the cap.
inline constexpr std::size_t kMaxRefinePasses = 8;

// How refinement puts right the vertices of D that the first fit leaves in
// the wrong state (stroke-log spec, "Refinement").
// - Local (default): a compactly supported correction on top of the first
//   fit (edit/refine.h): Wendland bumps at the wrong vertices, pinned to 0 at
//   the keep points near them, fitted by a sparse solve and evaluated only
//   within its support, so its cost follows the corrected area and the first
//   fit's values stay exactly where nothing was wrong. Measured end to end
//   (locshade-bench-strokes --sections table1,full --reps 3, quiet 2-core
//   machine): Table 1 sizes 3.0 / 11.6 / 27.3 ms local against 3.0 / 16.9 /
//   235 ms global (refine off 2.8 / 7.8 / 22.5), the full-fidelity stroke
//   26.4 ms against 93.3 ms; region error 0 on all of them.
// - Global: the wrong vertices join the stroke's constraint points and the
//   RBF is solved and evaluated over all of D again, up to maxRefinePasses
//   (the first round's method; a benchmark variant, and the fallback when
//   the local correction stops with a vertex still wrong or its system is
//   not positive definite).
enum class Refinement { Local, Global };

struct SolveSettings {
  Refinement refinement = Refinement::Local;
  // Dense up to this many constraint points, greedy above (0: always greedy;
  // SIZE_MAX: always dense).
  std::size_t denseLimit = kDenseSolveLimit;
  double greedyTolerance = kGreedyTolerance;  // without the correction
  // The two-scale fit above denseLimit (false: greedy to greedyTolerance, the
  // fit of the first two performance rounds).
  bool constraintCorrection = true;
  double coarseTolerance = kCoarseTolerance;
  double correctionSupport = kCorrectionSupport;  // median edge lengths of D
  edit::RbfSolver denseSolver = edit::RbfSolver::NullSpace;
  std::size_t maxRefinePasses = kMaxRefinePasses;
  // Rounds of the local correction (edit::LocalRefineOptions::maxRounds; each
  // round adds the vertices the correction itself left wrong; measured 1-5).
  std::size_t maxLocalRounds = edit::LocalRefineOptions{}.maxRounds;
  // Measurement only (bench/, never the product): a subset of the extracted
  // constraint points to solve with instead of all of them (the thinning
  // variants of the stroke benchmark). Empty: all points.
  std::function<std::vector<edit::ConstraintPoint>(std::span<const edit::ConstraintPoint>)> thin;
};

struct EditorSettings {
  bool cpuReference = false;     // evaluate edits with the fp64 CPU twins (checking)
  bool skipNoopStrokes = false;  // boundary strokes with no constraint are skipped, not refused
  SolveSettings solve;
};

}  // namespace locshade::session
