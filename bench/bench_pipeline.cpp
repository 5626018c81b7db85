#include "bench_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "error.h"
#include "session/editor.h"
#include "shaders/layout.h"
#include "shaders/rbf_eval_ssbo_comp.h"

namespace locshade::bench {

namespace layout = gpu::layout;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::vector<edit::ConstraintPoint> thin(const std::vector<edit::ConstraintPoint>& points,
                                        const Variant& v) {
  if (v.thinTo > 0) return farthestSubset(points, std::min(v.thinTo, points.size()));
  switch (v.thinning) {
    case Thinning::None:
      return points;
    case Thinning::EveryK: {
      const auto k = static_cast<std::size_t>(std::max(1.0, v.thinParam));
      std::vector<edit::ConstraintPoint> out;
      for (std::size_t i = 0; i < points.size(); i += k) out.push_back(points[i]);
      return out;
    }
    case Thinning::Farthest: {
      const auto count = static_cast<std::size_t>(
          std::ceil(std::clamp(v.thinParam, 0.0, 1.0) * static_cast<double>(points.size())));
      return farthestSubset(points, std::max<std::size_t>(1, count));
    }
  }
  return points;
}

edit::RbfFit solve(std::span<const edit::ConstraintPoint> points, const Variant& v) {
  std::vector<glm::dvec3> xs(points.size());
  std::vector<double> ys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    xs[i] = points[i].position;
    ys[i] = points[i].value;
  }
  const bool greedy =
      v.solver == Solver::Greedy || (v.denseLimit > 0 && points.size() > v.denseLimit);
  if (greedy) {
    edit::RbfGreedyOptions options;
    options.fit.solver = v.dense;
    return edit::solveRbfGreedy(xs, ys, v.greedyTolerance, options);
  }
  edit::RbfOptions options;
  options.solver = v.dense;
  return edit::solveRbf(xs, ys, options);
}

double maxResidual(const edit::RbfFit& fit, std::span<const edit::ConstraintPoint> points) {
  double r = 0.0;
  for (const edit::ConstraintPoint& p : points)
    r = std::max(r, std::abs(edit::evaluateRbf(fit, p.position) - p.value));
  return r;
}

}  // namespace

GpuEvaluator::GpuEvaluator(gpu::Context& context)
    : context_(context),
      pass_(context),
      ssbo_(context, locshade_spv_rbf_eval_ssbo_comp, 4, sizeof(layout::RbfPush),
            "bench rbf_eval_ssbo") {}

void GpuEvaluator::evaluate(const gpu::Buffer& positions, const glm::dmat4& model,
                            const edit::RbfFit& fit, std::span<const glm::uvec2> targets,
                            gpu::Buffer& out, std::uint32_t columns, std::uint32_t column) {
  pass_.evaluate(positions, model, fit, targets, out, columns, column);
}

void GpuEvaluator::dispatch(const gpu::Buffer& positions, const gpu::Buffer& targets,
                            const session::RbfCentres& centres, gpu::Buffer& out,
                            const glm::mat4& model, std::uint32_t targetCount) {
  context_.submit([&](VkCommandBuffer cb) {
    pass_.record(cb, positions, glm::dmat4(model), targets, targetCount, centres, out, 1, 0);
  });
}

void GpuEvaluator::dispatchSsbo(const gpu::Buffer& positions, const gpu::Buffer& targets,
                                const gpu::Buffer& centres, gpu::Buffer& out,
                                const glm::mat4& model, const glm::vec4& poly,
                                std::uint32_t targetCount, std::uint32_t centreCount) {
  layout::RbfPush push{};
  push.model = model;
  push.poly = poly;
  push.counts = glm::uvec4(targetCount, centreCount, 0u, 1u);
  const std::uint32_t invocations = gpu::groupsFor(targetCount, layout::kRbfPointsPerInvocation);
  context_.submit([&](VkCommandBuffer cb) {
    ssbo_.dispatch(cb, {&positions, &targets, &centres, &out}, &push,
                   gpu::groupsFor(invocations, layout::kGroupSize));
    gpu::passBarrier(cb);
  });
}

