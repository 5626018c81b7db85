// locshade-bench-refine: a CPU-only benchmark of the stroke solve and of
// refinement, global against local (edit/refine.h, the editor's default,
// session::Refinement): the stroke benchmark's sphere strokes (Table 1
// sizes and the full-fidelity stroke, placed by the search both benchmarks
// share, bench/bench_meshes.h) plus a broad stroke on a dense bust and
// a long thin band, and times footprint, constraints, the editor's solve rule,
// the fp64 first evaluation, the editor's global refinement (extend + full
// re-evaluation, up to 8 passes) and the local correction (edit/refine.h).
// Medians of interleaved repetitions. Built with the project:
// ./build/bench/locshade-bench-refine
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_meshes.h"
#include "bench_stats.h"
#include "clock.h"
#include "edit/constraint_correction.h"
#include "edit/constraints.h"
#include "edit/footprint.h"
#include "edit/rbf.h"
#include "edit/refine.h"
#include "mesh/bvh.h"
#include "mesh/topology.h"
#include "scene/load.h"
#include "session/settings.h"

using namespace locshade;

using bench::cpuMs;
using bench::median;
using bench::threadCpuMs;

// The editor's own constants (session/settings.h), so its rule is measured.
using session::kDenseSolveLimit;
using session::kGreedyTolerance;
using session::kMaxRefinePasses;

struct MeshRig {
  std::vector<glm::vec3> pos;
  std::vector<float> term;  // L·N per glTF vertex
  std::vector<float> zero;
  mesh::Topology topo;
  std::unique_ptr<mesh::Bvh> bvh;
  std::vector<std::uint32_t> indices;
  MeshRig(const scene::Scene& s, glm::dvec3 light) {
    const scene::Primitive& p = s.primitive(s.instances[0]);
    pos = p.positions;
    indices = p.indices;
    term.resize(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i)
      term[i] = float(glm::dot(glm::dvec3(p.normals[i]), glm::normalize(light)));
    zero.assign(pos.size(), 0.0f);
    topo = mesh::buildTopology(pos, p.indices);
    bvh = std::make_unique<mesh::Bvh>(pos, p.indices);
  }
  edit::PositionField positions() const { return {&pos[0].x, 3, false, glm::dmat4(1.0)}; }
  edit::FloatField termField() const { return {term.data(), 1, 0}; }
  edit::FloatField zeroField() const { return {zero.data(), 1, 0}; }
};

struct Geometry {
  std::vector<glm::dvec3> centreline;
  std::vector<std::uint32_t> seeds;
  double radius = 0, band = 0;
};

Geometry onSurface(const MeshRig& m, const std::vector<glm::dvec3>& pts, double r) {
  Geometry g;
  for (const auto& q : pts) {
    const auto hit = m.bvh->closestPoint(q);
    glm::dvec3 p(0.0);
    for (int c = 0; c < 3; ++c) {
      p += hit->barycentric[c] * glm::dvec3(m.pos[m.indices[3 * hit->triangle + std::uint32_t(c)]]);
      g.seeds.push_back(m.topo.triangles[3 * hit->triangle + std::uint32_t(c)]);
    }
    g.centreline.push_back(p);
  }
  g.radius = r;
  g.band = r;
  return g;
}

edit::Footprint footprintOf(const MeshRig& m, const Geometry& g) {
  return edit::computeFootprint(m.topo, m.positions(), g.centreline, g.seeds, g.radius,
                                g.radius + g.band);
}

// radius (band = radius) whose D holds about targetD welded vertices, found
// as the stroke benchmark finds it (bench_meshes.h)
Geometry place(const MeshRig& m, std::function<std::vector<glm::dvec3>(double)> path, double r0,
               std::size_t targetD) {
  const double r = bench::searchStrokeRadius(r0, targetD, [&](double radius) {
    return footprintOf(m, onSurface(m, path(radius), radius)).size();
  });
  return onSurface(m, path(r), r);
}

