// locshade-bench-strokes: per-stroke latency and error of the boundary
// brushes, every stroke applied by session::Editor (samples in, new offsets
// resident on the GPU) with the variant's EditorSettings, on generated
// meshes and the sample strokes; and the editor's RBF pass against a plain
// two-thread C++ loop. Prints tables of medians, writes a CSV and a PNG of
// run time against error. A benchmark, never a test.
#include <malloc.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bandwidth.h"
#include "bench_common.h"
#include "bench_editor.h"
#include "bench_eval.h"
#include "bench_meshes.h"
#include "bench_plot.h"
#include "bust_cases.h"
#include "clock.h"
#include "edit/stroke_log.h"
#include "error.h"
#include "scene/load.h"

namespace locshade::bench {
namespace {

namespace fs = std::filesystem;

struct Settings {
  std::size_t reps = 15;
  std::string csv = "bench-strokes.csv";
  std::string plot = "bench-strokes.png";
  std::string curvePlot = "bench-strokes-curves.png";
  std::string sections = "loop,table1,full,bust,scaling,variants";
  std::size_t table1Vertices = 300'000;
  bool quick = false;
  double budgetMs = 4000.0;    // per measurement: fewer repetitions above it
  std::string filter;          // only strokes whose name contains it
  std::string variant;         // table1 and bust: only this variant (empty: all)
  std::string malloc = "cli";  // cli: as locshade-replay; default: glibc defaults
  std::string device;
  // the team's 50k-vertex bust (read by path; skipped when missing)
  std::string bust = "/work/shared/assets/gltf/static/nefertiti.glb";
};

bool wants(const Settings& s, const std::string& section) {
  return s.sections == "all" ||
         ("," + s.sections + ",").find("," + section + ",") != std::string::npos;
}

std::string fmt(double v, int precision = 2) {
  if (v < 0.0) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", precision, v);
  return b;
}
std::string sci(double v) {
  if (v < 0.0) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.1e", v);
  return b;
}
std::string count(std::size_t v) {
  return v ? std::to_string(v) : "-";
}

// ---- tables -----------------------------------------------------------------

void printHeader(const std::string& title) {
  std::cout << "\n== " << title << " ==\n";
}

void printRowHeader() {
  std::printf(
      "%-26s %-22s %7s %5s %5s %5s %4s %3s %6s %6s %7s %7s %7s %7s %7s %7s %8s %7s %8s %7s %8s\n",
      "case", "variant", "|D|", "l", "l'", "w", "ref", "n", "pose", "bvh", "foot", "constr",
      "solve", "eval", "smooth", "xfer", "total", "cpu", "resid", "regerr", "max|do|");
}

void printRow(const Row& r) {
  std::printf(
      "%-26s %-22s %7zu %5s %5s %5zu %4zu %3zu %6s %6s %7s %7s %7s %7s %7s %7s %8s %7s %8s %7s "
      "%8s\n",
      r.caseName.c_str(), r.variant.c_str(), r.dVertices, count(r.extracted).c_str(),
      count(r.solved).c_str(), r.centres, r.refinePasses, r.reps, fmt(r.ms.pose).c_str(),
      fmt(r.ms.bvh).c_str(), fmt(r.ms.footprint).c_str(), fmt(r.ms.constraints).c_str(),
      fmt(r.ms.solve).c_str(), fmt(r.ms.evaluation).c_str(), fmt(r.ms.smoothing).c_str(),
      fmt(r.ms.transfer).c_str(), fmt(r.ms.total).c_str(), fmt(r.ms.cpu).c_str(),
      sci(r.residual).c_str(), fmt(r.regionError, 4).c_str(), sci(r.maxDeltaO).c_str());
  std::fflush(stdout);
}

struct Results {
  std::vector<Row> rows;
  CsvWriter* csv = nullptr;
  void add(const Row& r) {
    rows.push_back(r);
    if (csv) csv->write(r);
    printRow(r);
  }
};

// ---- variant settings -------------------------------------------------------------

session::EditorSettings cpuReference() {
  session::EditorSettings e;
  e.cpuReference = true;
  return e;
}
session::EditorSettings denseAlways(edit::RbfSolver solver = edit::RbfSolver::NullSpace) {
  session::EditorSettings e;
  e.solve.denseLimit = std::numeric_limits<std::size_t>::max();
  e.solve.denseSolver = solver;
  return e;
}
// Refinement by global passes (extend the RBF with the wrong vertices, solve
// and evaluate over all of D again): round 1's default, now the variant.
session::EditorSettings globalRefinement() {
  session::EditorSettings e;
  e.solve.refinement = session::Refinement::Global;
  return e;
}
session::EditorSettings greedyAlways(double tolerance) {
  session::EditorSettings e;
  e.solve.denseLimit = 0;
  e.solve.greedyTolerance = tolerance;
  e.solve.constraintCorrection = false;
  return e;
}
// Greedy centres to 1e-3 and no constraint correction above the dense
// limit: the default of the first two performance rounds.
session::EditorSettings withoutCorrection() {
  session::EditorSettings e;
  e.solve.constraintCorrection = false;
  return e;
}
session::EditorSettings thinned(ThinFn thin) {
  session::EditorSettings e;
  e.solve.thin = std::move(thin);
  return e;
}

// ---- synthetic strokes on a sphere -----------------------------------------------

// The strokes of bench_meshes.h (kStrokeTerm, meridianArc; refine_bench
// places the same ones), under their light, which travels along −x.
edit::StrokeLog sphereLog() {
  edit::StrokeLog log;
  log.units = edit::Units::World;
  edit::LightSpec light;
  light.value = glm::dvec3(-1.0, 0.0, 0.0);
  log.lights = std::vector<edit::LightSpec>{light};
  edit::CameraSpec camera;
  camera.eye = glm::dvec3(0.0, 0.0, 4.0);
  camera.target = glm::dvec3(0.0);
  log.camera = camera;
  return log;
}

edit::Stroke makeStroke(edit::Brush brush, double radius, double band,
                        std::vector<edit::Sample> samples) {
  edit::Stroke s;
  s.brush = brush;
  s.radius = radius;
  s.band = band;
  s.samples = std::move(samples);
  return s;
}

// meridianArc's points as world-point samples; the editor snaps each to the
// surface.
std::vector<edit::Sample> meridianSamples(double radius, double aspect, double term) {
  std::vector<edit::Sample> out;
  for (const glm::dvec3& p : meridianArc(radius, aspect, term)) out.push_back(edit::WorldPoint{p});
  return out;
}

struct Placement {
  std::vector<edit::Sample> samples;
  double radius = 0.0;  // = band
  std::size_t dVertices = 0, extracted = 0;
  // A small dark stroke on the lit pole: stroke 0 of every synthetic log, so
  // the measured stroke finds the frame posed, the BVH and topology built and
  // the keyframe allocated (as any stroke after the first in a session).
  edit::Stroke warmup;
};

// Sizes synthetic strokes with the editor itself: one trial with refine off
// and a 32-point farthest subset solved (cheap), whose StrokeRecord gives
// |D| and the points extracted.
class StrokeSizer {
 public:
  StrokeSizer(gpu::Context& context, SceneRig& rig, edit::StrokeLog log = sphereLog())
      : trials_(context, rig, std::move(log), 0, 0, thinned(thinFarthestTo(32))) {}
  // Welded vertices of the sphere per unit area.
  double density() {
    return double(trials_.editor().topology(0).weldedCount()) / (4.0 * std::acos(-1.0));
  }
  // `stroke`'s record (refine off); nullopt when the editor refuses it.
  std::optional<session::StrokeRecord> probe(edit::Stroke stroke) {
    stroke.refine = false;
    try {
      return trials_.run(std::span<const edit::Stroke>(&stroke, 1), false).stroke;
    } catch (const Error&) {
      return std::nullopt;  // e.g. a radius that holds no vertex
    }
  }

