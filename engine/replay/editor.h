#pragma once
// Applies a stroke log's edits (paper sections 3.2-3.5) on the GPU and keeps
// the per-keyframe offset buffers: per edited instance, one buffer per
// keyframe with one column per edited (light, channel) pair. Channels and
// instances no stroke edits get no buffers and no blend pass.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <tuple>
#include <vector>

#include "mesh/topology.h"
#include "render/renderer.h"
#include "replay/replay.h"
#include "replay/shot.h"

namespace locshade::replay {

// How a boundary stroke's RBF is solved (bench/: section "variants" shows
// the trade-off). Up to kDenseSolveLimit constraint points: one dense solve
// (orthogonal null-space method), exact to rounding. Above it: greedy centre
// selection (Carr et al. 2001; edit::solveRbfGreedy, incremental Cholesky)
// until every constraint point is met within kGreedyTolerance. Offsets are in
// units of L·N, so 1e-3 moves a shade boundary by about 1e-3 / |∇(L·N)|
// (0.06° of arc on a unit sphere), far below refinement's margin of 0.02
// (edit::kRefineMargin) and anything visible, while the solve costs ~m³/3
// for its m ≪ l centres instead of l³/3: a stroke with l = 2,848 points took
// 1.5 s dense and 54 ms greedy (780 centres) here. 256: below it a dense
// solve takes about a millisecond and greedy would save nothing.
inline constexpr std::size_t kDenseSolveLimit = 256;
inline constexpr double kGreedyTolerance = 1e-3;

// Refinement stops after this many extra solves even if some vertex is still
// in the wrong state (the report then shows frac_C_ok < 1). Each pass adds the
// wrong vertices as centres; measured strokes settle in 1-3 passes, the
// 32k-vertex benchmark stroke reaches the cap.
inline constexpr std::size_t kMaxRefinePasses = 8;

class Editor {
 public:
  Editor(gpu::Context& context, render::Renderer& renderer, const Shot& shot,
         const ReplayOptions& options);
  ~Editor();

  // Scene-dependent checks of every stroke (targets, vertex and triangle
  // indices, sample kinds) before anything runs. Throws locshade::Error.
  void validate() const;
  // Applies stroke `index` of the log (strokes apply in log order).
  StrokeRecord apply(std::size_t index);

  // Keyframes, ascending.
  const std::vector<int>& keyframes() const;
  // Blends the keyframes around `frame` into the current offset buffers and
  // returns the bindings for FrameState::offsets (empty when nothing is
  // edited). Runs one blend dispatch per edited instance.
  std::vector<render::OffsetBinding> offsetsAt(int frame, double* blendMs = nullptr);

  // Which keyframes `frame` blends and with what weight: (a, b, t). Two
  // frames with the same key have the same offsets. (0, 0, 0) when unedited.
  std::tuple<std::size_t, std::size_t, double> blendKey(int frame) const;

  // Offsets of keyframe `k` of instance `i` (column-major per vertex:
  // [vertex][column]), read back; empty when the instance is unedited.
  std::vector<float> keyframeOffsets(std::size_t instance, std::size_t keyframe) const;
  // The (light, channel) pairs with a column, in column order; channel 0
  // diffuse, 1 specular.
  const std::vector<std::pair<int, int>>& columns() const;
  const mesh::Topology& topology(std::size_t instance) const;
  // The glTF vertices (all welded copies) of the last stroke's region: D for
  // boundary brushes, C for intensity and smoothing. Tests use it.
  const std::vector<std::uint32_t>& lastRegion() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace locshade::replay