struct Split {
  std::vector<glm::dvec3> xs;
  std::vector<double> ys;
};
Split split(std::span<const edit::ConstraintPoint> pts) {
  Split s;
  for (const auto& p : pts) s.xs.push_back(p.position), s.ys.push_back(p.value);
  return s;
}

struct Solve {
  std::unique_ptr<edit::RbfGreedySolver> greedy;
  edit::RbfFit dense;
  const edit::RbfFit& fit() const { return greedy ? greedy->fit() : dense; }
  void solve(std::span<const edit::ConstraintPoint> pts) {
    const Split s = split(pts);
    greedy.reset();
    if (pts.size() > kDenseSolveLimit) {
      edit::RbfGreedyOptions o;
      if (const char* e = std::getenv("GROWTH")) o.growth = std::atof(e);
      if (const char* e = std::getenv("INITIAL")) o.initialCentres = std::size_t(std::atol(e));
      if (std::getenv("WORST")) o.selection = edit::RbfGreedySelection::Worst;
      greedy = std::make_unique<edit::RbfGreedySolver>(
          s.xs, s.ys, std::getenv("TOL") ? std::atof(std::getenv("TOL")) : kGreedyTolerance, o);
    } else
      dense = edit::solveRbf(s.xs, s.ys);
  }
  bool extend(std::span<const edit::ConstraintPoint> extra) {
    if (!greedy) return false;
    const Split s = split(extra);
    return greedy->extend(s.xs, s.ys);
  }
};

struct Sample {
  double footCpu = 0, constrCpu = 0, localCpu = 0;
  double foot = 0, constr = 0, solve = 0, eval = 0, global = 0, local = 0;
  std::size_t l = 0, centres = 0, passes = 0, globalCentres = 0;
  double errOff = 0, errGlobal = 0, errLocal = 0, resid = 0;
  edit::LocalCorrection corr;
};

// f at D as rbf_eval.comp computes it: fp32, centres and points relative to
// the fit's centre (subtracted in double), one running sum in centre order.
std::vector<double> evalAtFp32(const MeshRig& m, const edit::Footprint& fp,
                               const edit::RbfFit& fit) {
  std::vector<glm::vec4> c(fit.centres.size());
  for (std::size_t j = 0; j < c.size(); ++j)
    c[j] = glm::vec4(glm::vec3(fit.centres[j] - fit.centre), float(fit.weights[j]));
  const glm::vec4 poly(fit.polyCentred);
  std::vector<double> v(fp.size());
  for (std::size_t i = 0; i < fp.size(); ++i) {
    const glm::vec3 u(glm::dvec3(m.pos[m.topo.representative[fp.vertices[i]]]) - fit.centre);
    float sum = 0.0f;
    for (const glm::vec4& q : c) sum += q.w * glm::length(u - glm::vec3(q));
    v[i] = double(sum + (poly.x + glm::dot(glm::vec3(poly.y, poly.z, poly.w), u)));
  }
  return v;
}

std::vector<double> evalAt(const MeshRig& m, const edit::Footprint& fp, const edit::RbfFit& fit) {
  if (std::getenv("F32")) return evalAtFp32(m, fp, fit);
  std::vector<glm::dvec3> x(fp.size());
  for (std::size_t i = 0; i < fp.size(); ++i)
    x[i] = glm::dvec3(m.pos[m.topo.representative[fp.vertices[i]]]);
  std::vector<double> v = edit::evaluateRbf(fit, x);
  // stored as fp32, as the GPU pass writes them
  for (double& d : v) d = double(float(d));
  return v;
}

