#pragma once
// Local refinement of a boundary stroke (stroke-log spec, "Refinement"):
// instead of adding the vertices left in the wrong state to the global RBF
// and solving and evaluating it again over all of D (a pass that can repeat
// up to 8 times and grows the global fit towards a dense one), a small
// correction g is fitted on top of the first fit f₀,
//
//   o(v) = f₀(v) + g(v),   g(x) = Σ_j c_j ψ(‖x − x_j‖ / ρ),
//   ψ(s) = (1 − s)⁴ (4s + 1) for s < 1, else 0   (Wendland ψ₃,₁, C², positive
//   definite on R³, so the interpolation matrix is sparse and SPD),
//
// with a support ρ of a few edge lengths, so g is exactly 0 farther than ρ
// from its centres and is evaluated only where the state can change.
//
// What it fits (the sites x_j are its centres):
// - vertex sites: the vertices of D in the wrong state under f₀ (C: not in
//   the painted state; D − C: state changed from term + o_k), and then every
//   vertex that g itself pushes to the wrong side, or to within kStateGuard
//   of the threshold; each is valued to end `margin` past the threshold on
//   its intended side: g(v) = threshold − term(v) ± margin − f₀(v);
// - pins: the keep constraint points (KeepOuter on ∂D, KeepShade on
//   ∂B_k ∩ (D − C)) within ρ of a site, valued g = 0, so the paper's eq. 5
//   keep constraints still hold there. A pin closer than kPinGap·ρ to a
//   vertex site is relaxed (dropped) and counted: a vertex's state wins over
//   an exact keep value, and a pin that close would force a steep dipole.
// Rounds repeat (add sites, re-solve the sparse system, re-check only the
// vertices within ρ of a site) until no vertex is wrong, at most maxRounds.
//
// Invariants (tests/edit_refine_test.cpp): vertices outside D are never
// targets; every vertex site ends `margin` past the threshold on its side;
// every target ends in its intended state; every vertex of D that is not a
// target keeps f₀ exactly (g = 0 there); every pin has g = 0 (to rounding);
// the result depends only on the inputs (deterministic, no threads).
// Cost: O(|D|) to find the wrong vertices and bin D into a grid of cell ρ,
// then per round a sparse Cholesky of the sites (a few nonzeros per row) and
// sums over the sites within ρ of each candidate: ∝ the corrected area, not
// |D| × centres.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "edit/constraints.h"
#include "edit/fields.h"
#include "edit/footprint.h"
#include "edit/wendland.h"
#include "mesh/topology.h"

namespace locshade::edit {

// Support of the correction in units of the median length of the edges
// around the first wrong vertices. 1.5: at the median edge ψ(1/1.5) = 0.044,
// so a bump reaches into its vertex's one-ring triangles (g is continuous
// there, not a spike that ends at the vertex) while a neighbour moves by at
// most ~4% of it and seldom flips. Larger supports cascade: wrong vertices
// beget wrong neighbours round after round (locshade-bench-refine, 32k
// stroke: 5 rounds at 1.5, 7 at 2.0, the 16-round cap at 2.5 with 2-6× the
// cost; 1.2 is cheaper still but barely reaches the ring).
inline constexpr double kRefineSupport = 1.5;
// A vertex that the correction moves and leaves closer than this to the
// threshold (term units) becomes a site: the GPU adds g in fp32, whose error
// (a few × 1e-7 · (|f₀| + Σ|c_j|)) must not flip it. 1e-4 is 100× that
// error for sums of magnitude 10 and 1/200 of refinement's margin.
inline constexpr double kStateGuard = 1e-4;
// Pins closer than this × ρ to a vertex site are relaxed (see above): at a
// gap of δρ the Wendland pair's smallest eigenvalue is ~10δ², so a value
// jump Δ across the gap makes a dipole of ~Δ/(7δ) nearby; 0.15 keeps it
// about Δ.
inline constexpr double kPinGap = 0.15;

struct LocalRefineOptions {
  double margin = kRefineMargin;    // term units past the threshold at vertex sites
  double support = kRefineSupport;  // ρ in median edge lengths
  std::size_t maxRounds = 16;       // each round only grows the site set; measured 1-5
  // A vertex that g moves and leaves closer than this to the threshold
  // becomes a site (at least kStateGuard).
  double protect = kStateGuard;
};

struct LocalCorrection {
  // g(x) = Σ_j weights[j] · ψ(‖x − centres[j]‖ / support), world units.
  // Empty when f₀ left nothing wrong.
  double support = 0.0;
  std::vector<glm::dvec3> centres;
  std::vector<double> weights;
  // The first vertexSites centres are vertices of D: siteVertices[j] is the
  // local index of centres[j]; the centres after them are pins.
  std::vector<std::uint32_t> siteVertices;
  // The local indices of D (ascending) within `support` of a centre: the
  // only vertices whose offset changes; values[i] = g at targets[i] (fp64).
  std::vector<std::uint32_t> targets;
  std::vector<double> values;

  std::size_t wrongBefore = 0;  // vertices of D in the wrong state under f₀
  std::size_t wrongAfter = 0;   // ... under f₀ + g (0 unless maxRounds stopped it)
  std::size_t vertexSites = 0;  // centres at vertices of D
  std::size_t pins = 0;         // centres at keep constraint points (g = 0)
  std::size_t relaxedPins = 0;  // keep points within kPinGap·ρ of a vertex site
  std::size_t rounds = 0;
};

// footprint, topology, positions, term, oldOffset, threshold, brush: as for
// refinementPoints (edit/constraints.h). firstFit: f₀ per local index of the
// footprint (footprint.size() values), as the first evaluation stored it.
// constraints: the stroke's constraint points (extractConstraints); only the
// Keep kinds are used, as pins. Throws locshade::Error when the sparse system
// is not positive definite (coincident sites, which the pin gap prevents).
LocalCorrection fitLocalCorrection(const Footprint& footprint, const mesh::Topology& topology,
                                   const PositionField& positions, const FloatField& term,
                                   const FloatField& oldOffset, std::span<const double> firstFit,
                                   std::span<const ConstraintPoint> constraints, double threshold,
                                   BoundaryBrush brush, const LocalRefineOptions& options = {});

// What the editor writes after a correction: the new offset f₀ + g of each
// target, rounded to fp32 as the keyframe buffer stores it, once per glTF
// copy of its welded vertex (copies[k] gets values[k]): the entries and
// values of one scatter pass (shaders/scatter.comp), or of a host write.
struct RefinedOffsets {
  std::vector<std::uint32_t> copies;  // glTF vertices
  std::vector<float> values;
};
RefinedOffsets refinedOffsets(const Footprint& footprint, const mesh::Topology& topology,
                              std::span<const double> firstFit, const LocalCorrection& correction);

// ψ(s) of the correction (s = r / ρ ≥ 0): edit::wendland (edit/wendland.h).
// g(x) in fp64, x in world units: the reference for a GPU evaluation.
double evaluateCorrection(const LocalCorrection& correction, glm::dvec3 x);

}  // namespace locshade::edit
