#include "session/brushes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "clock.h"
#include "edit/brush_twins.h"
#include "edit/constraint_correction.h"
#include "edit/constraints.h"
#include "edit/rbf.h"
#include "edit/refine.h"
#include "error.h"
#include "gpu/finite.h"
#include "shaders/intensity_comp.h"
#include "shaders/layout.h"
#include "shaders/scatter_comp.h"
#include "shaders/smooth_comp.h"
#include "text.h"

namespace locshade::session {
namespace {

namespace layout = gpu::layout;

std::string field(std::size_t stroke, const std::string& name) {
  return "strokes[" + std::to_string(stroke) + "]." + name;
}

// A storage buffer holding `data` (at least 16 bytes).
template <class T>
gpu::Buffer uploadBuffer(gpu::Context& context, std::span<const T> data, const char* name) {
  gpu::Buffer b(context, std::max<VkDeviceSize>(data.size_bytes(), 16),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, name);
  b.write(data);
  return b;
}

void checkKeys(gpu::Context& context, const OffsetTarget& out, const std::string& pass,
               std::size_t instance) {
  gpu::checkFinite(context, out.keys, out.keys.size() / sizeof(float),
                   pass + " (instance " + std::to_string(instance) + ")", out.columns);
}

// ---- intensity ---------------------------------------------------------------

class IntensityStroke : public PreparedStroke {
 public:
  explicit IntensityStroke(BrushPasses& passes) : passes_(passes) {}

  void write(const StrokeInputs& in, const OffsetTarget& out, StrokeRecord& rec) override {
    const auto t = Clock::now();
    const edit::Footprint& fp = in.footprint;
    const double magnitude = *in.stroke.magnitude;
    if (passes_.settings.cpuReference) {
      const std::vector<double> increment = edit::intensityIncrements(fp, magnitude);
      float* o = out.keys.as<float>().data();
      for (std::size_t i = 0; i < fp.size(); ++i)
        if (fp.inC[i])
          for (std::uint32_t c : in.topology.copiesOf(fp.vertices[i]))
            o[std::size_t{c} * out.columns + out.column] += static_cast<float>(increment[i]);
    } else {
      runGpu(in, out);
    }
    rec.evalMs = msSince(t);
  }

 private:
  void runGpu(const StrokeInputs& in, const OffsetTarget& out) {
    const edit::Footprint& fp = in.footprint;
    std::vector<glm::uvec2> entries;  // (glTF vertex, float bits of d)
    for (std::size_t i = 0; i < fp.size(); ++i) {
      if (!fp.inC[i]) continue;
      const float d = static_cast<float>(fp.distance[i]);
      std::uint32_t bits;
      std::memcpy(&bits, &d, sizeof(bits));
      for (std::uint32_t c : in.topology.copiesOf(fp.vertices[i])) entries.emplace_back(c, bits);
    }
    gpu::Context& context = passes_.context;
    gpu::Buffer entryBuffer =
        uploadBuffer(context, std::span<const glm::uvec2>(entries), "entries");
    layout::IntensityPush push{};
    push.params = glm::vec4(static_cast<float>(*in.stroke.magnitude), static_cast<float>(fp.radius),
                            0.0f, 0.0f);
    push.counts =
        glm::uvec4(static_cast<std::uint32_t>(entries.size()), 0u, out.column, out.columns);
    context.submit([&](VkCommandBuffer cb) {
      passes_.intensity.dispatch(cb, {&entryBuffer, &out.keys}, &push,
                                 gpu::groupsFor(entries.size(), layout::kGroupSize));
      gpu::passBarrier(cb);
    });
    checkKeys(context, out, "intensity", in.instance);
  }

  BrushPasses& passes_;
};

// ---- smoothing ---------------------------------------------------------------

class SmoothStroke : public PreparedStroke {
 public:
  explicit SmoothStroke(BrushPasses& passes) : passes_(passes) {}

  void write(const StrokeInputs& in, const OffsetTarget& out, StrokeRecord& rec) override {
    const auto t = Clock::now();
    if (passes_.settings.cpuReference) {
      const edit::FloatField current{out.keys.as<float>().data(), out.columns, out.column};
      const std::vector<double> smoothed = edit::smoothOffsets(
          in.footprint, in.topology, current, in.stroke.strength, in.stroke.iterations);
      float* o = out.keys.as<float>().data();
      for (std::size_t i = 0; i < in.footprint.size(); ++i)
        if (in.footprint.inC[i])
          for (std::uint32_t c : in.topology.copiesOf(in.footprint.vertices[i]))
            o[std::size_t{c} * out.columns + out.column] = static_cast<float>(smoothed[i]);
    } else {
      runGpu(in, out);
    }
    rec.smoothMs = msSince(t);
  }