 private:
  StrokeTrials trials_;
};

// A light stroke (band = radius) along a meridian arc whose D holds about
// `targetD` welded vertices.
Placement placeStroke(StrokeSizer& sizer, std::size_t targetD, double aspect, double term) {
  const double rho = sizer.density();
  // (|D|, points extracted) of each trial radius
  std::map<double, std::pair<std::size_t, std::size_t>> trials;
  const double r =
      searchStrokeRadius(strokeRadiusGuess(targetD, rho, aspect), targetD, [&](double radius) {
        const auto rec = sizer.probe(
            makeStroke(edit::Brush::Light, radius, radius, meridianSamples(radius, aspect, term)));
        const std::size_t d = rec ? rec->dVertices : 0;
        trials[radius] = {d, rec ? rec->constraintsExtracted : 0};
        return d;
      });
  Placement best;
  best.samples = meridianSamples(r, aspect, term);
  best.radius = r;
  std::tie(best.dVertices, best.extracted) = trials.at(r);
  const double warmupRadius = std::sqrt(64.0 / rho / (4.0 * std::acos(-1.0)));
  best.warmup = makeStroke(edit::Brush::Dark, warmupRadius, warmupRadius,
                           {edit::WorldPoint{glm::dvec3(1.0, 0.0, 0.0)}});
  return best;
}

struct SyntheticStroke {
  std::string name;
  Placement placement;
  std::size_t table1L = 0;  // the paper's constraint count for this |D| (0: none)
  // The warm-up stroke, the stroke (stroke 1) and optionally a smoothing stroke.
  edit::StrokeLog log(double bandScale = 1.0, std::optional<bool> refine = {},
                      int smoothIterations = 0) const {
    edit::StrokeLog l = sphereLog();
    l.strokes.push_back(placement.warmup);
    edit::Stroke s = makeStroke(edit::Brush::Light, placement.radius, placement.radius * bandScale,
                                placement.samples);
    s.refine = refine;
    l.strokes.push_back(s);
    if (smoothIterations > 0) {
      edit::Stroke sm = makeStroke(edit::Brush::Smooth, placement.radius, 0.0, placement.samples);
      sm.strength = 0.5;
      sm.iterations = smoothIterations;
      l.strokes.push_back(sm);
    }
    return l;
  }
};

StrokeCase syntheticCase(const std::string& section, const std::string& caseName,
                         const std::string& variant, SceneRig& sphere, const SyntheticStroke& st,
                         std::optional<bool> refine = {},
                         const session::EditorSettings& settings = {}) {
  StrokeCase c;
  c.section = section;
  c.caseName = caseName;
  c.variant = variant;
  c.rig = &sphere;
  c.log = st.log(1.0, refine);
  c.timed = 1;
  c.settings = settings;
  return c;
}

// ---- the variant sweep ---------------------------------------------------------

// One boundary stroke with everything the sweep needs: how to build its log
// (with band, refine and smoothing changes) and which stroke is measured.
struct SweepStroke {
  std::string name;
  SceneRig* rig = nullptr;
  std::function<edit::StrokeLog(double bandScale, std::optional<bool> refine, int smooth)> logFor;
  std::size_t timed = 1;
  std::size_t table1L = 0;
};

struct PlotEntry {
  double ms, error, delta;
  int family, group;
};

enum Family {
  kDefault,
  kPaper,
  kGlobal,
  kFp64,
  kBand,
  kSmooth,
  kThin,
  kSolver,
  kGreedy,
  kFamilies
};
const char* kFamilyNames[kFamilies] = {"editor default (fp32 GPU, local refine)",
                                       "refine off (paper)",
                                       "global refine (round 1)",
                                       "fp64 CPU",
                                       "band x0.5 / x2",
                                       "+ smoothing 2 / 8",
                                       "thinning (k-th, FPS)",
                                       "solver LU / QR / null",
                                       "greedy centres"};

// What a variant's max |Δo| is measured against, both fp64 CPU evaluation
// (EditorSettings::cpuReference): its twin (the same log and solve
// settings), or the dense null-space solve of every extracted point (same
// refine, band ×1, no smoothing).
enum class Reference { Twin, DenseFp64 };

struct SweepVariant {
  std::string name;
  Family family = kDefault;
  double band = 1.0;
  std::optional<bool> refine;  // none: the log's (on)
  int smooth = 0;              // iterations of a smoothing stroke after it (0: none)
  session::EditorSettings settings;
  Reference reference = Reference::Twin;
  bool slowSolver = false;  // a saddle-system solver: O((l+4)^3) unblocked, skipped for large l
};

std::vector<SweepVariant> sweepVariants(std::size_t table1L) {
  std::vector<SweepVariant> v{
      {"default", kDefault, 1.0, {}, 0, {}},
      {"refine-off", kPaper, 1.0, false, 0, {}},
      {"refine-global", kGlobal, 1.0, {}, 0, globalRefinement()},
      {"fp64-cpu", kFp64, 1.0, {}, 0, cpuReference()},
      {"fp64-cpu-refine-off", kFp64, 1.0, false, 0, cpuReference()},
      {"band-x0.5", kBand, 0.5, {}, 0, {}},
      {"band-x2", kBand, 2.0, {}, 0, {}},
      {"smooth-2", kSmooth, 1.0, {}, 2, {}},
      {"smooth-8", kSmooth, 1.0, {}, 8, {}},
  };
  const auto add = [&](std::string name, Family family, std::optional<bool> refine,
                       session::EditorSettings settings, bool slow = false) {
    v.push_back(
        {std::move(name), family, 1.0, refine, 0, std::move(settings), Reference::DenseFp64, slow});
  };
  for (std::size_t k : {2u, 4u})
    add("every-" + std::to_string(k), kThin, {}, thinned(thinEvery(k)));
  for (int pct : {25, 50, 100}) {
    add("fps-" + std::to_string(pct) + "%", kThin, {}, thinned(thinFarthest(pct / 100.0)));
    add("fps-" + std::to_string(pct) + "%-refine-off", kThin, false,
        thinned(thinFarthest(pct / 100.0)));
  }
  if (table1L > 0) {
    add("fps-l" + std::to_string(table1L), kThin, {}, thinned(thinFarthestTo(table1L)));
    add("fps-l" + std::to_string(table1L) + "-refine-off", kThin, false,
        thinned(thinFarthestTo(table1L)));
  }
  add("null-space", kSolver, {}, denseAlways(edit::RbfSolver::NullSpace));
  add("col-piv-qr", kSolver, {}, denseAlways(edit::RbfSolver::ColPivQR), true);
  add("full-piv-lu", kSolver, {}, denseAlways(edit::RbfSolver::FullPivLU), true);
  add("greedy-1e-3", kGreedy, {}, greedyAlways(1e-3));
  add("greedy-1e-4", kGreedy, {}, greedyAlways(1e-4));
  return v;
}

void sweep(gpu::Context& context, const SweepStroke& st, const Settings& s, Results& results,
           std::vector<PlotEntry>& plot, int group) {
  const auto caseOf = [&](const SweepVariant& v) {
    StrokeCase c;
    c.section = "variants";
    c.caseName = st.name;
    c.variant = v.name;
    c.rig = st.rig;
    c.log = st.logFor(v.band, v.refine, v.smooth);
    c.timed = st.timed;
    c.extra = v.smooth > 0 ? 1 : 0;
    c.settings = v.settings;
    return c;
  };
  std::map<std::string, std::vector<float>> references;
  const auto referenceFor = [&](const SweepVariant& v) -> const std::vector<float>& {
    SweepVariant r = v;
    if (v.reference == Reference::DenseFp64) {
      r.band = 1.0;
      r.smooth = 0;
      r.settings = denseAlways();
    }
    r.settings.cpuReference = true;
    const std::string key = std::string(v.reference == Reference::Twin ? "twin" : "dense") + "/" +
                            std::to_string(r.band) + "/" + (r.refine.value_or(true) ? "1" : "0") +
                            "/" + std::to_string(r.smooth);
    auto it = references.find(key);
    if (it == references.end())
      it = references.emplace(key, offsetsAfter(context, caseOf(r))).first;
    return it->second;
  };
  std::size_t extracted = 0;  // of the default variant
  for (const SweepVariant& v : sweepVariants(st.table1L)) {
    if (v.slowSolver && extracted > 1500) continue;
    const std::vector<float>& reference = referenceFor(v);
    Measured m = measure(context, caseOf(v), s.reps, s.budgetMs, true);
    if (v.family == kDefault) extracted = m.record.constraintsExtracted;
    m.row.maxDeltaO = maxAbsDiff(m.offsets, reference);
    results.add(m.row);
    plot.push_back({m.row.ms.total, m.row.regionError, m.row.maxDeltaO, v.family, group});
  }
}

// ---- sections ------------------------------------------------------------------

// The editor's GPU pass against a plain two-thread C++ loop over the same fp32 sum.
void sectionLoop(gpu::Context& context, GpuEvaluator& gpu, const Settings& s, Results& results) {
  printHeader(
      "RBF sum: rbf_eval.comp vs a two-thread C++ loop (fp32, same points and centres); target "
      "<= 3x");
  std::printf("%-16s %10s %12s %12s %12s %8s %10s %12s %8s\n", "points x centres", "loop 2t ms",
              "gpu pass ms", "gpu+upload", "as editor", "ratio", "max|diff|", "ssbo pass", "ratio");
  const std::pair<std::size_t, std::size_t> sizes[] = {
      {2011, 68}, {8001, 114}, {31921, 311}, {22318, 2940}, {128000, 1000}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (const auto& [np, nc] : sizes) {
    std::vector<glm::vec3> points(np);
    for (auto& p : points) p = glm::vec3(u(rng), u(rng), u(rng));
    std::vector<glm::vec4> centres(nc);
    for (auto& c : centres) c = glm::vec4(u(rng), u(rng), u(rng), 0.01f * u(rng));
    std::vector<float> loopOut(np);
    std::vector<glm::uvec2> targets(np);
    for (std::size_t i = 0; i < np; ++i)
      targets[i] = glm::uvec2(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i));
    const auto bytes = [](std::size_t b) { return std::max<VkDeviceSize>(b, 16); };
    gpu::Buffer pos(context, bytes(12 * np), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "points");
    pos.write(points.data(), 12 * np);
    gpu::Buffer tb(context, bytes(8 * np), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "targets");
    tb.write(targets.data(), 8 * np);
    gpu::Buffer cb(context, bytes(16 * nc), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "centres");
    cb.write(centres.data(), 16 * nc);
    gpu::Buffer out(context, bytes(4 * np), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "out");
    edit::RbfFit fit;  // the same sum as a fit (centre 0, no tail) for the editor's path
    for (const glm::vec4& c : centres) {
      fit.centres.emplace_back(c.x, c.y, c.z);
      fit.weights.push_back(c.w);
    }
    const session::RbfCentres uploaded = gpu.pass().upload(fit);
    const auto n32 = static_cast<std::uint32_t>(np);
    std::vector<double> tLoop, tPass, tUpload, tEditor, tSsbo;
    const std::size_t reps = s.reps;
    double diff = 0.0;
    const auto res = out.as<float>();
    const auto check = [&] {
      for (std::size_t i = 0; i < np; ++i)
        diff = std::max(diff, double(std::abs(res[i] - loopOut[i])));
    };
    for (std::size_t r = 0; r <= reps; ++r) {
      auto t = Clock::now();
      cpuSumFp32(points, centres, loopOut, 2);
      const double loopMs = msSince(t);
      t = Clock::now();
      gpu.dispatch(pos, tb, uploaded, out, glm::mat4(1.0f), n32);
      const double passMs = msSince(t);
      if (r == 0) check();
      t = Clock::now();
      gpu.dispatch(pos, tb, gpu.pass().upload(fit), out, glm::mat4(1.0f), n32);
      const double uploadMs = msSince(t);
      t = Clock::now();
      gpu.dispatchSsbo(pos, tb, cb, out, glm::mat4(1.0f), glm::vec4(0.0f), n32,
                       static_cast<std::uint32_t>(nc));
      const double ssboMs = msSince(t);
      if (r == 0) check();
      t = Clock::now();
      gpu.evaluate(pos, glm::dmat4(1.0), fit, targets, out);
      const double editorMs = msSince(t);
      if (r == 0) continue;  // warm-up
      tLoop.push_back(loopMs);
      tPass.push_back(passMs);
      tUpload.push_back(uploadMs);
      tSsbo.push_back(ssboMs);
      tEditor.push_back(editorMs);
    }
    check();
    const double loop = median(tLoop), pass = median(tPass), ssbo = median(tSsbo);
    std::printf("%7zu x %-6zu %10.3f %12.3f %12.3f %12.3f %7.2fx %10.1e %12.3f %7.2fx\n", np, nc,
                loop, pass, median(tUpload), median(tEditor), pass / loop, diff, ssbo, ssbo / loop);
    Row row;
    row.section = "loop";
    row.caseName = std::to_string(np) + "x" + std::to_string(nc);
    row.reps = reps;
    row.dVertices = np;
    row.centres = nc;
    row.path = "loop";
    row.variant = "cpu-2-threads";
    row.ms.evaluation = row.ms.total = loop;
    if (results.csv) results.csv->write(row);
    row.path = "gpu";
    row.variant = "rbf_eval-pass";
    row.ms.evaluation = row.ms.total = pass;
    if (results.csv) results.csv->write(row);
    row.variant = "rbf_eval-as-editor";
    row.ms.evaluation = row.ms.total = median(tEditor);
    if (results.csv) results.csv->write(row);
    row.variant = "rbf_eval_ssbo-pass";
    row.ms.evaluation = row.ms.total = ssbo;
    if (results.csv) results.csv->write(row);
  }
}

void sectionTable1(gpu::Context& context, SceneRig& sphere, const std::string& mesh,
                   const std::vector<SyntheticStroke>& strokes, const Settings& s,
                   Results& results) {
  printHeader(
      "Table 1 sizes, light brush, end to end (" + mesh +
      ", N = " + std::to_string(sphere.vertexCount()) +
      " glTF vertices); targets: the paper's 1 / 2 / 5 ms, refined (default) 3 / 10 / 50 ms");
  printRowHeader();
  const double targets[] = {1.0, 2.0, 5.0};
  std::vector<std::string> summary;
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    const SyntheticStroke& st = strokes[k];
    if (st.name.find(s.filter) == std::string::npos) continue;
    const std::string thin = "fps-l" + std::to_string(st.table1L);
    struct Variant {
      std::string name;
      std::optional<bool> refine;
      session::EditorSettings settings;
    };
    std::vector<Variant> variants{{"default", {}, {}},
                                  {"no-correction", {}, withoutCorrection()},
                                  {"refine-off", false, {}},
                                  {"refine-global", {}, globalRefinement()},
                                  {"fp64-cpu", {}, cpuReference()}};
    if (st.table1L > 0) {
      variants.push_back({thin, {}, thinned(thinFarthestTo(st.table1L))});
      variants.push_back({thin + "-refine-off", false, thinned(thinFarthestTo(st.table1L))});
    }
    std::map<std::string, Row> rows;
    for (const Variant& v : variants) {
      if (!s.variant.empty() && v.name != s.variant) continue;
      const Row row = measure(context,
                              syntheticCase("table1", mesh + "/" + st.name, v.name, sphere, st,
                                            v.refine, v.settings),
                              s.reps, s.budgetMs)
                          .row;
      results.add(row);
      rows[v.name] = row;
    }
    const double target = targets[std::min<std::size_t>(k, 2)];
    const auto total = [&](const std::string& name) {
      return rows.count(name) ? rows[name].ms.total : -1.0;
    };
    char line[512];
    if (!s.variant.empty()) {
      // one variant measured (--variant): the others have no figure to print
      if (!rows.count(s.variant)) continue;
      const Row& only = rows[s.variant];
      std::snprintf(line, sizeof line,
                    "  |D| %zu, l %zu extracted (paper %zu): target %.0f ms; %s %.1f ms (%.1fx)",
                    only.dVertices, only.extracted, st.table1L, target, s.variant.c_str(),
                    only.ms.total, only.ms.total / target);
      summary.push_back(line);
      continue;
    }
    std::snprintf(line, sizeof line,
                  "  |D| %zu, l %zu extracted (paper %zu): target %.0f ms; editor default %.1f ms "
                  "(%.0fx), refine-global %.1f ms, refine-off %.1f ms (%.0fx); thinned to l = %zu: "
                  "%.1f ms refined, "
                  "%.1f ms refine-off (%.1fx, region error %.3f)",
                  rows["default"].dVertices, rows["default"].extracted, st.table1L, target,
                  total("default"), total("default") / target, total("refine-global"),
                  total("refine-off"), total("refine-off") / target, st.table1L, total(thin),
                  total(thin + "-refine-off"), total(thin + "-refine-off") / target,
                  rows.count(thin + "-refine-off") ? rows[thin + "-refine-off"].regionError : -1.0);
    summary.push_back(line);
  }
  std::printf("\nagainst the targets:\n");
  for (const std::string& line : summary) std::printf("%s\n", line.c_str());
}

void sectionFull(gpu::Context& context, SceneRig& sphere, const SyntheticStroke& st,
                 const Settings& s, Results& results) {
  printHeader(
      "Full-fidelity stroke (|D| ~ 22k, l ~ 2,900): targets <= 35 ms refine off, <= 60 ms refined; "
      "residual <= 1e-3, "
      "region error within 0.005 of the dense solve");
  std::printf(
      "stroke: %zu samples along a meridian, radius %.4f = band, |D| %zu, l %zu extracted\n",
      st.placement.samples.size(), st.placement.radius, st.placement.dVertices,
      st.placement.extracted);
  printRowHeader();
  for (bool refine : {true, false}) {
    const std::string suffix = refine ? "" : "-refine-off";
    const std::optional<bool> r = refine ? std::nullopt : std::optional<bool>{false};
    // the dense solve of every point first: the others' max |Δo| is against it
    const Measured dense = measure(
        context,
        syntheticCase("full", st.name, "dense-null-space" + suffix, sphere, st, r, denseAlways()),
        s.reps, s.budgetMs, true);
    results.add(dense.row);
    const std::pair<std::string, session::EditorSettings> variants[] = {
        {refine ? "default" : "refine-off", {}},  // greedy 1e-3 above 256 points
        {"greedy-1e-4" + suffix, greedyAlways(1e-4)},
        {refine ? "refine-global" : "", globalRefinement()}};
    for (const auto& [name, settings] : variants) {
      if (name.empty()) continue;  // global refinement only where refinement runs
      Measured m = measure(context, syntheticCase("full", st.name, name, sphere, st, r, settings),
                           s.reps, s.budgetMs, true);
      m.row.maxDeltaO = maxAbsDiff(m.offsets, dense.offsets);
      results.add(m.row);
      std::printf("   -> %s: region error %+.4f vs dense, residual %.1e (target 1e-3), %s\n",
                  name.c_str(), m.row.regionError - dense.row.regionError, m.row.residual,
                  m.row.method.c_str());
    }
  }
}

void sectionScaling(gpu::Context& context, const Settings& s, Results& results) {
  std::vector<std::size_t> ns{30'000, 100'000, 300'000, 1'000'000};
  if (s.quick) ns.pop_back();
  const std::string variants[] = {"refine-off", "default"};
  const auto refineOf = [](const std::string& v) {
    return v == "default" ? std::nullopt : std::optional<bool>{false};
  };

  // (a) flat in N: a region on a base sphere, bit-identical on meshes padded
  // with a disconnected second sphere up to N vertices.
  printHeader(
      "Scaling in N: the same stroke region (base sphere + a disconnected padding "
      "sphere up to N vertices), editor end to end; target: N = 1M costs <= 1.5x N = 30k");
  printRowHeader();
  struct Flat {
    std::size_t d, base;
  };
  const Flat flats[] = {{2'000, 30'000}, {8'000, 30'000}, {32'000, 100'000}};
  std::map<std::tuple<std::string, std::size_t, std::size_t>, Row> flat;
  for (const Flat& fl : flats) {
    const scene::Scene baseScene = sphereScene(fl.base);
    SyntheticStroke st;
    {
      SceneRig base(context, baseScene);
      StrokeSizer sizer(context, base);
      st.placement = placeStroke(sizer, fl.d, 2.0, kStrokeTerm);
    }
    std::vector<std::unique_ptr<SceneRig>> rigs;
    for (std::size_t n : ns)
      if (n >= fl.base)
        rigs.push_back(std::make_unique<SceneRig>(
            context, padScene(baseScene, n, glm::vec3(0.0f, 0.0f, 10.0f))));
    for (const std::string& v : variants) {
      std::vector<StrokeCase> cases;
      for (const auto& rig : rigs)
        cases.push_back(syntheticCase("scaling",
                                      "D" + std::to_string(fl.d / 1000) + "k/N" +
                                          std::to_string(rig->vertexCount() / 1000) + "k",
                                      v, *rig, st, refineOf(v)));
      const std::vector<Row> rows = measureInterleaved(context, cases, s.reps, s.budgetMs);
      std::size_t i = 0;
      for (std::size_t n : ns) {
        if (n < fl.base) continue;
        results.add(rows[i]);
        flat[{v, fl.d, n}] = rows[i++];
      }
    }
  }
  for (const std::string& v : variants) {
    std::printf("\n%s: median total ms, x = ratio to the smallest N of the row\n%-8s", v.c_str(),
                "|D| \\ N");
    for (std::size_t n : ns) std::printf(" %16zu", n);
    std::printf("\n");
    for (const Flat& fl : flats) {
      std::printf("%-8zu", fl.d);
      double first = -1.0;
      for (std::size_t n : ns) {
        const auto it = flat.find({v, fl.d, n});
        if (it == flat.end()) {
          std::printf(" %16s", "-");
          continue;
        }
        if (first < 0.0) first = it->second.ms.total;
        char cell[64];
        std::snprintf(cell, sizeof cell, "%.1f (x%.2f)", it->second.ms.total,
                      it->second.ms.total / first);
        std::printf(" %16s", cell);
      }
      std::printf("\n");
    }
  }

  // (b) growth with |D| (and l) on the largest mesh
  const std::size_t bigN = ns.back();
  printHeader("Scaling in |D|: strokes on a sphere of N = " + std::to_string(bigN) +
              " vertices, editor end to end");
  printRowHeader();
  SceneRig sphere(context, sphereScene(bigN));
  const std::size_t n = sphere.vertexCount();
  std::vector<std::pair<std::size_t, SyntheticStroke>> strokes;  // (nominal |D|, stroke)
  {
    StrokeSizer sizer(context, sphere);
    for (std::size_t d :
         {std::size_t{2'000}, std::size_t{8'000}, std::size_t{32'000}, std::size_t{128'000}}) {
      if (double(d) > 0.35 * double(n)) continue;
      SyntheticStroke st;
      st.name = "N" + std::to_string(n / 1000) + "k/D" + std::to_string(d / 1000) + "k";
      st.placement = placeStroke(sizer, d, 2.0, kStrokeTerm);
      strokes.emplace_back(d, std::move(st));
    }
  }
  std::vector<Row> refineOff;
  for (const auto& [d, st] : strokes) {
    for (const std::string& v : variants) {
      const Row row =
          measure(context, syntheticCase("scaling", st.name, v, sphere, st, refineOf(v)), s.reps,
                  s.budgetMs)
              .row;
      results.add(row);
      if (v == "refine-off") refineOff.push_back(row);
    }
  }
  std::printf("\n%8s %8s %8s %12s %12s %12s %14s\n", "|D|", "l", "w", "|D|*w", "total ms",
              "solve ms", "foot+constr ms");
  for (const Row& r : refineOff)
    std::printf("%8zu %8zu %8zu %12zu %12.1f %12.1f %14.1f   (refine-off)\n", r.dVertices,
                r.extracted, r.centres, r.dVertices * r.centres, r.ms.total, r.ms.solve,
                r.ms.footprint + r.ms.constraints);
}

// ---- large strokes on dense busts -------------------------------------------

// The vertex of instance 0 most lit by the header's light (rest pose): the
// warm-up stroke, a small dark stroke there, always has a boundary.
std::uint32_t mostLitVertex(const scene::Scene& scene, const edit::StrokeLog& header) {
  const scene::Primitive& prim = scene.primitive(scene.instances.at(0));
  const glm::dvec3 toLight = -glm::normalize(header.lights->at(0).value);
  std::uint32_t best = 0;
  for (std::size_t v = 1; v < prim.normals.size(); ++v)
    if (glm::dot(glm::dvec3(prim.normals[v]), toLight) >
        glm::dot(glm::dvec3(prim.normals[best]), toLight))
      best = static_cast<std::uint32_t>(v);
  return best;
}

struct BustStroke {
  edit::StrokeLog log;  // the warm-up stroke (frame 0), then the measured one (frame 0)
  std::size_t dVertices = 0, extracted = 0;
};

// The broad light stroke along the case's path whose D holds about
// `targetD` welded vertices (band = radius), after a small warm-up stroke.
BustStroke placeBustStroke(gpu::Context& context, SceneRig& rig, const BustCase& c,
                           std::size_t targetD = kBustStrokeD) {
  // world points, which the editor snaps to the surface of the stroke's
  // frame through that frame's BVH (as screen samples cast rays through it)
  std::vector<edit::Sample> samples;
  for (const glm::dvec3& p : c.path) samples.push_back(edit::WorldPoint{p});
  StrokeSizer sizer(context, rig, c.header);
  std::map<double, std::pair<std::size_t, std::size_t>> trials;
  const double r = searchStrokeRadius(c.radiusGuess, targetD, [&](double radius) {
    const auto rec = sizer.probe(makeStroke(edit::Brush::Light, radius, radius, samples));
    trials[radius] = {rec ? rec->dVertices : 0, rec ? rec->constraintsExtracted : 0};
    return trials[radius].first;
  });
  BustStroke out;
  out.log = c.header;
  edit::Stroke warm = makeStroke(edit::Brush::Dark, 0.1 * c.radiusGuess, 0.1 * c.radiusGuess,
                                 {edit::VertexSample{mostLitVertex(rig.scene, c.header)}});
  out.log.strokes = {warm, makeStroke(edit::Brush::Light, r, r, samples)};
  std::tie(out.dVertices, out.extracted) = trials.at(r);
  return out;
}

// `c`'s measured stroke painted on a frame no stroke was painted on before
// (frames 1, 2, ... in turn; the warm-up stroke is on frame 0): the pose,
// shading terms and BVH of that frame are made for it, as for the first
// stroke an artist paints on a frame. Medians as measure().
Row measureFirstOnFrame(gpu::Context& context, const StrokeCase& c, std::size_t reps, int frames) {
  StrokeTrials trials(context, *c.rig, c.log, c.timed, 0, c.settings);
  std::vector<double> bvh, pose, foot, constr, solve, eval, total, cpu;
  session::StrokeRecord last;
  for (std::size_t r = 0; r <= reps; ++r) {
    edit::Stroke stroke = c.log.strokes[c.timed];
    stroke.frame = 1 + static_cast<int>(r % static_cast<std::size_t>(frames - 1));
    const StrokeTrials::Trial t = trials.run(std::span<const edit::Stroke>(&stroke, 1), false);
    last = t.stroke;
    if (r == 0) continue;  // warm-up (pipelines of a new key)
    bvh.push_back(last.bvhMs);
    pose.push_back(last.poseMs);
    foot.push_back(last.footprintMs);
    constr.push_back(last.constraintsMs);
    solve.push_back(last.solveMs);
    eval.push_back(last.evalMs);
    total.push_back(last.totalMs);
    cpu.push_back(t.cpuMs);
  }
  Row row;
  row.section = c.section;
  row.caseName = c.caseName;
  row.variant = c.variant;
  row.path = "editor";
  row.meshVertices = c.rig->vertexCount();
  row.dVertices = last.dVertices;
  row.cVertices = last.cVertices;
  row.extracted = last.constraintsExtracted;
  row.solved = last.constraintPoints;
  row.centres = last.constraints;
  row.refinePasses = last.refinePasses;
  row.reps = reps;
  row.ms.bvh = median(bvh);
  row.ms.pose = median(pose);
  row.ms.footprint = median(foot);
  row.ms.constraints = median(constr);
  row.ms.solve = median(solve);
  row.ms.evaluation = median(eval);
  row.ms.total = median(total);
  row.ms.cpu = median(cpu);
  row.residual = last.residual;
  row.fracCOk = last.fracCOk;
  row.regionError = last.regionError;
  row.method = last.solver;
  return row;
}

void sectionBust(gpu::Context& context, const Settings& s, Results& results) {
  printHeader(
      "Large strokes on dense busts (a broad light stroke, |D| ~ 22k): warm (the frame posed "
      "and indexed by an earlier stroke) and first on its frame (pose, terms and BVH made for "
      "it); static and bent (a two-joint skin, every frame deforms); target: first stroke on "
      "its frame <= 30 ms, of it pose + BVH <= 5 ms, region error 0");
  printRowHeader();
  for (const BustCase& bc : bustCases(LOCSHADE_SOURCE_DIR, s.bust)) {
    if (bc.name.find(s.filter) == std::string::npos) continue;
    SceneRig still(context, bc.scene);
    SceneRig bent(context, bentScene(bc.scene, kBustFrames, 24.0));
    const BustStroke st = placeBustStroke(context, still, bc);
    std::printf("%s: %zu glTF vertices, stroke radius %.4g = band, |D| %zu, l %zu extracted\n",
                bc.name.c_str(), still.vertexCount(), st.log.strokes[1].radius, st.dVertices,
                st.extracted);
    const auto caseOn = [&](SceneRig& rig, const std::string& name, const std::string& variant,
                            std::optional<bool> refine, session::EditorSettings settings) {
      StrokeCase c;
      c.section = "bust";
      c.caseName = bc.name + "/" + name;
      c.variant = variant;
      c.rig = &rig;
      c.log = st.log;
      c.log.strokes[1].refine = refine;
      c.timed = 1;
      c.settings = std::move(settings);
      return c;
    };
    const auto wanted = [&](const std::string& v) { return s.variant.empty() || s.variant == v; };
    for (const auto& [rig, name] : {std::pair<SceneRig*, const char*>{&still, "static"},
                                    std::pair<SceneRig*, const char*>{&bent, "bent"}}) {
      if (!wanted("first-on-frame")) continue;
      results.add(measureFirstOnFrame(context, caseOn(*rig, name, "first-on-frame", {}, {}), s.reps,
                                      kBustFrames));
    }
    Measured reference;
    if (wanted("fp64-cpu") || wanted("default")) {
      reference = measure(context, caseOn(still, "static", "fp64-cpu", {}, cpuReference()), 1,
                          s.budgetMs, true);
      results.add(reference.row);
    }
    const std::tuple<std::string, std::optional<bool>, session::EditorSettings> variants[] = {
        {"default", {}, {}}, {"no-correction", {}, withoutCorrection()}, {"refine-off", false, {}}};
    for (const auto& [variant, refine, settings] : variants) {
      if (!wanted(variant)) continue;
      Measured m = measure(context, caseOn(still, "static", variant, refine, settings), s.reps,
                           s.budgetMs, true);
      if (variant == "default") m.row.maxDeltaO = maxAbsDiff(m.offsets, reference.offsets);
      results.add(m.row);
    }
  }
}

// ---- cost curves ------------------------------------------------------------

// Large enough for |D| = 128k at most a third of the mesh (a stroke cannot
// cover more of a sphere's lit side and still have a shade boundary).
constexpr std::size_t kCurveVertices = 400'000;
constexpr std::size_t kCurveDs[] = {1'000, 2'000, 4'000, 8'000, 16'000, 32'000, 64'000, 128'000};

// What the stroke's evaluation pass (rbf_eval.comp) must move at least, per
// vertex of D: its target pair (8 B) and posed position (12 B) read, its
// offset (4 B) written.
constexpr double kEvalBytesPerVertex = 24.0;

void plotCurves(const Settings& s, const std::vector<Row>& sphere, const std::vector<Row>& bust,
                const Bandwidth& bw, const std::string& bustName) {
  PlotSpec spec;
  spec.title = "Stroke cost against |D| (default mode, warm frame, medians)";
  spec.xLabel = "|D| (welded vertices of the stroke region)";
  spec.lines = PlotLines::SeriesByX;
  spec.series = {"sphere: total",      "sphere: solve",      "sphere: evaluation",
                 bustName + ": total", bustName + ": solve", bustName + ": evaluation",
                 "evaluation floor",   "sphere: w",          bustName + ": w",
                 "sphere: l",          bustName + ": l"};
  PlotPanel ms{"ms per stroke (floor: memory bandwidth)", 1e-3, {}},
      centres{"constraint points l, RBF centres w", 1.0, {}};
  const auto add = [&](const std::vector<Row>& rows, int first) {
    const bool isSphere = first == 0;
    for (const Row& r : rows) {
      const double d = double(r.dVertices);
      ms.points.push_back({d, r.ms.total, first});
      ms.points.push_back({d, r.ms.solve, first + 1});
      ms.points.push_back({d, r.ms.evaluation, first + 2});
      ms.points.push_back({d, bw.floorMs(kEvalBytesPerVertex * d), 6});
      centres.points.push_back({d, double(r.centres), isSphere ? 7 : 8});
      centres.points.push_back({d, double(r.extracted), isSphere ? 9 : 10});
    }
  };
  add(sphere, 0);
  add(bust, 3);
  spec.panels = {ms, centres};
  std::string error;
  if (!writePlot(s.curvePlot, spec, error))
    std::cout << "curve plot not written: " << error << "\n";
  else
    std::cout << "curve plot: " << s.curvePlot << "\n";
}

void printCurveTable(const std::string& mesh, const std::vector<Row>& rows, const Bandwidth& bw) {
  std::printf(
      "\n%s: median ms; kernel/us: RBF kernel evaluations (|D| x w) per microsecond of "
      "evaluation; floor: the evaluation pass's bytes at %.1f GB/s\n",
      mesh.c_str(), bw.gbPerS());
  std::printf("%8s %7s %6s %8s %8s %8s %8s %8s %9s %9s\n", "|D|", "l", "w", "total", "foot",
              "constr", "solve", "eval", "kernel/us", "floor ms");
  for (const Row& r : rows)
    std::printf(
        "%8zu %7zu %6zu %8.2f %8.2f %8.2f %8.2f %8.2f %9.1f %9.4f\n", r.dVertices, r.extracted,
        r.centres, r.ms.total, r.ms.footprint, r.ms.constraints, r.ms.solve, r.ms.evaluation,
        r.ms.evaluation > 0.0 ? double(r.dVertices) * double(r.centres) / (r.ms.evaluation * 1e3)
                              : 0.0,
        bw.floorMs(kEvalBytesPerVertex * double(r.dVertices)));
}

// Stroke cost against |D| from 1k to 128k, default mode, each stroke on a
// frame an earlier stroke posed: on a sphere and on LeePerrySmith subdivided
// to the same size (its normals are a scan's: more centres per |D|), beside
// the memory-bandwidth floor of the evaluation pass. Prints the tables and
// writes the plot (--curve-plot).
void sectionCurves(gpu::Context& context, const Settings& s, Results& results) {
  const Bandwidth bw = measureBandwidth();
  printHeader(
      "Cost curves: stroke cost against |D| (1k-128k), default mode, on a sphere and a "
      "subdivided bust of >= " +
      std::to_string(kCurveVertices) + " vertices; host memory bandwidth " + fmt(bw.gbPerS(), 1) +
      " GB/s (memcpy, " + std::to_string(bw.threads) + " threads, best of 5)");
  printRowHeader();
  std::vector<Row> sphereRows, bustRows;
  {
    SceneRig sphere(context, sphereScene(kCurveVertices));
    std::vector<SyntheticStroke> strokes;
    {
      StrokeSizer sizer(context, sphere);
      for (std::size_t d : kCurveDs) {
        SyntheticStroke st;
        st.name = "sphere/D" + std::to_string(d / 1000) + "k";
        st.placement = placeStroke(sizer, d, 2.0, kStrokeTerm);
        strokes.push_back(std::move(st));
      }
    }
    for (const SyntheticStroke& st : strokes) {
      const Row row = measure(context, syntheticCase("curves", st.name, "default", sphere, st),
                              s.reps, s.budgetMs)
                          .row;
      results.add(row);
      sphereRows.push_back(row);
    }
  }
  const BustCase bc = leeBust(LOCSHADE_SOURCE_DIR, kCurveVertices, "lee-x64");
  {
    SceneRig bust(context, bc.scene);
    for (std::size_t d : kCurveDs) {
      const BustStroke st = placeBustStroke(context, bust, bc, d);
      StrokeCase c;
      c.section = "curves";
      c.caseName = bc.name + "/D" + std::to_string(d / 1000) + "k";
      c.variant = "default";
      c.rig = &bust;
      c.log = st.log;
      c.timed = 1;
      const Row row = measure(context, c, s.reps, s.budgetMs).row;
      results.add(row);
      bustRows.push_back(row);
    }
    printCurveTable("sphere (" + std::to_string(kCurveVertices) + " vertices)", sphereRows, bw);
    printCurveTable(bc.name + " (" + std::to_string(bust.vertexCount()) + " glTF vertices)",
                    bustRows, bw);
  }
  plotCurves(s, sphereRows, bustRows, bw, bc.name);
}

std::vector<SweepStroke> sampleStrokes(std::vector<std::unique_ptr<SceneRig>>& rigs,
                                       gpu::Context& context) {
  const fs::path root = LOCSHADE_SOURCE_DIR;
  const std::pair<const char*, const char*> logs[] = {
      {"lee-shade-below-eye.json", "LeePerrySmith/LeePerrySmith.glb"},
      {"lee-remove-dark.json", "LeePerrySmith/LeePerrySmith.glb"},
      {"lee-light-region.json", "LeePerrySmith/LeePerrySmith.glb"},
      {"lee-smooth-boundary.json", "LeePerrySmith/LeePerrySmith.glb"},
      {"cesiumman-animated.json", "CesiumMan/CesiumMan.gltf"}};
  std::map<std::string, SceneRig*> byAsset;
  std::vector<SweepStroke> out;
  for (const auto& [logName, asset] : logs) {
    const fs::path logPath = root / "strokes" / logName;
    const fs::path assetPath = root / "assets" / asset;
    if (!fs::exists(logPath) || !fs::exists(assetPath)) continue;
    if (!byAsset.count(asset)) {
      rigs.push_back(std::make_unique<SceneRig>(context, scene::load(assetPath)));
      byAsset[asset] = rigs.back().get();
    }
    const edit::StrokeLog log = edit::loadStrokeLog(logPath);
    for (std::size_t i = 0; i < log.strokes.size(); ++i) {
      if (!edit::isBoundary(log.strokes[i].brush)) continue;
      SweepStroke st;
      st.name = fs::path(logName).stem().string() + "[" + std::to_string(i) + "]";
      st.rig = byAsset[asset];
      st.timed = i;
      st.logFor = [log, i](double band, std::optional<bool> refine, int smooth) {
        edit::StrokeLog l = log;
        l.strokes.resize(i + 1);
        edit::Stroke& s = l.strokes[i];
        s.band *= band;
        if (refine) s.refine = refine;
        if (smooth > 0) {
          edit::Stroke sm = s;
          sm.brush = edit::Brush::Smooth;
          sm.band = 0.0;
          sm.refine.reset();
          sm.strength = 0.5;
          sm.iterations = smooth;
          l.strokes.push_back(sm);
        }
        return l;
      };
      out.push_back(std::move(st));
    }
  }
  return out;
}

void sectionVariants(gpu::Context& context, SceneRig* sphere,
                     const std::vector<SyntheticStroke>& table1, const Settings& s,
                     Results& results) {
  printHeader(
      "Run time against error: variants per stroke (errors: region error; max |do| "
      "against the fp64 twin (editor settings) or the fp64 dense solve (solver and thinning))");
  printRowHeader();
  std::vector<std::unique_ptr<SceneRig>> rigs;
  std::vector<SweepStroke> strokes = sampleStrokes(rigs, context);
  for (const SyntheticStroke& st : table1) {
    // the 25 variants of a 32k-vertex stroke would take an hour: Table 1 has its main ones
    if (st.placement.dVertices > 10'000) continue;
    SweepStroke sw;
    sw.name = "sphere/" + st.name;
    sw.rig = sphere;
    sw.timed = 1;
    sw.table1L = st.table1L;
    sw.logFor = [&st](double band, std::optional<bool> refine, int smooth) {
      return st.log(band, refine, smooth);
    };
    strokes.push_back(std::move(sw));
  }
  std::vector<PlotEntry> plot;
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    if (strokes[i].name.find(s.filter) == std::string::npos) continue;
    try {
      sweep(context, strokes[i], s, results, plot, int(i));
    } catch (const Error& e) {
      std::cout << strokes[i].name << ": skipped: " << e.what() << "\n";
    }
  }
  PlotSpec spec;
  spec.title =
      "locshade boundary strokes on lavapipe: median time vs error "
      "(lines: Pareto front of each stroke)";
  spec.xLabel = "median stroke time, ms";
  PlotPanel region{"region error", 1e-4, {}};
  PlotPanel delta{"max |delta o| vs fp64 reference", 1e-7, {}};
  for (const PlotEntry& p : plot) {
    region.points.push_back({p.ms, p.error, p.family, p.group});
    delta.points.push_back({p.ms, p.delta, p.family, p.group});
  }
  spec.panels = {region, delta};
  for (const char* name : kFamilyNames) spec.series.push_back(name);
  std::string error;
  if (!writePlot(s.plot, spec, error))
    std::cerr << "plot: " << error << "\n";
  else
    std::cout << "plot: " << s.plot << "\n";
}

int run(const Settings& s) {
  // as locshade-replay (steadier llvmpipe timings). Setting it freezes glibc's
  // mmap threshold at 128 KiB, so every large Eigen matrix of a solve is a
  // fresh mmap whose pages fault in; "tuned" raises that threshold too.
  if (s.malloc == "cli") {
    mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
    mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  }
  gpu::ContextOptions co;
  co.deviceName = s.device;
  gpu::Context context(co);
  std::cout << "device: " << context.info().describe() << "\n"
            << "malloc: "
            << (s.malloc == "cli"
                    ? "M_TRIM_THRESHOLD + M_MMAP_THRESHOLD 256 MiB (as locshade-replay)"
                    : "glibc defaults")
            << "\n";
  std::cout << "every stroke is applied by session::Editor and undone after each run, so each "
               "run starts from the same offsets with its frame posed (as a later stroke of a "
               "session); medians in ms of n = "
            << s.reps << " runs after one warm-up run; fewer where " << s.reps
            << " runs would exceed " << s.budgetMs
            << " ms (n = 3 or 1), and n = 0 where one run exceeds twice that: the warm-up run "
               "is then the only sample\n"
            << "columns (the editor's StrokeRecord): |D| welded vertices of the region; l "
               "constraint points extracted; l' points of the last solve (thinned, refined); w "
               "RBF centres of the final fit; ref refinement passes; resid max constraint "
               "residual (fp64); regerr region error; max|do| against the fp64 reference\n";
  CsvWriter csv(s.csv);
  if (!csv.ok()) throw Error("cannot write " + s.csv);
  Results results;
  results.csv = &csv;

  if (wants(s, "loop")) {
    GpuEvaluator gpu(context);
    sectionLoop(context, gpu, s, results);
  }

  const bool needTable1 = wants(s, "table1") || wants(s, "full") || wants(s, "variants");
  std::unique_ptr<SceneRig> sphere;
  std::vector<SyntheticStroke> table1;
  SyntheticStroke full;
  if (needTable1) {
    sphere = std::make_unique<SceneRig>(context, sphereScene(s.table1Vertices));
    StrokeSizer sizer(context, *sphere);
    const std::pair<std::size_t, std::size_t> sizes[] = {{2011, 68}, {8001, 114}, {31921, 311}};
    for (const auto& [d, l] : sizes) {
      SyntheticStroke st;
      st.name = "D" + std::to_string(d);
      st.placement = placeStroke(sizer, d, 2.0, kStrokeTerm);
      st.table1L = l;
      table1.push_back(std::move(st));
    }
    // full fidelity: a long stroke (arc length `aspect` radii) with l ~ 2,900
    full.name = "full-D22k";
    if (wants(s, "full")) {
      searchFullStrokeAspect([&](double aspect) {
        full.placement = placeStroke(sizer, kFullStrokeD, aspect, kStrokeTerm);
        return full.placement.extracted;
      });
    }
  }
  if (wants(s, "table1")) sectionTable1(context, *sphere, "sphere", table1, s, results);
  if (wants(s, "full")) sectionFull(context, *sphere, full, s, results);
  if (wants(s, "scaling")) sectionScaling(context, s, results);
  if (wants(s, "bust")) sectionBust(context, s, results);
  if (wants(s, "variants")) sectionVariants(context, sphere.get(), table1, s, results);
  if (wants(s, "curves")) sectionCurves(context, s, results);
  std::cout << "csv: " << s.csv << "\n";
  return 0;
}

}  // namespace
}  // namespace locshade::bench

