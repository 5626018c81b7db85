// locshade-bench-strokes: per-stroke latency of the boundary brushes, end to
// end through session::Editor (samples in, new offsets resident on the GPU)
// and phase by phase through the editing library's pieces, on generated
// meshes and the sample strokes. Prints tables of medians, writes a CSV and
// a PNG of run time against region error. A benchmark, never a test.
#include <malloc.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.h"
#include "bench_meshes.h"
#include "bench_pipeline.h"
#include "bench_plot.h"
#include "edit/stroke_log.h"
#include "error.h"
#include "mesh/bvh.h"
#include "scene/load.h"
#include "session/editor.h"
#include "session/shot.h"

namespace locshade::bench {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Settings {
  std::size_t reps = 15;
  std::string csv = "bench-strokes.csv";
  std::string plot = "bench-strokes.png";
  std::string sections = "loop,table1,full,scaling,variants";
  std::size_t table1Vertices = 300'000;
  bool quick = false;
  double budgetMs = 4000.0;    // per measurement: fewer repetitions above it
  std::string filter;          // only strokes whose name contains it
  std::string malloc = "cli";  // cli: as locshade-replay; default: glibc defaults
  std::string device;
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

// ---- tables -----------------------------------------------------------------

void printHeader(const std::string& title) {
  std::cout << "\n== " << title << " ==\n";
}

void printRowHeader() {
  std::printf("%-26s %-22s %-6s %7s %5s %5s %4s %3s %6s %7s %7s %7s %7s %7s %7s %8s %8s %7s %8s\n",
              "case", "variant", "path", "|D|", "l", "w", "ref", "n", "pose", "foot", "constr",
              "solve", "eval", "smooth", "xfer", "total", "resid", "regerr", "max|do|");
}

void printRow(const Row& r) {
  std::printf(
      "%-26s %-22s %-6s %7zu %5s %5zu %4zu %3zu %6s %7s %7s %7s %7s %7s %7s %8s %8s %7s %8s\n",
      r.caseName.c_str(), r.variant.c_str(), r.path.c_str(), r.dVertices,
      r.extracted ? std::to_string(r.extracted).c_str() : "-", r.centres, r.refinePasses, r.reps,
      r.path == "editor" ? fmt(r.poseMs).c_str() : "-", fmt(r.ms.footprint).c_str(),
      fmt(r.ms.constraints).c_str(), fmt(r.ms.solve).c_str(), fmt(r.ms.evaluation).c_str(),
      fmt(r.ms.smoothing).c_str(), fmt(r.ms.transfer).c_str(), fmt(r.ms.total).c_str(),
      sci(r.residual).c_str(), fmt(r.regionError, 4).c_str(), sci(r.maxDeltaO).c_str());
  std::fflush(stdout);
}

// ---- collected results ------------------------------------------------------

struct Results {
  std::vector<Row> rows;
  CsvWriter* csv = nullptr;
  void add(const Row& r) {
    rows.push_back(r);
    if (csv) csv->write(r);
    printRow(r);
  }
};

double maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    m = std::max(m, std::abs(double(a[i]) - double(b[i])));
  return m;
}
double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// ---- measuring through the editor ---------------------------------------------

// A log replayed by a fresh Editor per repetition; `timed` is the boundary
// stroke measured, `extra` strokes after it (smoothing) are applied and
// timed too.
struct EditorCase {
  std::string section, caseName, variant;
  SceneRig* rig = nullptr;
  edit::StrokeLog log;
  std::size_t timed = 1, extra = 0;
  bool cpu = false;
};

struct EditorMeasure {
  Row row;
  EditorRun last;  // offsets of one run (keep)
};

// Per-phase samples of editor runs, reduced to a Row of medians.
struct EditorSamples {
  std::vector<double> pose, foot, constr, solve, eval, smooth, xfer, total;
  session::StrokeRecord last;
  void add(const EditorRun& run) {
    const session::StrokeRecord& rec = run.stroke;
    const double extraTotal = run.extra ? run.extra->totalMs : 0.0;
    const double extraSmooth = run.extra ? run.extra->smoothMs + run.extra->footprintMs : 0.0;
    pose.push_back(rec.poseMs);
    foot.push_back(rec.footprintMs);
    constr.push_back(rec.constraintsMs);
    solve.push_back(rec.solveMs);
    eval.push_back(rec.evalMs);
    smooth.push_back(rec.smoothMs + extraSmooth);
    xfer.push_back(rec.transferMs);
    total.push_back(rec.totalMs + extraTotal);
    last = rec;
  }
  Row row(const EditorCase& c, std::size_t reps) const {
    Row r;
    r.section = c.section;
    r.caseName = c.caseName;
    r.variant = c.variant;
    r.path = "editor";
    r.meshVertices = c.rig->vertexCount();
    r.dVertices = last.dVertices;
    r.cVertices = last.cVertices;
    r.centres = last.constraints;
    r.refinePasses = last.refinePasses;
    r.reps = reps;
    r.poseMs = median(pose);
    r.ms = {median(foot),   median(constr), median(solve), median(eval),
            median(smooth), median(xfer),   median(total)};
    r.residual = last.residual;
    r.fracCOk = last.fracCOk;
    r.regionError = last.regionError;
    return r;
  }
};

double totalOf(const EditorRun& run) {
  return run.stroke.totalMs + (run.extra ? run.extra->totalMs : 0.0);
}

EditorMeasure measureEditor(gpu::Context& context, EditorCase& c, const Settings& s,
                            const std::vector<float>* reference) {
  const session::Shot shot = session::resolveShot(c.log, c.rig->scene, 16.0 / 9.0);
  EditorMeasure m;
  // warm-up, also the run whose offsets are kept
  m.last = runEditor(context, *c.rig, shot, c.timed, c.extra, c.cpu, true);
  const std::size_t reps = repsFor(totalOf(m.last), s.reps, s.budgetMs);
  EditorSamples samples;
  for (std::size_t r = 0; r < std::max<std::size_t>(reps, 1); ++r)
    samples.add(reps == 0 ? m.last
                          : runEditor(context, *c.rig, shot, c.timed, c.extra, c.cpu, false));
  m.row = samples.row(c, reps);
  if (reference) m.row.maxDeltaO = maxAbsDiff(m.last.after, *reference);
  return m;
}

// The same for several cases whose repetitions run interleaved (case 0, 1,
// ..., then again), so that a change of machine load hits them alike.
std::vector<Row> measureEditorInterleaved(gpu::Context& context, std::vector<EditorCase>& cases,
                                          const Settings& s) {
  std::vector<session::Shot> shots;
  double warm = 0.0;
  for (EditorCase& c : cases) {
    shots.push_back(session::resolveShot(c.log, c.rig->scene, 16.0 / 9.0));
    warm = std::max(
        warm, totalOf(runEditor(context, *c.rig, shots.back(), c.timed, c.extra, c.cpu, false)));
  }
  const std::size_t reps = std::max<std::size_t>(1, repsFor(warm, s.reps, s.budgetMs));
  std::vector<EditorSamples> samples(cases.size());
  for (std::size_t r = 0; r < reps; ++r)
    for (std::size_t i = 0; i < cases.size(); ++i)
      samples[i].add(runEditor(context, *cases[i].rig, shots[i], cases[i].timed, cases[i].extra,
                               cases[i].cpu, false));
  std::vector<Row> rows;
  for (std::size_t i = 0; i < cases.size(); ++i) rows.push_back(samples[i].row(cases[i], reps));
  return rows;
}

// Region metrics of an editor run's final offsets over a stroke's footprint.
edit::RegionMetrics metricsOf(const EditorRun& run, const StrokeFields& f,
                              const StrokeGeometry& g) {
  const edit::Footprint fp = strokeFootprint(f, g);
  const edit::FloatField old{run.before.data(), run.columns, run.column};
  const edit::FloatField now{run.after.data(), run.columns, run.column};
  return edit::regionMetrics(fp, *f.topology, f.term, old, now, g.threshold, g.brush);
}

// ---- measuring the pieces -----------------------------------------------------

struct PieceMeasure {
  Row row;
  StrokeOutcome outcome;
};

PieceMeasure measurePieces(GpuEvaluator& gpu, const StrokeFields& f, const StrokeGeometry& g,
                           const Variant& v, const Settings& s, const std::string& section,
                           const std::string& caseName, std::size_t meshVertices) {
  PieceMeasure m;
  m.outcome = runStroke(gpu, f, g, v);  // warm-up
  const std::size_t reps = repsFor(m.outcome.ms.total, s.reps, s.budgetMs);
  std::vector<double> foot, constr, solve, eval, xfer, total;
  for (std::size_t r = 0; r < std::max<std::size_t>(reps, 1); ++r) {
    const StrokeOutcome o = reps == 0 ? m.outcome : runStroke(gpu, f, g, v);
    foot.push_back(o.ms.footprint);
    constr.push_back(o.ms.constraints);
    solve.push_back(o.ms.solve);
    eval.push_back(o.ms.evaluation);
    xfer.push_back(o.ms.transfer);
    total.push_back(o.ms.total);
  }
  Row& row = m.row;
  const StrokeOutcome& o = m.outcome;
  row.section = section;
  row.caseName = caseName;
  row.variant = v.name;
  row.path = "pieces";
  row.meshVertices = meshVertices;
  row.dVertices = o.dVertices;
  row.cVertices = o.cVertices;
  row.extracted = o.extracted;
  row.centres = o.centres;
  row.refinePasses = o.refinePasses;
  row.reps = reps;
  row.ms = {median(foot), median(constr), median(solve), median(eval),
            0.0,          median(xfer),   median(total)};
  row.residual = o.residual;
  row.fracCOk = o.fracCOk;
  row.regionError = o.regionError;
  row.method = o.method;
  return m;
}

// ---- synthetic strokes on a sphere -----------------------------------------------

// Light travelling along −x: the term L·N is n.x on the unit sphere. Strokes
// run along a meridian through the point where the term is 0.25 (in shade
// at threshold 0.5, near the boundary), with the light brush.
constexpr double kStrokeTerm = 0.25;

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

struct Placement {
  std::vector<edit::Sample> samples;
  double radius = 0.0;
  std::size_t dVertices = 0, extracted = 0;
};

// Samples on the surface closest to points of a meridian arc of length
// `aspect` × radius (one sample per radius of arc; one sample when 0).
std::vector<edit::Sample> meridianSamples(const mesh::Bvh& bvh, double radius, double aspect,
                                          double term) {
  const double length = aspect * radius;
  const auto segments = static_cast<int>(std::ceil(length / radius - 1e-9));
  std::vector<edit::Sample> out;
  const double s = std::sqrt(1.0 - term * term);
  for (int k = 0; k <= std::max(segments, 0); ++k) {
    const double theta = segments > 0 ? -0.5 * length + length * k / segments : 0.0;
    const glm::dvec3 p(term * std::cos(theta), std::sin(theta), s * std::cos(theta));
    const auto hit = bvh.closestPoint(p);
    if (!hit) throw Error("bench: no surface near the stroke");
    out.push_back(edit::TriangleSample{hit->triangle, hit->barycentric});
  }
  return out;
}

struct SphereRig {
  SceneRig rig;
  edit::StrokeLog log = sphereLog();
  std::unique_ptr<mesh::Bvh> bvh;
  std::size_t n = 0;             // glTF vertices
  std::size_t sphereWelded = 0;  // welded vertices of the unit sphere (without padding)
  SphereRig(gpu::Context& context, scene::Scene s, std::size_t welded = 0)
      : rig(context, std::move(s)) {
    const scene::Primitive& prim = rig.scene.primitive(rig.scene.instances[0]);
    bvh = std::make_unique<mesh::Bvh>(prim.positions, prim.indices);
    n = prim.vertexCount();
    sphereWelded = welded > 0 ? welded : rig.topologies[0].weldedCount();
  }
  double density() const {  // welded vertices per unit area of the sphere
    return double(sphereWelded) / (4.0 * std::acos(-1.0));
  }
};

edit::Stroke makeStroke(edit::Brush brush, double radius, double band,
                        std::vector<edit::Sample> samples) {
  edit::Stroke s;
  s.brush = brush;
  s.radius = radius;
  s.band = band;
  s.samples = std::move(samples);
  return s;
}

// Fields of the sphere at frame 0 with no offsets yet.
PosedFields sphereFields(SphereRig& sr) {
  const session::Shot shot = session::resolveShot(sr.log, sr.rig.scene, 16.0 / 9.0);
  edit::Stroke probe = makeStroke(edit::Brush::Light, 1.0, 1.0, {});
  return poseFields(sr.rig, shot, probe, 0, nullptr, 1, 0);
}

StrokeGeometry geometryOf(SceneRig& rig, const edit::StrokeLog& log, const edit::Stroke& stroke) {
  const session::Shot shot = session::resolveShot(log, rig.scene, 16.0 / 9.0);
  return resolveStroke(rig, shot, stroke).geometry;
}

// The geometry of triangle samples on the sphere's rest pose (= world: its
// node has no transform), as Editor::resolveSamples builds it.
StrokeGeometry sphereGeometry(const SphereRig& sr, const std::vector<edit::Sample>& samples,
                              double radius, double band) {
  const scene::Primitive& prim = sr.rig.scene.primitive(sr.rig.scene.instances[0]);
  const mesh::Topology& topo = sr.rig.topologies[0];
  StrokeGeometry g;
  for (const edit::Sample& sample : samples) {
    const auto& t = std::get<edit::TriangleSample>(sample);
    glm::dvec3 p(0.0);
    for (std::uint32_t c = 0; c < 3; ++c) {
      p += t.barycentric[int(c)] * glm::dvec3(prim.positions[prim.indices[3 * t.triangle + c]]);
      g.seeds.push_back(topo.triangles[3 * t.triangle + c]);
    }
    g.centreline.push_back(p);
  }
  g.radius = radius;
  g.band = band;
  return g;
}

// Radius (band = radius) whose D holds about `targetD` welded vertices.
Placement placeStroke(SphereRig& sr, const StrokeFields& f, std::size_t targetD, double aspect,
                      double term) {
  const double rho = sr.density();
  const double area = double(targetD) / rho;
  // D: reach 2r around an arc of length aspect·r
  double r = std::sqrt(area / (4.0 * std::acos(-1.0) + 4.0 * aspect));
  double lo = 0.0, hi = 0.0;
  Placement best;
  double bestErr = INFINITY;
  for (int it = 0; it < 40; ++it) {
    const std::vector<edit::Sample> samples = meridianSamples(*sr.bvh, r, aspect, term);
    const std::size_t d = strokeFootprint(f, sphereGeometry(sr, samples, r, r)).size();
    const double err = std::abs(double(d) - double(targetD)) / double(targetD);
    if (err < bestErr) {
      bestErr = err;
      best.samples = samples;
      best.radius = r;
      best.dVertices = d;
    }
    if (err < 0.002) break;
    if (d < targetD)
      lo = r;
    else
      hi = r;
    r = hi > 0.0 && lo > 0.0 ? 0.5 * (lo + hi) : (hi > 0.0 ? 0.8 * r : 1.25 * r);
  }
  const StrokeGeometry g = sphereGeometry(sr, best.samples, best.radius, best.radius);
  const edit::Footprint fp = strokeFootprint(f, g);
  best.extracted =
      edit::extractConstraints(fp, *f.topology, f.positions, f.term, f.offset, g.threshold, g.brush)
          .size();
  return best;
}

// A small dark stroke on the lit pole: stroke 0 of every synthetic log, so
// the timed stroke finds the frame posed, the topology built and the
// keyframe allocated (as any stroke after the first in a session).
edit::Stroke warmupStroke(SphereRig& sr) {
  const double r = std::sqrt(64.0 / sr.density() / (4.0 * std::acos(-1.0)));
  const auto hit = sr.bvh->closestPoint(glm::dvec3(1.0, 0.0, 0.0));
  return makeStroke(edit::Brush::Dark, r, r,
                    {edit::TriangleSample{hit->triangle, hit->barycentric}});
}

struct SyntheticStroke {
  std::string name;
  SphereRig* sphere = nullptr;
  Placement placement;
  std::size_t table1L = 0;  // the paper's constraint count for this |D| (0: none)
  edit::StrokeLog log(double bandScale = 1.0, std::optional<bool> refine = {},
                      int smoothIterations = 0) const {
    edit::StrokeLog l = sphere->log;
    l.strokes.push_back(warmupStroke(*sphere));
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

// ---- the variant sweep ---------------------------------------------------------

// One boundary stroke with everything the sweep needs: how to build its log
// (with band, refine and smoothing changes), which stroke is timed, and the
// fields and geometry the pieces read.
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

enum Family { kDefault, kPaper, kFp64, kBand, kSmooth, kThin, kSolver, kGreedy, kFamilies };
const char* kFamilyNames[kFamilies] = {"editor default (fp32 GPU, refine)",
                                       "refine off (paper)",
                                       "fp64 CPU",
                                       "band x0.5 / x2",
                                       "+ smoothing 2 / 8",
                                       "thinning (k-th, FPS)",
                                       "solver LU / QR / null",
                                       "greedy centres"};

Variant piecesVariant(const std::string& name, bool refine) {
  Variant v;
  v.name = name;
  v.refine = refine;
  v.denseLimit = session::kDenseSolveLimit;  // the editor's rule
  v.greedyTolerance = session::kGreedyTolerance;
  return v;
}

void sweep(gpu::Context& context, GpuEvaluator& gpu, const SweepStroke& st, const Settings& s,
           Results& results, std::vector<PlotEntry>& plot, int group) {
  const std::string section = "variants";
  // the stroke's state before it: the editor's, after the strokes before it
  const edit::StrokeLog baseLog = st.logFor(1.0, std::nullopt, 0);
  const session::Shot baseShot = session::resolveShot(baseLog, st.rig->scene, 16.0 / 9.0);
  const EditorRun state = runEditor(context, *st.rig, baseShot, st.timed, 0, false, true);
  const edit::Stroke& stroke = baseLog.strokes[st.timed];
  const Resolved resolved = resolveStroke(*st.rig, baseShot, stroke);
  const PosedFields posed = poseFields(*st.rig, baseShot, stroke, resolved.instance,
                                       state.before.data(), state.columns, state.column);
  const StrokeFields& f = posed.fields;
  const std::size_t n = st.rig->vertexCount();

  // editor variants, each against its own fp64 CPU twin
  struct EditorVariant {
    std::string name;
    double band;
    std::optional<bool> refine;
    int smooth;
    bool cpu;
    Family family;
  };
  const std::vector<EditorVariant> editorVariants{
      {"default", 1.0, std::nullopt, 0, false, kDefault},
      {"refine-off", 1.0, false, 0, false, kPaper},
      {"fp64-cpu", 1.0, std::nullopt, 0, true, kFp64},
      {"fp64-cpu-refine-off", 1.0, false, 0, true, kFp64},
      {"band-x0.5", 0.5, std::nullopt, 0, false, kBand},
      {"band-x2", 2.0, std::nullopt, 0, false, kBand},
      {"smooth-2", 1.0, std::nullopt, 2, false, kSmooth},
      {"smooth-8", 1.0, std::nullopt, 8, false, kSmooth},
  };
  for (const EditorVariant& ev : editorVariants) {
    EditorCase c;
    c.section = section;
    c.caseName = st.name;
    c.variant = ev.name;
    c.rig = st.rig;
    c.log = st.logFor(ev.band, ev.refine, ev.smooth);
    c.timed = st.timed;
    c.extra = ev.smooth > 0 ? 1 : 0;
    c.cpu = true;
    const session::Shot shot = session::resolveShot(c.log, c.rig->scene, 16.0 / 9.0);
    const EditorRun ref = runEditor(context, *c.rig, shot, c.timed, c.extra, true, true);
    c.cpu = ev.cpu;
    EditorMeasure m = measureEditor(context, c, s, &ref.after);
    // the boundary stroke's intent, judged on the final offsets (after the
    // smoothing stroke, if any); elsewhere it must equal the editor's own
    const StrokeGeometry g = resolveStroke(*st.rig, shot, c.log.strokes[c.timed]).geometry;
    const edit::RegionMetrics rm = metricsOf(m.last, f, g);
    if (ev.smooth > 0) {
      m.row.regionError = rm.regionError;
      m.row.fracCOk = rm.fracCOk;
    } else if (std::abs(rm.regionError - m.last.stroke.regionError) > 1e-9) {
      std::printf("   (warning: bench region error %.6f, editor's %.6f: geometry mismatch)\n",
                  rm.regionError, m.last.stroke.regionError);
    }
    results.add(m.row);
    plot.push_back({m.row.ms.total, m.row.regionError, m.row.maxDeltaO, ev.family, group});
  }

  // pieces variants, against the fp64 dense solve of every point (same refine)
  std::map<bool, std::vector<double>> reference;
  for (bool refine : {true, false}) {
    Variant v = piecesVariant("reference", refine);
    v.gpu = false;
    v.denseLimit = 0;
    reference[refine] = runStroke(gpu, f, resolved.geometry, v).offsets;
  }
  struct PieceVariant {
    Variant v;
    Family family;
  };
  std::vector<PieceVariant> pieces;
  const auto add = [&](Variant v, Family fam) { pieces.push_back({std::move(v), fam}); };
  add(piecesVariant("pieces-default", true), kDefault);
  for (int k : {2, 4}) {
    Variant v = piecesVariant("every-" + std::to_string(k), true);
    v.thinning = Thinning::EveryK;
    v.thinParam = k;
    add(v, kThin);
  }
  for (int pct : {25, 50, 100}) {
    for (bool refine : {true, false}) {
      Variant v =
          piecesVariant("fps-" + std::to_string(pct) + (refine ? "%" : "%-refine-off"), refine);
      v.thinning = Thinning::Farthest;
      v.thinParam = pct / 100.0;
      add(v, kThin);
    }
  }
  if (st.table1L > 0) {
    for (bool refine : {true, false}) {
      Variant v = piecesVariant(
          "fps-l" + std::to_string(st.table1L) + (refine ? "" : "-refine-off"), refine);
      v.thinTo = st.table1L;
      add(v, kThin);
    }
  }
  const std::pair<const char*, edit::RbfSolver> solvers[] = {
      {"null-space", edit::RbfSolver::NullSpace},
      {"col-piv-qr", edit::RbfSolver::ColPivQR},
      {"full-piv-lu", edit::RbfSolver::FullPivLU}};
  for (const auto& [name, solver] : solvers) {
    Variant v = piecesVariant(name, true);
    v.denseLimit = 0;
    v.dense = solver;
    add(v, kSolver);
  }
  for (double tol : {1e-3, 1e-4}) {
    Variant v = piecesVariant(tol > 5e-4 ? "greedy-1e-3" : "greedy-1e-4", true);
    v.solver = Solver::Greedy;
    v.greedyTolerance = tol;
    add(v, kGreedy);
  }
  for (const PieceVariant& pv : pieces) {
    // the saddle-system solvers are O((l+4)^3) without blocking: skip large l
    const bool slowSolver = pv.family == kSolver && pv.v.dense != edit::RbfSolver::NullSpace;
    if (slowSolver && state.stroke.constraints > 1500) continue;
    PieceMeasure m = measurePieces(gpu, f, resolved.geometry, pv.v, s, section, st.name, n);
    m.row.maxDeltaO = maxAbsDiff(m.outcome.offsets, reference[pv.v.refine]);
    results.add(m.row);
    plot.push_back({m.row.ms.total, m.row.regionError, m.row.maxDeltaO, pv.family, group});
  }
}

// ---- sections ------------------------------------------------------------------

// GPU pass against a plain two-thread C++ loop over the same fp32 sum.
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

void sectionTable1(gpu::Context& context, GpuEvaluator& gpu, SphereRig& sr, const std::string& mesh,
                   const std::vector<SyntheticStroke>& strokes, const Settings& s,
                   Results& results) {
  printHeader("Table 1 sizes, light brush, end to end (" + mesh + ", N = " + std::to_string(sr.n) +
              " glTF / " + std::to_string(sr.rig.topologies[0].weldedCount()) +
              " welded vertices); targets 1 / 2 / 5 ms");
  printRowHeader();
  const PosedFields posed = sphereFields(sr);
  const double targets[] = {1.0, 2.0, 5.0};
  std::vector<std::string> summary;
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    const SyntheticStroke& st = strokes[k];
    if (st.name.find(s.filter) == std::string::npos) continue;
    std::map<std::string, double> total;
    for (const auto& [name, refine, cpu] :
         {std::tuple{"default", std::optional<bool>{}, false},
          std::tuple{"refine-off", std::optional<bool>{false}, false},
          std::tuple{"fp64-cpu", std::optional<bool>{}, true}}) {
      EditorCase c;
      c.section = "table1";
      c.caseName = mesh + "/" + st.name;
      c.variant = name;
      c.rig = &sr.rig;
      c.log = st.log(1.0, refine);
      c.cpu = cpu;
      Row row = measureEditor(context, c, s, nullptr).row;
      row.extracted = st.placement.extracted;
      results.add(row);
      total[name] = row.ms.total;
    }
    const StrokeGeometry g = geometryOf(sr.rig, sr.log, st.log().strokes[1]);
    for (bool refine : {true, false}) {
      Variant v = piecesVariant(std::string("pieces") + (refine ? "" : "-refine-off"), refine);
      results.add(
          measurePieces(gpu, posed.fields, g, v, s, "table1", mesh + "/" + st.name, sr.n).row);
      if (st.table1L == 0) continue;
      v.thinTo = st.table1L;
      v.name = "fps-l" + std::to_string(st.table1L) + (refine ? "" : "-refine-off");
      const Row row =
          measurePieces(gpu, posed.fields, g, v, s, "table1", mesh + "/" + st.name, sr.n).row;
      results.add(row);
      total[v.name] = row.ms.total;
    }
    const double target = targets[std::min<std::size_t>(k, 2)];
    char line[512];
    std::snprintf(line, sizeof line,
                  "  |D| %zu, l %zu extracted (paper %zu): target %.0f ms; editor default %.1f ms "
                  "(%.0fx), refine-off %.1f ms (%.0fx); thinned to l = %zu: %.1f ms refined, "
                  "%.1f ms refine-off (%.1fx)",
                  st.placement.dVertices, st.placement.extracted, st.table1L, target,
                  total["default"], total["default"] / target, total["refine-off"],
                  total["refine-off"] / target, st.table1L,
                  total["fps-l" + std::to_string(st.table1L)],
                  total["fps-l" + std::to_string(st.table1L) + "-refine-off"],
                  total["fps-l" + std::to_string(st.table1L) + "-refine-off"] / target);
    summary.push_back(line);
  }
  std::printf("\nagainst the targets:\n");
  for (const std::string& line : summary) std::printf("%s\n", line.c_str());
}

void sectionFull(gpu::Context& context, GpuEvaluator& gpu, SphereRig& sr, const SyntheticStroke& st,
                 const Settings& s, Results& results) {
  printHeader(
      "Full-fidelity stroke (|D| ~ 22k, l ~ 2,900): target <= 50 ms, residual <= 1e-3, "
      "region error within 0.005 of the dense solve");
  std::printf(
      "stroke: %zu samples along a meridian, radius %.4f = band, |D| %zu, l %zu extracted\n",
      st.placement.samples.size(), st.placement.radius, st.placement.dVertices,
      st.placement.extracted);
  printRowHeader();
  EditorCase c;
  c.section = "full";
  c.caseName = st.name;
  c.variant = "editor-default";
  c.rig = &sr.rig;
  c.log = st.log();
  Row editorRow = measureEditor(context, c, s, nullptr).row;
  editorRow.extracted = st.placement.extracted;
  results.add(editorRow);
  const PosedFields posed = sphereFields(sr);
  const StrokeGeometry g = geometryOf(sr.rig, sr.log, st.log().strokes[1]);
  for (bool refine : {true, false}) {
    const std::string suffix = refine ? "" : "-refine-off";
    Variant dense = piecesVariant("dense-null-space" + suffix, refine);
    dense.denseLimit = 0;
    const PieceMeasure d = measurePieces(gpu, posed.fields, g, dense, s, "full", st.name, sr.n);
    results.add(d.row);
    for (double tol : {1e-3, 1e-4}) {
      Variant v =
          piecesVariant(std::string(tol > 5e-4 ? "greedy-1e-3" : "greedy-1e-4") + suffix, refine);
      v.solver = Solver::Greedy;
      v.greedyTolerance = tol;
      PieceMeasure m = measurePieces(gpu, posed.fields, g, v, s, "full", st.name, sr.n);
      m.row.maxDeltaO = maxAbsDiff(m.outcome.offsets, d.outcome.offsets);
      results.add(m.row);
      std::printf("   -> %s: region error %+.4f vs dense, residual %.1e (target 1e-3), %s\n",
                  v.name.c_str(), m.row.regionError - d.row.regionError, m.row.residual,
                  m.outcome.method.c_str());
    }
  }
}

// One scaling cell: `variant` of stroke `st` measured through the editor.
Row scalingCell(gpu::Context& context, const Settings& s, SphereRig& sr, const SyntheticStroke& st,
                const std::string& caseName, const std::string& variant, Results& results) {
  EditorCase c;
  c.section = "scaling";
  c.caseName = caseName;
  c.variant = variant;
  c.rig = &sr.rig;
  c.log = st.log(1.0, variant == "default" ? std::nullopt : std::optional<bool>{false});
  Row row = measureEditor(context, c, s, nullptr).row;
  row.meshVertices = sr.n;
  row.extracted = st.placement.extracted;
  results.add(row);
  return row;
}

void sectionScaling(gpu::Context& context, const Settings& s, Results& results) {
  std::vector<std::size_t> ns{30'000, 100'000, 300'000, 1'000'000};
  if (s.quick) ns.pop_back();
  const std::string variants[] = {"refine-off", "default"};
  const auto defaultFits = [](std::size_t d) { return d <= 8'000; };  // refined: slow above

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
    SphereRig base(context, baseScene);
    const PosedFields posed = sphereFields(base);
    SyntheticStroke st;
    st.sphere = &base;
    st.placement = placeStroke(base, posed.fields, fl.d, 2.0, kStrokeTerm);
    std::vector<std::unique_ptr<SphereRig>> rigs;
    std::vector<std::size_t> rigN;
    for (std::size_t n : ns) {
      if (n < fl.base) continue;
      rigs.push_back(std::make_unique<SphereRig>(
          context, padScene(baseScene, n, glm::vec3(0.0f, 0.0f, 10.0f)), base.sphereWelded));
      rigN.push_back(n);
    }
    for (const std::string& v : variants) {
      if (v == "default" && !defaultFits(fl.d)) continue;
      std::vector<EditorCase> cases;
      for (const auto& rig : rigs) {
        st.sphere = rig.get();
        EditorCase c;
        c.section = "scaling";
        c.caseName =
            "D" + std::to_string(fl.d / 1000) + "k/N" + std::to_string(rig->n / 1000) + "k";
        c.variant = v;
        c.rig = &rig->rig;
        c.log = st.log(1.0, v == "default" ? std::nullopt : std::optional<bool>{false});
        cases.push_back(std::move(c));
      }
      const std::vector<Row> rows = measureEditorInterleaved(context, cases, s);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        Row row = rows[i];
        row.extracted = st.placement.extracted;
        results.add(row);
        flat[{v, fl.d, rigN[i]}] = row;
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
  SphereRig sr(context, sphereScene(bigN));
  const PosedFields posed = sphereFields(sr);
  std::vector<std::pair<std::size_t, std::map<std::string, Row>>> series;
  for (std::size_t d :
       {std::size_t{2'000}, std::size_t{8'000}, std::size_t{32'000}, std::size_t{128'000}}) {
    if (double(d) > 0.35 * double(sr.n)) continue;
    SyntheticStroke st;
    st.sphere = &sr;
    st.placement = placeStroke(sr, posed.fields, d, 2.0, kStrokeTerm);
    std::map<std::string, Row> cells;
    for (const std::string& v : variants) {
      if (v == "default" && !defaultFits(d)) continue;
      cells[v] = scalingCell(
          context, s, sr, st,
          "N" + std::to_string(sr.n / 1000) + "k/D" + std::to_string(d / 1000) + "k", v, results);
    }
    series.emplace_back(d, cells);
  }
  std::printf("\n%8s %8s %8s %12s %12s %12s %14s\n", "|D|", "l", "w", "|D|*w", "total ms",
              "solve ms", "foot+constr ms");
  for (const auto& [d, cells] : series) {
    const Row& r = cells.at("refine-off");
    std::printf("%8zu %8zu %8zu %12zu %12.1f %12.1f %14.1f   (refine-off)\n", r.dVertices,
                r.extracted, r.centres, r.dVertices * r.centres, r.ms.total, r.ms.solve,
                r.ms.footprint + r.ms.constraints);
  }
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
  std::cout << "medians in ms of n = " << s.reps << " runs after one warm-up run; fewer where "
            << s.reps << " runs would exceed " << s.budgetMs
            << " ms (n = 3 or 1), and n = 0 where one run exceeds twice that: the warm-up run "
               "is then the only sample\n"
            << "columns: |D| welded vertices of the region; l constraint points extracted; w "
               "RBF centres of the final fit; ref refinement passes; resid max constraint "
               "residual (fp64); regerr region error; max|do| against the fp64 reference\n";
  GpuEvaluator gpu(context);
  CsvWriter csv(s.csv);
  if (!csv.ok()) throw Error("cannot write " + s.csv);
  Results results;
  results.csv = &csv;
  std::vector<PlotEntry> plot;

  if (wants(s, "loop")) sectionLoop(context, gpu, s, results);

  const bool needTable1 = wants(s, "table1") || wants(s, "full") || wants(s, "variants");
  std::unique_ptr<SphereRig> sphere;
  std::vector<SyntheticStroke> table1;
  SyntheticStroke full;
  if (needTable1) {
    sphere = std::make_unique<SphereRig>(context, sphereScene(s.table1Vertices));
    const PosedFields posed = sphereFields(*sphere);
    const std::pair<std::size_t, std::size_t> sizes[] = {{2011, 68}, {8001, 114}, {31921, 311}};
    for (const auto& [d, l] : sizes) {
      SyntheticStroke st;
      st.name = "D" + std::to_string(d);
      st.sphere = sphere.get();
      st.placement = placeStroke(*sphere, posed.fields, d, 2.0, kStrokeTerm);
      st.table1L = l;
      table1.push_back(std::move(st));
    }
    // full fidelity: a long stroke (arc length `aspect` radii) with l ~ 2,900
    full.name = "full-D22k";
    full.sphere = sphere.get();
    double lo = 2.0, hi = 200.0;
    for (int it = 0; it < 10; ++it) {
      const double aspect = std::sqrt(lo * hi);
      full.placement = placeStroke(*sphere, posed.fields, 22'318, aspect, kStrokeTerm);
      const double l = double(full.placement.extracted);
      if (std::abs(l - 2900.0) < 60.0) break;
      (l < 2900.0 ? lo : hi) = aspect;
    }
  }
  if (wants(s, "table1")) sectionTable1(context, gpu, *sphere, "sphere", table1, s, results);
  if (wants(s, "full")) sectionFull(context, gpu, *sphere, full, s, results);
  if (wants(s, "scaling")) sectionScaling(context, s, results);
  if (wants(s, "variants")) {
    printHeader(
        "Run time against error: variants per stroke (errors: region error; max |do| "
        "against the fp64 reference of the same variant family)");
    printRowHeader();
    std::vector<std::unique_ptr<SceneRig>> rigs;
    std::vector<SweepStroke> strokes = sampleStrokes(rigs, context);
    for (const SyntheticStroke& st : table1) {
      // the 25 variants of a 32k-vertex stroke would take an hour: Table 1 has its main ones
      if (st.placement.dVertices > 10'000) continue;
      SweepStroke sw;
      sw.name = "sphere/" + st.name;
      sw.rig = &sphere->rig;
      sw.timed = 1;
      sw.table1L = st.table1L;
      sw.logFor = [&st](double band, std::optional<bool> refine, int smooth) {
        return st.log(band, refine, smooth);
      };
      strokes.push_back(std::move(sw));
    }
    for (std::size_t i = 0; i < strokes.size(); ++i) {
      if (strokes[i].name.find(s.filter) == std::string::npos) continue;
      try {
        sweep(context, gpu, strokes[i], s, results, plot, int(i));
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
    if (!writeParetoPlot(s.plot, spec, error))
      std::cerr << "plot: " << error << "\n";
    else
      std::cout << "plot: " << s.plot << "\n";
  }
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
                 "comma list of loop,table1,full,scaling,variants, or all");
  app.add_option("--table1-vertices", s.table1Vertices, "sphere size for the Table 1 strokes");
  app.add_option("--budget-ms", s.budgetMs, "per measurement; fewer repetitions above it");
  app.add_option("--device", s.device, "Vulkan device name substring");
  app.add_option("--filter", s.filter, "only strokes whose name contains this (table1, variants)");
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