Sample runOnce(const MeshRig& m, const Geometry& g, bool global) {
  Sample s;
  const double thr = 0.5;
  const auto brush = edit::BoundaryBrush::Light;
  auto t = Clock::now();
  double c = threadCpuMs();
  const edit::Footprint fp = footprintOf(m, g);
  s.foot = msSince(t);
  s.footCpu = threadCpuMs() - c;
  t = Clock::now();
  c = threadCpuMs();
  std::vector<edit::ConstraintPoint> pts =
      edit::extractConstraints(fp, m.topo, m.positions(), m.termField(), m.zeroField(), thr, brush);
  s.constr = msSince(t);
  s.constrCpu = threadCpuMs() - c;
  s.l = pts.size();
  t = Clock::now();
  Solve solver;
  solver.solve(pts);
  s.solve = msSince(t);
  s.centres = solver.fit().centres.size();
  s.resid = solver.fit().residual;
  t = Clock::now();
  const std::vector<double> f0 = evalAt(m, fp, solver.fit());
  s.eval = msSince(t);
  s.errOff =
      edit::regionMetrics(fp, m.topo, m.termField(), m.zeroField(), f0, thr, brush).regionError;
  // local correction on top of f₀
  t = Clock::now();
  c = threadCpuMs();
  edit::LocalRefineOptions lo;
  if (const char* e = std::getenv("SUPPORT")) lo.support = std::atof(e);
  if (const char* e = std::getenv("PROTECT")) lo.protect = std::atof(e);
  s.corr = edit::fitLocalCorrection(fp, m.topo, m.positions(), m.termField(), m.zeroField(), f0,
                                    pts, thr, brush, lo);
  std::vector<double> fl = f0;
  for (std::size_t k = 0; k < s.corr.targets.size(); ++k)
    fl[s.corr.targets[k]] = double(float(f0[s.corr.targets[k]] + s.corr.values[k]));
  s.local = msSince(t);
  s.localCpu = threadCpuMs() - c;
  s.errLocal =
      edit::regionMetrics(fp, m.topo, m.termField(), m.zeroField(), fl, thr, brush).regionError;
  if (!global) return s;
  // the editor's global refinement passes (fp64 evaluation here)
  t = Clock::now();
  std::vector<double> f = f0;
  for (std::size_t pass = 0; pass < kMaxRefinePasses; ++pass) {
    const auto extra = edit::refinementPoints(fp, m.topo, m.positions(), m.termField(),
                                              m.zeroField(), f, thr, brush);
    if (extra.empty()) break;
    const std::size_t before = pts.size();
    pts.insert(pts.end(), extra.begin(), extra.end());
    pts = edit::mergeConstraints(pts, edit::kConstraintMergeTolerance * fp.radius);
    if (pts.size() != before + extra.size() || !solver.extend(extra)) solver.solve(pts);
    f = evalAt(m, fp, solver.fit());
    s.passes = pass + 1;
  }
  s.global = msSince(t);
  s.globalCentres = solver.fit().centres.size();
  s.errGlobal =
      edit::regionMetrics(fp, m.topo, m.termField(), m.zeroField(), f, thr, brush).regionError;
  return s;
}

int gSolveOnly = 0;      // --solve-only N: time N solves of the stroke's constraints, nothing else
bool gTwoScale = false;  // --two-scale: with --solve-only, also the editor's constraint correction

