#pragma once
// Constraint points for a boundary stroke (paper section 3.3, Fig. 3, eq. 5;
// stroke-log spec, "Boundary constraints", "Keep constraints",
// "Refinement"), and the metrics that say how well an edit honoured C.
//
// The state of a point is lit when term + offset ≥ threshold (eq. 1, 6). The
// light brush wants C lit (B_{k+1} = B_k ∪ C_k), the dark brush wants C dark
// (B_{k+1} = B_k − C_k); D − C keeps its state.
//
// Edges are those of the welded graph; a welded vertex w reads position, term
// and offset at topology.representative[w]. Every function here costs
// O(|D| · valence) and allocates nothing sized by the mesh.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "edit/fields.h"
#include "edit/footprint.h"
#include "mesh/topology.h"

namespace locshade::edit {

enum class BoundaryBrush { Light, Dark };

struct ConstraintPoint {
  enum class Kind {
    Boundary,   // on ∂C, x ∉ B_k (light) or x ∈ B_k (dark): threshold − term(x)
    KeepOuter,  // on ∂D: o_k(x)
    KeepShade,  // on ∂B_k ∩ (D − C): o_k(x)
    Refine,     // a vertex pushed past the threshold by refinementPoints
  };
  glm::dvec3 position{0.0};  // world space at the stroke's frame
  double value = 0.0;        // the offset the new function must take at position
  Kind kind = Kind::Boundary;
};

// Points closer than this times the radius are one point (see mergeConstraints).
inline constexpr double kConstraintMergeTolerance = 1e-6;
// The smallest radius a stroke may have, as a fraction of the scene's size
// (the larger of its frame-0 diagonal and its largest coordinate): about 8
// float ulps of the coordinates, far below any vertex spacing (a 1M-vertex
// mesh has vertices about 1e-3 of its diagonal apart), and large enough that
// points merged within kConstraintMergeTolerance of the radius are points a
// double tells apart (the session refuses smaller radii by name).
inline constexpr double kMinRadiusFraction = 1e-6;

// How far past the threshold refinement puts a vertex, in term units (L·N or
// H·N, both in [−1, 1]). The RBF only interpolates the points it is given;
// between them, and after fp32 evaluation on the GPU (error a few × 1e-7 ·
// Σ|w|·r), a vertex valued exactly at the threshold may land on either side.
// 0.02 is far above those errors and far below a visible change of tone: it
// moves the lit/dark boundary by about 0.02 / |∇term| (≈ 1.3° of arc on a
// unit sphere lit at d0 = 0.5).
inline constexpr double kRefineMargin = 0.02;

// Merges points closer than `tolerance` (world units, > 0) to an earlier
// point that started a group. In each group the highest-priority kind wins,
// Refine > Boundary > KeepOuter > KeepShade, and the points of that kind are
// averaged (position and value); the others are dropped. Groups come out in
// the order of their first point, so the result is deterministic. O(n)
// expected (a hash grid of cell size `tolerance`).
std::vector<ConstraintPoint> mergeConstraints(std::span<const ConstraintPoint> points,
                                              double tolerance);

// The constraint points of eq. 5 for one boundary stroke.
// footprint: from computeFootprint, with its radius and reach = radius + band
//   (radius and band are taken from it). positions: posed, world space.
// term: L·N (or H·N for the specular channel) per glTF vertex.
// offset: the current keyframe offset o_k per glTF vertex.
// threshold: d0 (or the specular threshold).
// Points, per edge (a, b) of the welded graph touching D:
// - Boundary: exactly one end in C; x where the linearly interpolated d
//   equals radius; term and o_k interpolated with the same parameter; kept
//   when term(x) + o_k(x) < threshold (light) or ≥ threshold (dark).
// - KeepOuter: one end in D, the other not; x where interpolated d equals
//   reach. With band 0 this is the ∂C crossing: an edge with a Boundary point
//   gets no KeepOuter point there (the boundary constraint wins); where the
//   ∂C crossing is no constraint, the keep point stays.
// - KeepShade: both ends in D − C and term + o_k − threshold changes sign
//   (one end ≥ 0, the other < 0); x where its interpolation is 0.
// Sorted by edge (ascending welded (min, max) ids, then kind), then merged
// with tolerance kConstraintMergeTolerance · radius. Empty when nothing is to
// be constrained; a caller must check for Boundary points (the spec makes a
// stroke with none an error).
std::vector<ConstraintPoint> extractConstraints(const Footprint& footprint,
                                                const mesh::Topology& topology,
                                                const PositionField& positions,
                                                const FloatField& term, const FloatField& offset,
                                                double threshold, BoundaryBrush brush);

// Further points for the spec's refinement, at the positions of vertices of D
// (kind Refine), after a solve gave newOffset:
// - v in C left in the wrong state (light: term + new < threshold; dark:
//   ≥ threshold): valued threshold − term + margin (light) or
//   threshold − term − margin (dark);
// - v in D − C whose state changed from term + oldOffset: valued to restore
//   the old side, threshold − term + margin (was lit) or − margin (was dark).
// newOffset: one value per local index of the footprint (footprint.size()).
// Ascending welded order. Merge them with the earlier constraints through
// mergeConstraints (Refine wins) before solving again.
std::vector<ConstraintPoint> refinementPoints(const Footprint& footprint,
                                              const mesh::Topology& topology,
                                              const PositionField& positions,
                                              const FloatField& term, const FloatField& oldOffset,
                                              std::span<const double> newOffset, double threshold,
                                              BoundaryBrush brush, double margin = kRefineMargin);
// The same with newOffset read per glTF vertex.
std::vector<ConstraintPoint> refinementPoints(const Footprint& footprint,
                                              const mesh::Topology& topology,
                                              const PositionField& positions,
                                              const FloatField& term, const FloatField& oldOffset,
                                              const FloatField& newOffset, double threshold,
                                              BoundaryBrush brush, double margin = kRefineMargin);

// How well an edit honoured the stroke, vertex-based and weighted by
// topology.area. The intended state is lit in C (light brush) or dark in C
// (dark brush), and the old state (term + oldOffset) in D − C.
struct RegionMetrics {
  double fracCOk = 1.0;             // area of C in the intended state / area of C
  double regionError = 0.0;         // area of D in the wrong state / area of C
  std::size_t wrongInC = 0;         // vertices of C in the wrong state
  std::size_t changedOutsideC = 0;  // vertices of D − C whose state changed
};
// newOffset: one value per local index of the footprint. When C has no area
// (all its vertices on degenerate triangles) the ratios fall back to: fracCOk
// 1 if no vertex of C is wrong, else 0; regionError 0 if no vertex of D is
// wrong, else +inf.
RegionMetrics regionMetrics(const Footprint& footprint, const mesh::Topology& topology,
                            const FloatField& term, const FloatField& oldOffset,
                            std::span<const double> newOffset, double threshold,
                            BoundaryBrush brush);
// The same with newOffset read per glTF vertex.
RegionMetrics regionMetrics(const Footprint& footprint, const mesh::Topology& topology,
                            const FloatField& term, const FloatField& oldOffset,
                            const FloatField& newOffset, double threshold, BoundaryBrush brush);

}  // namespace locshade::edit