edit::Footprint strokeFootprint(const StrokeFields& f, const StrokeGeometry& g) {
  return edit::computeFootprint(*f.topology, f.positions, g.centreline, g.seeds, g.radius,
                                g.radius + g.band);
}

StrokeOutcome runStroke(GpuEvaluator& gpu, const StrokeFields& f, const StrokeGeometry& g,
                        const Variant& v) {
  const mesh::Topology& topo = *f.topology;
  StrokeOutcome r;
  // the keyframe column the pass writes (the editor's is allocated already)
  gpu::Buffer out;
  std::vector<float> cpuOut;
  if (v.gpu)
    out = gpu::Buffer(gpu.context(), std::max<VkDeviceSize>(4 * topo.weldOf.size(), 16),
                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "bench offsets");
  else
    cpuOut.assign(topo.weldOf.size(), 0.0f);
  const float* newData = v.gpu ? out.as<float>().data() : cpuOut.data();
  const edit::FloatField current{newData, 1, 0};

  const auto start = Clock::now();
  auto t = Clock::now();
  const edit::Footprint fp = strokeFootprint(f, g);
  r.ms.footprint = msSince(t);
  r.cVertices = fp.cCount;
  r.dVertices = fp.size();
  if (fp.cCount == 0) throw Error("bench: the painted area holds no vertex");

  t = Clock::now();
  std::vector<edit::ConstraintPoint> all =
      edit::extractConstraints(fp, topo, f.positions, f.term, f.offset, g.threshold, g.brush);
  r.extracted = all.size();
  const bool hasBoundary = std::any_of(all.begin(), all.end(), [](const auto& p) {
    return p.kind == edit::ConstraintPoint::Kind::Boundary;
  });
  if (!hasBoundary) throw Error("bench: the stroke yields no boundary constraint");
  std::vector<edit::ConstraintPoint> points = thin(all, v);
  r.ms.constraints = msSince(t);

  t = Clock::now();
  std::vector<glm::uvec2> targets;
  for (std::uint32_t w : fp.vertices)
    for (std::uint32_t c : topo.copiesOf(w)) targets.emplace_back(c, topo.representative[w]);
  r.ms.transfer = msSince(t);

  edit::RbfFit fit;
  for (std::size_t pass = 0;; ++pass) {
    t = Clock::now();
    fit = solve(points, v);
    r.ms.solve += msSince(t);
    t = Clock::now();
    if (v.gpu) {
      gpu.evaluate(*f.positionBuffer, f.model, fit, targets, out);
    } else {
      for (const glm::uvec2& tv : targets)
        cpuOut[tv.x] = static_cast<float>(edit::evaluateRbf(fit, f.positions.at(tv.y)));
    }
    r.ms.evaluation += msSince(t);
    if (!v.refine || pass == session::kMaxRefinePasses) break;
    t = Clock::now();
    const std::vector<edit::ConstraintPoint> extra = edit::refinementPoints(
        fp, topo, f.positions, f.term, f.offset, current, g.threshold, g.brush);
    r.ms.constraints += msSince(t);
    if (extra.empty()) break;
    const double tol = edit::kConstraintMergeTolerance * fp.radius;
    points.insert(points.end(), extra.begin(), extra.end());
    points = edit::mergeConstraints(points, tol);
    all.insert(all.end(), extra.begin(), extra.end());
    all = edit::mergeConstraints(all, tol);
    r.refinePasses = pass + 1;
  }
  r.ms.total = msSince(start);

  const edit::RegionMetrics m =
      edit::regionMetrics(fp, topo, f.term, f.offset, current, g.threshold, g.brush);
  r.fracCOk = m.fracCOk;
  r.regionError = m.regionError;
  r.centres = fit.centres.size();
  r.method = fit.method;
  r.residual = maxResidual(fit, all);
  r.region = fp.vertices;
  r.offsets.resize(fp.size());
  for (std::size_t i = 0; i < fp.size(); ++i)
    r.offsets[i] = current.at(topo.representative[fp.vertices[i]]);
  return r;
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
