#include "bench_common.h"

#include <algorithm>
#include <cmath>
#include <iomanip>

namespace locshade::bench {

std::size_t repsFor(double warmupMs, std::size_t reps, double budgetMs) {
  if (warmupMs <= 0.0) return reps;
  if (warmupMs > 2.0 * budgetMs) return 0;  // the warm-up run is the one sample
  // at least 3 while 3 runs take at most twice the budget, else 1
  const auto fit = static_cast<std::size_t>(budgetMs / warmupMs);
  const std::size_t floor = warmupMs * 3.0 <= 2.0 * budgetMs ? 3 : 1;
  return std::clamp<std::size_t>(fit, std::min(floor, reps), reps);
}

double maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return -1.0;
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(double(a[i]) - double(b[i])));
  return m;
}

SceneRig::SceneRig(gpu::Context& context, scene::Scene s) : scene(std::move(s)) {
  render::RenderSettings settings;
  settings.width = 64;  // the benchmark never rasterises; keep the target small
  settings.height = 36;
  renderer = std::make_unique<render::Renderer>(context, scene, settings);
}

std::size_t SceneRig::vertexCount() const {
  std::size_t n = 0;
  for (const scene::Instance& inst : scene.instances) n += scene.primitive(inst).vertexCount();
  return n;
}

CsvWriter::CsvWriter(const std::string& path) : out_(path) {
  out_ << "section,case,variant,path,mesh_vertices,d_vertices,c_vertices,constraints_extracted,"
          "constraint_points,centres,refine_passes,reps,pose_ms,bvh_ms,footprint_ms,constraints_ms,"
          "solve_ms,evaluation_ms,smoothing_ms,transfer_ms,total_ms,cpu_ms,residual,frac_c_ok,"
          "region_error,max_abs_delta_o,method\n";
}

void CsvWriter::write(const Row& r) {
  const auto num = [&](double v) -> std::ostream& {
    if (v < 0.0) return out_ << "";
    return out_ << std::setprecision(6) << v;
  };
  std::string method = r.method;
  std::replace(method.begin(), method.end(), ',', ';');
  out_ << r.section << ',' << r.caseName << ',' << r.variant << ',' << r.path << ','
       << r.meshVertices << ',' << r.dVertices << ',' << r.cVertices << ',' << r.extracted << ','
       << r.solved << ',' << r.centres << ',' << r.refinePasses << ',' << r.reps << ',';
  for (double v : {r.ms.pose, r.ms.bvh, r.ms.footprint, r.ms.constraints, r.ms.solve,
                   r.ms.evaluation, r.ms.smoothing, r.ms.transfer, r.ms.total, r.ms.cpu, r.residual,
                   r.fracCOk, r.regionError, r.maxDeltaO}) {
    num(v) << ',';
  }
  out_ << '"' << method << "\"\n";
}

}  // namespace locshade::bench