 private:
  void runGpu(const StrokeInputs& in, const OffsetTarget& out) {
    const edit::Footprint& fp = in.footprint;
    const mesh::Topology& topo = in.topology;
    // CSR of C's welded one-rings (representatives), and C's copies
    std::vector<std::uint32_t> rep, ringStart{0}, ring;
    std::vector<glm::uvec2> scatterEntries;
    for (std::size_t i = 0; i < fp.size(); ++i) {
      if (!fp.inC[i]) continue;
      const std::uint32_t w = fp.vertices[i];
      const auto k = static_cast<std::uint32_t>(rep.size());
      rep.push_back(topo.representative[w]);
      for (std::uint32_t n : topo.neighbours(w)) ring.push_back(topo.representative[n]);
      ringStart.push_back(static_cast<std::uint32_t>(ring.size()));
      for (std::uint32_t c : topo.copiesOf(w)) scatterEntries.emplace_back(c, k);
    }
    gpu::Context& context = passes_.context;
    const auto count = static_cast<std::uint32_t>(rep.size());
    gpu::Buffer repBuffer = uploadBuffer(context, std::span<const std::uint32_t>(rep), "rep");
    gpu::Buffer startBuffer =
        uploadBuffer(context, std::span<const std::uint32_t>(ringStart), "ringStart");
    gpu::Buffer ringBuffer = uploadBuffer(context, std::span<const std::uint32_t>(ring), "ring");
    gpu::Buffer scatterBuffer =
        uploadBuffer(context, std::span<const glm::uvec2>(scatterEntries), "scatter");
    gpu::Buffer result(context, std::max<VkDeviceSize>(sizeof(float) * count, 16),
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "smoothed");
    layout::SmoothPush sp{};
    sp.params.x = static_cast<float>(in.stroke.strength);
    sp.counts = glm::uvec4(count, 0u, out.column, out.columns);
    layout::ScatterPush cp{};
    cp.counts =
        glm::uvec4(static_cast<std::uint32_t>(scatterEntries.size()), 0u, out.column, out.columns);
    context.submit([&](VkCommandBuffer cb) {
      for (int it = 0; it < in.stroke.iterations; ++it) {
        passes_.smooth.dispatch(cb, {&repBuffer, &startBuffer, &ringBuffer, &out.keys, &result},
                                &sp, gpu::groupsFor(count, layout::kGroupSize));
        gpu::passBarrier(cb);
        passes_.scatter.dispatch(cb, {&scatterBuffer, &result, &out.keys}, &cp,
                                 gpu::groupsFor(scatterEntries.size(), layout::kGroupSize));
        gpu::passBarrier(cb);
      }
    });
    gpu::checkFinite(context, result, count,
                     "smooth (instance " + std::to_string(in.instance) + ")");
    checkKeys(context, out, "scatter", in.instance);
  }

  BrushPasses& passes_;
};

// ---- light and dark (boundary) -------------------------------------------------

// The RBF of a boundary stroke across its refinement passes: dense up to
// SolveSettings::denseLimit points, else greedy (to the coarse tolerance,
// with the constraint correction on top, SolveSettings::constraintCorrection);
// a greedy fit takes refinement's points by extending (no fresh start) when
// none of them merges with a point it has.
class BoundarySolve {
 public:
  // support: the correction's ρ in world units (0: no correction).
  BoundarySolve(std::size_t index, const SolveSettings& settings, double support)
      : index_(index), settings_(settings), support_(support) {}
  const edit::RbfFit& fit() const { return greedy_ ? greedy_->fit() : dense_; }
  // Empty unless a greedy fit was corrected.
  const edit::ConstraintCorrection& correction() const { return correction_; }
  // max |f + g − y| over the points of the last solve (fp64).
  double residual() const { return residual_; }
  std::string method() const {
    if (correction_.empty()) return fit().method;
    char text[128];
    std::snprintf(text, sizeof text, " + constraint correction (%zu sites, support %.3g)",
                  correction_.centres.size(), correction_.support);
    return fit().method + text;
  }