void solveOnly(const char* name, const MeshRig& m, const Geometry& g) {
  const edit::Footprint fp = footprintOf(m, g);
  const auto pts = edit::extractConstraints(fp, m.topo, m.positions(), m.termField(), m.zeroField(),
                                            0.5, edit::BoundaryBrush::Light);
  std::vector<double> t, cpu, fitMs, regionMs;
  std::size_t w = 0, targets = 0, merged = 0;
  double resid = 0.0;
  const Split sp = split(pts);
  std::vector<glm::dvec3> x(fp.size());
  for (std::size_t i = 0; i < fp.size(); ++i)
    x[i] = glm::dvec3(m.pos[m.topo.representative[fp.vertices[i]]]);
  const double support =
      session::kCorrectionSupport * edit::medianEdgeLength(fp, m.topo, m.positions());
  for (int r = 0; r < gSolveOnly; ++r) {
    const auto start = Clock::now();
    const double c0 = cpuMs();
    Solve s;
    s.solve(pts);
    t.push_back(msSince(start));
    cpu.push_back(cpuMs() - c0);
    w = s.fit().centres.size();
    resid = s.fit().residual;
    if (!gTwoScale || !s.greedy) continue;
    // the editor's constraint correction on the coarse fit (session/brushes.cpp)
    auto t0 = Clock::now();
    std::vector<double> res = edit::evaluateRbf(s.fit(), sp.xs);
    for (std::size_t i = 0; i < res.size(); ++i) res[i] = sp.ys[i] - res[i];
    const edit::ConstraintCorrection corr = edit::fitConstraintCorrection(sp.xs, res, support);
    fitMs.push_back(msSince(t0));
    resid = corr.residual;
    merged = corr.merged;
    t0 = Clock::now();
    targets = edit::correctionAt(corr, x).indices.size();
    regionMs.push_back(msSince(t0));
  }
  std::printf("%-16s l %5zu w %5zu solve median %.2f ms wall, %.2f ms cpu (n %d), resid %.1e", name,
              pts.size(), w, median(t), median(cpu), gSolveOnly, resid);
  if (!fitMs.empty())
    std::printf(" | correction: fit %.2f, at D %.2f ms (%zu targets, %zu points merged)",
                median(fitMs), median(regionMs), targets, merged);
  std::printf("\n");
  std::fflush(stdout);
}

void report(const char* name, const MeshRig& m, const Geometry& g, int reps, bool global) {
  if (gSolveOnly > 0) return solveOnly(name, m, g);
  std::vector<Sample> ss;
  runOnce(m, g, global);  // warm-up
  for (int r = 0; r < reps; ++r) ss.push_back(runOnce(m, g, global));
  auto med = [&](auto f) {
    std::vector<double> v;
    for (auto& s : ss) v.push_back(f(s));
    return median(v);
  };
  const Sample& l = ss.back();
  const edit::Footprint fp = footprintOf(m, g);
  std::printf(
      "%-16s |D| %6zu |C| %6zu l %5zu w %5zu resid %.1e | foot %6.2f constr %6.2f solve %7.2f "
      "eval64 %6.2f | off err %.4f | local %6.2f ms (wrong %zu, sites %zu+%zu pins, relaxed %zu, "
      "targets %zu, rounds %zu, after %zu) err %.4f",
      name, fp.size(), fp.cCount, l.l, l.centres, l.resid, med([](auto& s) { return s.foot; }),
      med([](auto& s) { return s.constr; }), med([](auto& s) { return s.solve; }),
      med([](auto& s) { return s.eval; }), l.errOff, med([](auto& s) { return s.local; }),
      l.corr.wrongBefore, l.corr.vertexSites, l.corr.pins, l.corr.relaxedPins,
      l.corr.targets.size(), l.corr.rounds, l.corr.wrongAfter, l.errLocal);
  std::printf(" | cpu foot %.2f constr %.2f local %.2f", med([](auto& s) { return s.footCpu; }),
              med([](auto& s) { return s.constrCpu; }), med([](auto& s) { return s.localCpu; }));
  if (global)
    std::printf(" | global %7.2f ms (%zu passes, %zu centres) err %.4f",
                med([](auto& s) { return s.global; }), l.passes, l.globalCentres, l.errGlobal);
  std::printf("\n");
  std::fflush(stdout);
}

