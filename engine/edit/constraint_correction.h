#pragma once
// The fine half of a two-scale fit of a boundary stroke's constraint points:
// a coarse RBF f (eq. 7; greedy centres to a coarse tolerance, so few of
// them) is corrected by a compactly supported sum
//
//   g(x) = Σ_j c_j ψ(‖x − x_j‖ / ρ)   (Wendland ψ₃,₁, edit/wendland.h),
//
// with a centre at every constraint point, fitted so that f + g interpolates
// every point: g(x_j) = y_j − f(x_j). The coarse fit carries the offset's
// shape across the region; g carries what a surface rougher than the RBF
// can follow at few centres (the term along a scanned face's boundary
// varies at the scale of its triangles), and is 0 farther than ρ from the
// points, so it costs a sparse solve and is evaluated only near them.
//
// Why: with φ = r, centres needed to meet a tolerance follow the roughness
// of the values, not the size of D. A broad stroke on a 50k-vertex bust
// (l = 2,940) kept 1,601 centres at 1e-3 (a solve of ~50 ms here, ~m³/3),
// the same |D| on a sphere 417; at 1e-2 the bust needs about 660.
//
// Points closer than kCorrectionMerge·ρ to an earlier one share its centre
// (the first one's residual): the pair's system would be near singular,
// and their residuals differ by ~|∇(y − f)|·kCorrectionMerge·ρ, far below
// any tolerance. Callers report the residual over every point.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "edit/fields.h"
#include "edit/footprint.h"
#include "mesh/topology.h"

namespace locshade::edit {

inline constexpr double kCorrectionMerge = 1e-3;

struct ConstraintCorrection {
  double support = 0.0;             // ρ, world units
  std::vector<glm::dvec3> centres;  // one per group of points closer than kCorrectionMerge·ρ
  std::vector<double> weights;
  std::size_t merged = 0;  // points that share an earlier point's centre
  // max_i |y_i − f(x_i) − g(x_i)| over every point given (fp64): the solve's
  // rounding at the centres, the residual differences within a group at the
  // points merged into one.
  double residual = 0.0;
  bool empty() const { return centres.empty(); }
};

// points: the constraint points (world units) the coarse fit was solved for;
// residuals: y_i − f(x_i) per point, fp64. support: ρ > 0, world units.
// Deterministic (no threads). Throws locshade::Error (Runtime) when the
// sparse system is not positive definite (which the merge prevents).
ConstraintCorrection fitConstraintCorrection(std::span<const glm::dvec3> points,
                                             std::span<const double> residuals, double support);

// g at every point of x that lies within ρ of a centre: indices into x
// (ascending) and the values there (fp64, the same bits as
// evaluateCorrection: each sums its centres in ascending order). Points
// farther from every centre have g = 0. O(|x| log |x| + centres · points
// per support).
struct CorrectionValues {
  std::vector<std::uint32_t> indices;
  std::vector<double> values;
};
CorrectionValues correctionAt(const ConstraintCorrection& correction,
                              std::span<const glm::dvec3> x);

// g(x) in fp64, a plain loop over every centre: the reference.
double evaluateCorrection(const ConstraintCorrection& correction, glm::dvec3 x);

// The median length of the welded edges from every `stride`-th vertex of D
// (in local order) to its neighbours in D: the mesh's scale where the
// stroke lands, for the correction's support. 0 when D has no edge.
double medianEdgeLength(const Footprint& footprint, const mesh::Topology& topology,
                        const PositionField& positions, std::size_t stride = 8);

}  // namespace locshade::edit