int main(int argc, char** argv) {
  locshade::bench::Settings s;
  CLI::App app{"locshade-bench-strokes: per-stroke latency and error of the boundary brushes"};
  app.add_option("--reps", s.reps, "timed repetitions after one warm-up (median reported)");
  app.add_option("--csv", s.csv, "CSV output path");
  app.add_option("--plot", s.plot, "PNG output path (time against region error)");
  app.add_option("--sections", s.sections,
                 "comma list of loop,table1,full,bust,scaling,variants,curves, or all "
                 "(curves: the |D| sweep, not in the default list: ~10 min)");
  app.add_option("--curve-plot", s.curvePlot, "PNG output path of the curves section");
  app.add_option("--bust", s.bust,
                 "the nefertiti bust .glb for the bust section (skipped when "
                 "missing; the section's lee-x4 bust is built from assets/)");
  app.add_option("--table1-vertices", s.table1Vertices, "sphere size for the Table 1 strokes");
  app.add_option("--budget-ms", s.budgetMs, "per measurement; fewer repetitions above it");
  app.add_option("--device", s.device, "Vulkan device name substring");
  app.add_option("--filter", s.filter,
                 "only strokes whose name contains this (table1, bust, variants)");
  app.add_option("--variant", s.variant,
                 "table1 and bust: only this variant (default, refine-off, first-on-frame, ...)");
  app.add_option("--malloc", s.malloc,
                 "cli: glibc settings of locshade-replay (trim and mmap thresholds 256 MiB); "
                 "default: glibc's own")
      ->check(CLI::IsMember({"cli", "default"}));
  app.add_flag("--quick", s.quick, "5 repetitions, no 1M-vertex mesh");
  CLI11_PARSE(app, argc, argv);
  if (s.quick) s.reps = std::min<std::size_t>(s.reps, 5);
  try {
    return locshade::bench::run(s);
  } catch (const std::exception& e) {
    std::cerr << "locshade-bench-strokes: " << e.what() << "\n";
    return 1;
  }
}