  void solve(std::span<const edit::ConstraintPoint> points) {
    std::vector<glm::dvec3> xs;
    std::vector<double> ys;
    split(points, xs, ys);
    try {
      greedy_.reset();
      if (points.size() > settings_.denseLimit) {
        edit::RbfGreedyOptions options;
        options.fit.solver = settings_.denseSolver;
        greedy_ = std::make_unique<edit::RbfGreedySolver>(xs, ys, greedyTolerance(), options);
      } else {
        edit::RbfOptions options;
        options.solver = settings_.denseSolver;
        dense_ = edit::solveRbf(xs, ys, options);
      }
      correct(xs, ys);
    } catch (const Error& error) {
      throw failed(error);
    }
  }
  // True when the greedy fit took `extra` as they are; `all`: every point
  // now (extra merged in), which the correction is fitted to again.
  bool extend(std::span<const edit::ConstraintPoint> extra,
              std::span<const edit::ConstraintPoint> all) {
    if (!greedy_) return false;
    std::vector<glm::dvec3> xs;
    std::vector<double> ys;
    split(extra, xs, ys);
    try {
      if (!greedy_->extend(xs, ys)) return false;
      split(all, xs, ys);
      correct(xs, ys);
      return true;
    } catch (const Error& error) {
      throw failed(error);
    }
  }

 private:
  double greedyTolerance() const {
    return corrects() ? settings_.coarseTolerance : settings_.greedyTolerance;
  }
  bool corrects() const { return settings_.constraintCorrection && support_ > 0.0; }

  // The correction of a greedy fit at every point, and the residual after
  // it; none where the coarse fit meets the fine tolerance by itself (smooth
  // values: the greedy fit to greedyTolerance would have stopped there too).
  void correct(const std::vector<glm::dvec3>& xs, const std::vector<double>& ys) {
    correction_ = {};
    residual_ = fit().residual;
    if (!greedy_ || !corrects() || residual_ <= settings_.greedyTolerance) return;
    std::vector<double> r = edit::evaluateRbf(fit(), xs);
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = ys[i] - r[i];
    correction_ = edit::fitConstraintCorrection(xs, r, support_);
    residual_ = correction_.residual;
  }

  static void split(std::span<const edit::ConstraintPoint> points, std::vector<glm::dvec3>& xs,
                    std::vector<double>& ys) {
    xs.resize(points.size());
    ys.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      xs[i] = points[i].position;
      ys[i] = points[i].value;
    }
  }
  Error failed(const Error& error) const {
    return Error(field(index_, "samples") + ": the RBF solve failed: " + error.what());
  }

  std::size_t index_;
  const SolveSettings& settings_;
  double support_;
  std::unique_ptr<edit::RbfGreedySolver> greedy_;
  edit::RbfFit dense_;
  edit::ConstraintCorrection correction_;
  double residual_ = 0.0;
};

// Whether some edge of the welded graph has exactly one end in C (∂C is
// not empty). O(|C| · valence).
bool hasEdgeLeavingC(const edit::Footprint& fp, const mesh::Topology& topo) {
  for (std::size_t i = 0; i < fp.size(); ++i) {
    if (!fp.inC[i]) continue;
    for (std::uint32_t n : topo.neighbours(fp.vertices[i])) {
      const std::uint32_t local = fp.localIndex(n);
      if (local == edit::Footprint::kNotInD || !fp.inC[local]) return true;
    }
  }
  return false;
}

// "0.3 (0.52 scene units)" for a radius in log units and in scene units.
std::string describeLength(double logUnits, double sceneUnits) {
  char text[96];
  if (logUnits == sceneUnits)
    std::snprintf(text, sizeof text, "%g scene units", sceneUnits);
  else
    std::snprintf(text, sizeof text, "%g of the diagonal = %g scene units", logUnits, sceneUnits);
  return text;
}

edit::BoundaryBrush boundaryBrush(edit::Brush brush) {
  return brush == edit::Brush::Light ? edit::BoundaryBrush::Light : edit::BoundaryBrush::Dark;
}

class BoundaryStroke : public PreparedStroke {
 public:
  BoundaryStroke(BrushPasses& passes, const StrokeInputs& in,
                 std::vector<edit::ConstraintPoint> all, StrokeRecord& rec)
      : passes_(passes),
        all_(std::move(all)),
        solver_(in.index, passes.settings.solve, correctionSupport(passes.settings.solve, in)) {
    const SolveSettings& s = passes.settings.solve;
    points_ = s.thin ? s.thin(all_) : all_;
    const auto t = Clock::now();
    solver_.solve(points_);  // the last check: a fit that fails refuses the stroke
    rec.solveMs += msSince(t);
    // o_k at D before the stroke, for the keep constraints' reference and
    // the metrics (write() overwrites it in the keyframe buffer)
    if (passes.beforeD.size() < in.topology.weldOf.size())
      passes.beforeD.resize(in.topology.weldOf.size());
    for (std::uint32_t w : in.footprint.vertices) {
      const std::uint32_t r = in.topology.representative[w];
      passes.beforeD[r] = static_cast<float>(in.before.at(r));
    }
  }

