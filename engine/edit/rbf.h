#pragma once
// The offset function of the paper's section 3.3 (eq. 7): a radial basis
// function interpolant with φ(r) = r and a linear polynomial tail on R³,
//
//   f(x) = Σ_i w_i ‖x − x_i‖ + P(x),   with Σ_i w_i p(x_i) = 0 for every p in
//   the polynomial basis (the side conditions that make the fit unique),
//
// fitted so that f(x_i) = y_i at the constraint points x_i.
//
// How it is solved (see /work/shared/guide/pitfalls.md, "The RBF system"):
// - Coordinates are translated to the centroid and divided by one uniform
//   scale (the largest distance of a point from the centroid), u = (x − c)/s.
//   φ = r is radial and the interpolant is scale-equivariant, so the fit does
//   not depend on units or placement beyond rounding.
// - Points closer than RbfOptions::mergeDistance (relative to s) are merged
//   into the first of them when their values agree; when they conflict the
//   fit throws locshade::Error, unless a regularisation λ > 0 asks for a
//   smoothing (least-squares) fit, which keeps them all.
// - The rank of the polynomial block is found by PCA of the centred points:
//   a principal axis whose RMS extent is at most RbfOptions::flatness (relative
//   to s) is dropped. The basis is {1, u·a_1, …} over the axes kept: 4 terms
//   for points spread in 3D, 3 for (near-)coplanar points, 2 for collinear
//   ones, 1 for a single point. A linear function along a dropped axis is not
//   reproduced exactly, but nothing is extrapolated along it either (a full
//   basis on coplanar points is singular, and per-axis scaling blows up just
//   off the plane).
// - The default solver is the null-space method: a Householder QR of the
//   polynomial block P (l×k), Q₂ its orthogonal complement, a Cholesky (LLT)
//   of the reduced matrix −Q₂ᵀ(A − λI)Q₂, which is positive definite for
//   distinct points because φ = r is conditionally negative definite of
//   order 1 and the constant is always in the basis. LDLT is the fallback if
//   LLT fails. Cost O(l³): about right for l up to a few thousand;
//   solveRbfGreedy fits large sets with fewer centres.
// - FullPivLU and ColPivHouseholderQR on the full saddle-point system
//   [[A − λI, P], [Pᵀ, 0]] are there for comparison (same reduced basis).
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace locshade::edit {

enum class RbfSolver {
  NullSpace,  // QR of P, then LLT of −Q₂ᵀAQ₂ (LDLT fallback): the default
  FullPivLU,  // rank-revealing LU of the full saddle system (slow: for comparison)
  ColPivQR,   // column-pivoting Householder QR of the full saddle system
};

struct RbfOptions {
  RbfSolver solver = RbfSolver::NullSpace;
  // λ ≥ 0, in normalised units (coordinates divided by the fit's scale, so a
  // given λ smooths the same way at any scene scale). The system solved is
  // (A − λI)w + Pc = y (φ = +r makes A − λI, not A + λI, the stable sign);
  // the fit then no longer interpolates: f(x_i) = y_i + λ·w_i·scale.
  double regularisation = 0.0;
  // Points closer than this (relative to the scale) are treated as one.
  double mergeDistance = 1e-9;
  // Values of merged points "agree" when they differ by at most this times
  // max(1, max_i |y_i|).
  double valueTolerance = 1e-8;
  // A principal axis with RMS extent at most this (relative to the scale)
  // is dropped from the polynomial basis (near-coplanar / collinear points).
  // The tail's slope along a thin axis is fitted to tiny differences: for
  // O(1) values on points of RMS thickness e it reaches ~3e-3/e (measured:
  // 886 at e = 2e-6, 27 at 6e-5, 3 at 6e-4), which shows as a jump just off
  // the points. 1e-3 bounds that slope by a few units per scale, and costs
  // only exact linear reproduction along an axis that thin.
  double flatness = 1e-3;
};

struct RbfFit {
  // Normalisation used for the solve: u = (x − centre) / scale.
  glm::dvec3 centre{0.0};
  double scale = 1.0;
  // The centres x_i (world space, copied from the input points) and their
  // weights w_i, such that the RBF sum is Σ_i weights[i] · ‖x − centres[i]‖
  // with x in world units. sourceIndex[i] is the index of centres[i] in the
  // input. For the GPU, upload centres[i] − centre computed in double, and
  // evaluate with polyCentred (fp32 error grows with distance from the origin).
  std::vector<glm::dvec3> centres;
  std::vector<double> weights;
  std::vector<std::size_t> sourceIndex;
  // The linear tail in world coordinates: P(x) = poly.x + poly.y·x.x +
  // poly.z·x.y + poly.w·x.z.
  glm::dvec4 poly{0.0};
  // The same tail relative to the centre: P(x) = polyCentred.x +
  // dot(polyCentred.yzw, x − centre). Prefer it for evaluation.
  glm::dvec4 polyCentred{0.0};
  // max_i |f(x_i) − y_i| over every input point (merged ones included),
  // evaluated in fp64 with evaluateRbf.
  double residual = 0.0;
  // Estimated 1-norm condition number of the matrix factorised (the reduced
  // SPD matrix for NullSpace, the saddle matrix for the others; normalised
  // units); 1 when there is nothing to factorise.
  double conditionEstimate = 1.0;
  // Size of the polynomial basis: 4 (spread in 3D), 3 (coplanar), 2
  // (collinear), 1 (a single point).
  int polynomialRank = 4;
  double regularisation = 0.0;   // λ used (normalised units)
  std::size_t mergedPoints = 0;  // input points merged into another one
  std::string method;            // e.g. "null-space LLT"
};

// Fits f to the constraints f(points[i]) = values[i]. points and values have
// the same, non-zero length; all finite. Throws locshade::Error on bad input,
// on coincident points with conflicting values (when λ = 0), and on a system
// too singular to solve.
RbfFit solveRbf(std::span<const glm::dvec3> points, std::span<const double> values,
                const RbfOptions& options = {});
RbfFit solveRbf(std::span<const glm::dvec3> points, std::span<const double> values,
                RbfSolver solver, double regularisation = 0.0);

// Greedy centre selection (Carr et al. 2001): fit a farthest-point sample of
// the points, evaluate the residual at every point, add points whose
// residual exceeds the tolerance (RbfGreedyOptions::selection), and repeat until every residual is
// at most `tolerance` (absolute, in the units of the values) or the centre cap is reached. When a
// round would take more than denseFraction of the points, it fits them all at once instead (a dense
// solve is then cheaper than more rounds), which bounds the greedy path at about 1.3× the dense
// solve. φ = r converges slowly: at tolerance 1e-4 a smooth offset sampled densely along boundary
// curves still needs most of a few thousand points; at 1e-3 far fewer. The result reports its
// residual over all points; compare it with the tolerance to see whether the cap stopped it. Which
// points above tolerance a greedy round adds as centres. Spread is the default: worst-first picks
// cluster where the residual peaks and fix the same error several times over; measured
// (locshade-bench-refine
// --solve-only, tolerance 1e-3, CPU ms): full-fidelity stroke 780 -> 417
// centres, 21.6 -> 10.5 ms; a broad stroke on a 50k-vertex bust 2,031 ->
// 1,577 centres, 182 -> 103 ms; a 120-radii thin band 5,857 -> 3,155
// centres; the 32k Table 1 stroke 366 -> 325 centres.
enum class RbfGreedySelection {
  Worst,   // the largest residuals first (Carr et al. 2001)
  Spread,  // farthest first from the centres, among the points above tolerance
};

struct RbfGreedyOptions {
  RbfOptions fit;                    // how each subset is fitted
  std::size_t initialCentres = 256;  // size of the first farthest-point sample
  std::size_t maxCentres = 0;        // cap on the centres; 0: no cap (all points)
  double growth = 0.25;        // add up to this fraction of the centres per round (at least 32)
  double denseFraction = 0.5;  // refit path only: fit every point beyond this (>= 1: never)
  // Grow one Cholesky factor in an anchor-point null-space basis (rbf.cpp,
  // IncrementalFit): the run costs about one factorisation of its final size.
  // false, or a factorisation that fails, refits every round instead (the
  // orthogonal null-space method, with the dense switch above).
  bool incremental = true;
  // Incremental path only (the refit path takes the worst points).
  RbfGreedySelection selection = RbfGreedySelection::Spread;
};
inline constexpr double kDefaultRbfTolerance = 1e-4;
RbfFit solveRbfGreedy(std::span<const glm::dvec3> points, std::span<const double> values,
                      double tolerance = kDefaultRbfTolerance,
                      const RbfGreedyOptions& options = {});

// The same fit, kept so that more constraint points can join later (the
// editor's refinement passes): extend() continues the greedy rounds from the
// current centres and Cholesky factor instead of starting again, so the fit
// after extend() is what a greedy run that had the points from the start and
// chose the same centres would give. Points are normalised with the first
// solve's centre and scale.
class RbfGreedySolver {
 public:
  RbfGreedySolver(std::span<const glm::dvec3> points, std::span<const double> values,
                  double tolerance = kDefaultRbfTolerance, const RbfGreedyOptions& options = {});
  ~RbfGreedySolver();
  RbfGreedySolver(const RbfGreedySolver&) = delete;
  RbfGreedySolver& operator=(const RbfGreedySolver&) = delete;

  const RbfFit& fit() const;
  // Adds constraint points (finite; throws locshade::Error otherwise) and
  // refits. Returns false, changing nothing, when a point lies within the
  // merge distance of another (it would need merging) or when the first solve
  // fell back to refitting: solve afresh then. A factorisation failure during
  // the extension falls back to refitting every point, as in the first solve.
  bool extend(std::span<const glm::dvec3> points, std::span<const double> values);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// f(x) in fp64, x in world units: the reference for GPU evaluation.
double evaluateRbf(const RbfFit& fit, glm::dvec3 x);
// The same at every point of x, bit-identical to the one above per point,
// vectorised and on two threads for large batches (edit/rbf_sum.h).
std::vector<double> evaluateRbf(const RbfFit& fit, std::span<const glm::dvec3> x);

}  // namespace locshade::edit