int main(int argc, char** argv) {
  int reps = 5;
  bool noGlobal = false;
  std::string only;
  // the team's shared assets (not bundled: no licence is stated for the bust)
  std::string bustPath = "/work/shared/assets/gltf/static/nefertiti.glb";
  CLI::App app{
      "locshade-bench-refine: a stroke's solve and refinement on the CPU, the editor's "
      "global refinement (extend + re-evaluate all of D) against the local correction "
      "(edit/refine.h); medians in ms"};
  app.add_option("--reps", reps, "interleaved repetitions per stroke")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_flag("--no-global", noGlobal, "skip the global refinement (slow on large strokes)");
  app.add_option("--only", only,
                 "run the strokes whose name contains this: sphere/D2011, sphere/D8001, "
                 "sphere/D31921, full, band, bust");
  app.add_option("--solve-only", gSolveOnly, "time N solves of each stroke's constraints only")
      ->check(CLI::Range(0, 100000));
  app.add_option("--bust", bustPath, "the 50k-vertex nefertiti bust .glb (skipped when missing)")
      ->capture_default_str();
  app.add_flag("--two-scale", gTwoScale,
               "with --solve-only: greedy to the coarse tolerance, then the editor's constraint "
               "correction (session/settings.h), timed in its parts");
  CLI11_PARSE(app, argc, argv);
  if (gTwoScale && !std::getenv("TOL")) setenv("TOL", "1e-2", 0);
  const bool global = !noGlobal;
  auto want = [&](const std::string& n) {
    return only.empty() || n.find(only) != std::string::npos;
  };
  {
    const MeshRig sphere(bench::sphereScene(300'000), glm::dvec3(1, 0, 0));
    const double density = double(sphere.topo.weldedCount()) / (4.0 * M_PI);
    for (std::size_t d : {std::size_t{2011}, std::size_t{8001}, std::size_t{31921}}) {
      const std::string name = "sphere/D" + std::to_string(d);
      if (!want(name)) continue;
      const Geometry g = place(
          sphere, [](double r) { return bench::meridianArc(r, 2.0, bench::kStrokeTerm); },
          bench::strokeRadiusGuess(d, density, 2.0), d);
      report(name.c_str(), sphere, g, reps, global);
    }
    if (want("full")) {
      // the benchmark's search for l ~ 2,900 lands on |D| 22,298, l 2,848
      Geometry g;
      bench::searchFullStrokeAspect([&](double aspect) {
        g = place(
            sphere,
            [aspect](double r) { return bench::meridianArc(r, aspect, bench::kStrokeTerm); },
            bench::strokeRadiusGuess(bench::kFullStrokeD, density, aspect), bench::kFullStrokeD);
        const edit::Footprint fp = footprintOf(sphere, g);
        return edit::extractConstraints(fp, sphere.topo, sphere.positions(), sphere.termField(),
                                        sphere.zeroField(), 0.5, edit::BoundaryBrush::Light)
            .size();
      });
      report("full-D22k", sphere, g, reps, global);
    }
    if (want("band")) {
      // a long thin band: 120 radii of arc along the meridian, |D| ~ 20k
      const double aspect = 120.0;
      const Geometry g = place(
          sphere, [aspect](double r) { return bench::meridianArc(r, aspect, bench::kStrokeTerm); },
          bench::strokeRadiusGuess(20000, density, aspect), 20000);
      report("thin-band-20k", sphere, g, reps, global);
    }
  }
  if (want("bust") && !std::ifstream(bustPath)) {
    std::printf("bust-22k: skipped (%s not found; it is measured by path, not bundled)\n",
                bustPath.c_str());
  } else if (want("bust")) {
    const scene::Scene s = scene::load(bustPath);
    // light from the front-left; a broad stroke down the shaded side of the face
    const MeshRig bust(s, glm::dvec3(0.8, 0.2, 0.6));
    const glm::dvec3 a(-60, 60, 120), b(-60, -20, 120);
    const Geometry g = place(
        bust,
        [&](double r) {
          std::vector<glm::dvec3> p;
          const int n = std::max(2, int(std::ceil(glm::length(b - a) / r)) + 1);
          for (int k = 0; k < n; ++k) p.push_back(a + (b - a) * (double(k) / (n - 1)));
          return p;
        },
        20.0, 22318);
    report("bust-22k", bust, g, reps, global);
  }
  return 0;
}