  void write(const StrokeInputs& in, const OffsetTarget& out, StrokeRecord& rec) override {
    const edit::Footprint& fp = in.footprint;
    const edit::FloatField old{passes_.beforeD.data(), 1, 0};
    const edit::FloatField current{out.keys.as<float>().data(), out.columns, out.column};
    const edit::BoundaryBrush brush = boundaryBrush(in.stroke.brush);
    auto t = Clock::now();
    std::vector<glm::uvec2> targets;  // (glTF vertex, its representative) over D
    for (std::uint32_t w : fp.vertices)
      for (std::uint32_t c : in.topology.copiesOf(w))
        targets.emplace_back(c, in.topology.representative[w]);
    rec.transferMs += msSince(t);
    const double tolerance = edit::kConstraintMergeTolerance * fp.radius;
    for (std::size_t pass = 0;; ++pass) {
      const edit::RbfFit& fit = solver_.fit();
      rec.constraintPoints = points_.size();
      rec.constraints = fit.centres.size();
      rec.solver = solver_.method();
      rec.residual = solver_.residual();
      rec.condition = fit.conditionEstimate;
      t = Clock::now();
      evaluate(in, fit, targets, out);
      applyCorrection(in, out, current);
      rec.evalMs += msSince(t);
      if (!in.refine || pass == passes_.settings.solve.maxRefinePasses) break;
      if (pass == 0 && passes_.settings.solve.refinement == Refinement::Local) {
        if (refineLocally(in, out, old, current, brush, rec)) break;
        rec.refinement = "global after local";
      } else if (pass == 0) {
        rec.refinement = "global";
      }
      t = Clock::now();
      const std::vector<edit::ConstraintPoint> extra = edit::refinementPoints(
          fp, in.topology, in.positions, in.term, old, current, in.threshold, brush);
      rec.constraintsMs += msSince(t);
      if (extra.empty()) break;
      t = Clock::now();
      const std::size_t before = points_.size();
      points_.insert(points_.end(), extra.begin(), extra.end());
      points_ = edit::mergeConstraints(points_, tolerance);
      // nothing merged: the extra points are new, and a greedy fit extends
      if (points_.size() != before + extra.size() || !solver_.extend(extra, points_))
        solver_.solve(points_);
      if (passes_.settings.solve.thin) {
        all_.insert(all_.end(), extra.begin(), extra.end());
        all_ = edit::mergeConstraints(all_, tolerance);
      }
      rec.solveMs += msSince(t);
      rec.refinePasses = pass + 1;
    }
    // Thinned: the residual over every point the stroke asked for, not only
    // the subset solved (the thinning variants' accuracy).
    if (passes_.settings.solve.thin) rec.residual = residualOver(solver_, all_);
    const edit::RegionMetrics metrics =
        edit::regionMetrics(fp, in.topology, in.term, old, current, in.threshold, brush);
    rec.fracCOk = metrics.fracCOk;
    rec.regionError = metrics.regionError;
  }

 private:
  static double residualOver(const BoundarySolve& solve, std::span<const edit::ConstraintPoint> p) {
    double r = 0.0;
    for (const edit::ConstraintPoint& c : p)
      r = std::max(r, std::abs(edit::evaluateRbf(solve.fit(), c.position) +
                               edit::evaluateCorrection(solve.correction(), c.position) - c.value));
    return r;
  }

  // The correction's support: SolveSettings::correctionSupport median edges of D.
  static double correctionSupport(const SolveSettings& s, const StrokeInputs& in) {
    if (!s.constraintCorrection) return 0.0;
    return s.correctionSupport * edit::medianEdgeLength(in.footprint, in.topology, in.positions);
  }

