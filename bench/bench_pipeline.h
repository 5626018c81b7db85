#pragma once
// A boundary stroke run from the editing library's own pieces (footprint,
// constraints, RBF solve, refinement) with the GPU evaluation pass of
// shaders/rbf_eval.comp, so that the benchmark can time each phase and try
// variants the editor does not expose: constraint thinning, other solvers,
// greedy centres, fp64 CPU evaluation. Editor::apply runs the same steps in
// the same order for the default variant (thinning none, null-space solver
// up to 2,000 points, greedy above, GPU evaluation, refinement on).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "edit/constraints.h"
#include "edit/fields.h"
#include "edit/footprint.h"
#include "edit/rbf.h"
#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/pipeline.h"
#include "mesh/topology.h"
#include "session/rbf_pass.h"

namespace locshade::bench {

// The GPU evaluation of a fit, as the editor does it (session::RbfPass:
// centres in uniform-buffer chunks, targets uploaded to fresh buffers, one
// submit + wait), and the storage-buffer shader it replaced, for comparison.
class GpuEvaluator {
 public:
  explicit GpuEvaluator(gpu::Context& context);
  // positions: the instance's shaded positions (3 floats per glTF vertex);
  // model: positions buffer -> world (identity for deformed instances).
  // targets: (index written in `out`, glTF vertex read). out: `columns`
  // floats per written index; column `column` is written.
  void evaluate(const gpu::Buffer& positions, const glm::dmat4& model, const edit::RbfFit& fit,
                std::span<const glm::uvec2> targets, gpu::Buffer& out, std::uint32_t columns = 1,
                std::uint32_t column = 0);
  // The editor's dispatches alone on buffers already uploaded (record +
  // submit + wait); u = model · p, one column.
  void dispatch(const gpu::Buffer& positions, const gpu::Buffer& targets,
                const session::RbfCentres& centres, gpu::Buffer& out, const glm::mat4& model,
                std::uint32_t targetCount);
  // The same with bench/rbf_eval_ssbo.comp: centres as vec4(x − origin, w)
  // in a storage buffer, one dispatch.
  void dispatchSsbo(const gpu::Buffer& positions, const gpu::Buffer& targets,
                    const gpu::Buffer& centres, gpu::Buffer& out, const glm::mat4& model,
                    const glm::vec4& poly, std::uint32_t targetCount, std::uint32_t centreCount);
  const session::RbfPass& pass() const { return pass_; }
  gpu::Context& context() { return context_; }

 private:
  gpu::Context& context_;
  session::RbfPass pass_;
  gpu::ComputePipeline ssbo_;
};

// What a stroke reads: the welded graph, posed positions, the shading term
// and the keyframe offsets before the stroke, all per glTF vertex.
struct StrokeFields {
  const mesh::Topology* topology = nullptr;
  edit::PositionField positions;
  edit::FloatField term;
  edit::FloatField offset;
  const gpu::Buffer* positionBuffer = nullptr;  // for the GPU pass
  glm::dmat4 model{1.0};                        // positionBuffer -> world
};

// A boundary stroke resolved on one instance (world space, the stroke's frame).
struct StrokeGeometry {
  std::vector<glm::dvec3> centreline;
  std::vector<std::uint32_t> seeds;  // welded vertices
  double radius = 0.0;
  double band = 0.0;
  edit::BoundaryBrush brush = edit::BoundaryBrush::Light;
  double threshold = 0.5;
};

enum class Thinning {
  None,      // every extracted constraint point
  EveryK,    // every k-th point in extraction order
  Farthest,  // a farthest-point subset of a fraction of the points
};
enum class Solver { Dense, Greedy };

struct Variant {
  std::string name;
  Thinning thinning = Thinning::None;
  double thinParam = 1.0;  // k for EveryK, fraction for Farthest
  // Thin to this many points by farthest-point sampling (0: thinParam rules).
  std::size_t thinTo = 0;
  Solver solver = Solver::Dense;
  edit::RbfSolver dense = edit::RbfSolver::NullSpace;
  double greedyTolerance = 1e-4;
  // Dense up to this many points and greedy above (the editor's rule), when
  // solver is Dense; 0: always dense.
  std::size_t denseLimit = 0;
  bool gpu = true;  // fp32 rbf_eval pass; else fp64 evaluateRbf on the CPU
  bool refine = true;
};

struct PhaseMs {
  double footprint = 0.0, constraints = 0.0, solve = 0.0, evaluation = 0.0, smoothing = 0.0,
         transfer = 0.0, total = 0.0;
};

struct StrokeOutcome {
  PhaseMs ms;
  std::size_t cVertices = 0, dVertices = 0;
  std::size_t extracted = 0;  // constraint points extracted (before thinning)
  std::size_t centres = 0;    // RBF centres of the final fit
  std::size_t refinePasses = 0;
  // max |f(x_i) − y_i| in fp64 over every point the last fit was asked to
  // honour before thinning (extracted + refinement points).
  double residual = 0.0;
  double fracCOk = 0.0, regionError = 0.0;
  std::vector<std::uint32_t> region;  // D, welded ids ascending
  std::vector<double> offsets;        // new offset per local index of D
  std::string method;
};

// Runs one boundary stroke: footprint, constraints, thinning, solve,
// evaluation, refinement; metrics against the stroke's intent. The offset
// field is not modified. Throws locshade::Error when the stroke yields no
// boundary constraint or the solve fails.
StrokeOutcome runStroke(GpuEvaluator& gpu, const StrokeFields& fields,
                        const StrokeGeometry& geometry, const Variant& variant);

// The footprint alone (to size strokes).
edit::Footprint strokeFootprint(const StrokeFields& fields, const StrokeGeometry& geometry);

// Farthest-point subset of `count` constraint points, first the one farthest
// from their centroid; in the order chosen.
std::vector<edit::ConstraintPoint> farthestSubset(std::span<const edit::ConstraintPoint> points,
                                                  std::size_t count);

// The RBF sum Σ_j w_j ‖p_i − c_j‖ in fp32 for every point, as a plain C++
// loop (8 points per pass over the centres, vectorised by the compiler; no
// intrinsics) split over `threads` std::threads created per call: the
// yardstick the issue compares the GPU pass with.
void cpuSumFp32(std::span<const glm::vec3> points, std::span<const glm::vec4> centres,
                std::span<float> out, unsigned threads);

}  // namespace locshade::bench