  // Adds the constraint correction (none for a dense fit) to the first
  // evaluation's values (fp32, as stored: `current`) at the copies of the
  // vertices of D within its support: a host write into the mapped keyframe
  // buffer, as refinement writes (the evaluation above waited for the GPU).
  void applyCorrection(const StrokeInputs& in, const OffsetTarget& out,
                       const edit::FloatField& current) {
    const edit::ConstraintCorrection& correction = solver_.correction();
    if (correction.empty()) return;
    const edit::Footprint& fp = in.footprint;
    std::vector<glm::dvec3> x(fp.size());
    for (std::size_t i = 0; i < fp.size(); ++i)
      x[i] = in.positions.at(in.topology.representative[fp.vertices[i]]);
    const edit::CorrectionValues g = edit::correctionAt(correction, x);
    float* keys = out.keys.as<float>().data();
    for (std::size_t k = 0; k < g.indices.size(); ++k) {
      const std::uint32_t w = fp.vertices[g.indices[k]];
      const auto value =
          static_cast<float>(current.at(in.topology.representative[w]) + g.values[k]);
      for (const std::uint32_t c : in.topology.copiesOf(w))
        keys[std::size_t{c} * out.columns + out.column] = value;
    }
  }

  // The local correction on top of the first fit, whose values (fp32, as
  // stored) `current` reads: fitted on the CPU (a sparse solve whose rounds
  // evaluate g at every candidate vertex anyway, so the values written are
  // the fit's own), then written into the column at the copies of the
  // vertices within its support (a host write into the mapped keyframe
  // buffer, as the fp64 reference path writes; the GPU is idle, the
  // evaluation above waited for it). False, with nothing written, when the
  // correction left a vertex wrong or could not be fitted: the caller falls
  // back to global passes from the first fit.
  bool refineLocally(const StrokeInputs& in, const OffsetTarget& out, const edit::FloatField& old,
                     const edit::FloatField& current, edit::BoundaryBrush brush,
                     StrokeRecord& rec) {
    const edit::Footprint& fp = in.footprint;
    auto t = Clock::now();
    std::vector<double> firstFit(fp.size());
    for (std::size_t i = 0; i < fp.size(); ++i)
      firstFit[i] = current.at(in.topology.representative[fp.vertices[i]]);
    edit::LocalCorrection correction;
    try {
      edit::LocalRefineOptions options;
      options.maxRounds = passes_.settings.solve.maxLocalRounds;
      correction = edit::fitLocalCorrection(fp, in.topology, in.positions, in.term, old, firstFit,
                                            points_, in.threshold, brush, options);
    } catch (const Error&) {
      rec.solveMs += msSince(t);
      return false;  // not positive definite: the global passes need no such system
    }
    rec.solveMs += msSince(t);
    if (correction.wrongAfter > 0) return false;
    t = Clock::now();
    const edit::RefinedOffsets refined =
        edit::refinedOffsets(fp, in.topology, firstFit, correction);
    float* keys = out.keys.as<float>().data();
    for (std::size_t k = 0; k < refined.copies.size(); ++k)
      keys[std::size_t{refined.copies[k]} * out.columns + out.column] = refined.values[k];
    rec.evalMs += msSince(t);
    rec.refinePasses = correction.rounds;
    rec.refinement = "local";
    return true;
  }

  // `fit` at every copy of D into the target column.
  void evaluate(const StrokeInputs& in, const edit::RbfFit& fit,
                std::span<const glm::uvec2> targets, const OffsetTarget& out) {
    if (passes_.settings.cpuReference) {
      float* o = out.keys.as<float>().data();
      for (const glm::uvec2& t : targets)
        o[std::size_t{t.x} * out.columns + out.column] =
            static_cast<float>(edit::evaluateRbf(fit, in.positions.at(t.y)));
      return;
    }
    passes_.rbf.evaluate(in.positionBuffer, in.positionModel, fit, targets, out.keys, out.columns,
                         out.column);
    checkKeys(passes_.context, out, "rbf_eval", in.instance);
  }

  BrushPasses& passes_;
  std::vector<edit::ConstraintPoint> all_;     // every point asked for (before any thinning)
  std::vector<edit::ConstraintPoint> points_;  // the points solved
  BoundarySolve solver_;
};

std::unique_ptr<PreparedStroke> prepareBoundary(BrushPasses& passes, const StrokeInputs& in,
                                                StrokeRecord& rec) {
  const edit::BoundaryBrush brush = boundaryBrush(in.stroke.brush);
  const auto t = Clock::now();
  std::vector<edit::ConstraintPoint> points = edit::extractConstraints(
      in.footprint, in.topology, in.positions, in.term, in.before, in.threshold, brush);
  rec.constraintsMs = msSince(t);
  rec.constraintsExtracted = points.size();
  const bool hasBoundary =
      std::any_of(points.begin(), points.end(), [](const edit::ConstraintPoint& p) {
        return p.kind == edit::ConstraintPoint::Kind::Boundary;
      });
  if (!hasBoundary && !hasEdgeLeavingC(in.footprint, in.topology)) {
    // Not a no-op: every vertex the stroke can reach is painted, so there
    // is no boundary whose place the RBF could move.
    throw Error(field(in.index, "radius") + ": the painted area covers the whole surface under " +
                "the stroke (|C| = " + std::to_string(in.footprint.cCount) + " of its " +
                std::to_string(in.topology.weldedCount()) + " vertices; radius " +
                describeLength(in.stroke.radius, in.footprint.radius) +
                "; the scene's diagonal is " + describeLength(in.sceneDiagonal, in.sceneDiagonal) +
                "), so it has no light/shade boundary to move: paint with a smaller radius");
  }
  if (!hasBoundary) {
    if (passes.settings.skipNoopStrokes) {
      rec.skipped = true;
      rec.note = "the painted area is already in the intended state: skipped";
      rec.fracCOk = 1.0;
      return nullptr;
    }
    throw Error(field(in.index, "samples") +
                ": the boundary of the painted area yields no constraint (it is already " +
                (brush == edit::BoundaryBrush::Light ? "lit" : "dark") +
                "); pass --skip-noop-strokes to skip such strokes");
  }
  return std::make_unique<BoundaryStroke>(passes, in, std::move(points), rec);
}

// The offsets are 32-bit floats: a magnitude near the float range added to
// an offset near it would write +inf (and export it). Checked on the CPU
// twin's increments before anything changes.
std::unique_ptr<PreparedStroke> prepareIntensity(BrushPasses& passes, const StrokeInputs& in,
                                                 StrokeRecord&) {
  const edit::Footprint& fp = in.footprint;
  const double magnitude = *in.stroke.magnitude;
  const std::vector<double> increment = edit::intensityIncrements(fp, magnitude);
  for (std::size_t i = 0; i < fp.size(); ++i) {
    if (!fp.inC[i]) continue;
    const std::uint32_t v = in.topology.representative[fp.vertices[i]];
    const double before = in.before.at(v), after = before + increment[i];
    // (A non-finite magnitude cannot come from a log: what no check foresaw
    // is the pass's own check's and the editor's to catch.)
    if (std::isfinite(after) && std::abs(after) > double(edit::kMaxFloat))
      throw Error(field(in.index, "magnitude") + ": " + formatNumber(magnitude) +
                  " added to the offset " + formatNumber(before) + " of vertex " +
                  std::to_string(v) + " gives " + formatNumber(after) +
                  ", past the 32-bit float range of the offsets (nothing changed)");
  }
  return std::make_unique<IntensityStroke>(passes);
}

std::unique_ptr<PreparedStroke> prepareSmooth(BrushPasses& passes, const StrokeInputs&,
                                              StrokeRecord&) {
  return std::make_unique<SmoothStroke>(passes);
}

// Indexed by edit::Brush.
constexpr BrushEntry kBrushes[] = {
    {edit::Brush::Light, prepareBoundary},
    {edit::Brush::Dark, prepareBoundary},
    {edit::Brush::Intensity, prepareIntensity},
    {edit::Brush::Smooth, prepareSmooth},
};

}  // namespace

BrushPasses::BrushPasses(gpu::Context& c, const EditorSettings& s)
    : context(c),
      settings(s),
      rbf(c),
      intensity(c.computePipeline(locshade_spv_intensity_comp, 2, sizeof(layout::IntensityPush),
                                  "intensity")),
      smooth(c.computePipeline(locshade_spv_smooth_comp, 5, sizeof(layout::SmoothPush), "smooth")),
      scatter(c.computePipeline(locshade_spv_scatter_comp, 3, sizeof(layout::ScatterPush),
                                "scatter")) {}

const BrushEntry& brushEntry(edit::Brush brush) {
  const BrushEntry& entry = kBrushes[static_cast<std::size_t>(brush)];
  return entry;
}

std::vector<std::uint32_t> strokeRegion(const edit::Footprint& footprint,
                                        const mesh::Topology& topology, bool boundary) {
  std::vector<std::uint32_t> region;
  for (std::size_t i = 0; i < footprint.size(); ++i)
    if (boundary || footprint.inC[i])
      for (std::uint32_t c : topology.copiesOf(footprint.vertices[i])) region.push_back(c);
  return region;
}

}  // namespace locshade::session
