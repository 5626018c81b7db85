#pragma once
// Meshes for the benchmarks, generated in memory (nothing large is
// committed): a cube sphere of about N vertices, or an open-licensed glTF
// (assets/static/spot.glb) refined by midpoint subdivision until it has at
// least N vertices. Each comes as a one-instance scene::Scene. And the
// strokes the stroke and refine benchmarks place on the sphere, so that both
// measure the same strokes.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace locshade::bench {

// A unit sphere (centre 0, radius 1) from the six faces of a cube, each an
// n × n grid mapped by equal angles, n chosen so that 6 (n + 1)² is closest to
// `vertices`. Face borders are duplicated glTF vertices with bit-identical
// positions (the topology welds them, like UV seams). Normals = positions.
scene::Scene sphereScene(std::size_t vertices);

// How subdivision sets the new vertices' normals.
enum class SubdividedNormals {
  Area,         // area-weighted normals of the subdivided (still flat) triangles: faceted
  Interpolate,  // the normalised mean of the edge's two normals: the shading of the original
};

// The first primitive of `file`, midpoint-subdivided (each triangle into 4)
// until it has at least `vertices` glTF vertices (none when it already has),
// with normals set by `normals` after subdividing. Seam copies stay
// bit-identical, so welding still joins them.
scene::Scene subdividedScene(const std::filesystem::path& file, std::size_t vertices,
                             SubdividedNormals normals = SubdividedNormals::Area);

// `base` (one instance, not skinned) with a two-joint skin and a bend
// animation of `frames` frames at `fps`, as the frame benchmark rigs its
// meshes: joint 1 sits at the bounding box's centre and swings ±`degrees`
// about an axis across the longest extent, once over the animation; each
// vertex is weighted from joint 0 to joint 1 by a smooth ramp over the
// middle fifth of the longest extent. Every frame poses differently, so a
// stroke on a new frame deforms and shades the whole mesh again.
scene::Scene bentScene(const scene::Scene& base, int frames, double fps, double degrees = 25.0);

// `base` (one primitive) with a second, disconnected cube sphere appended
// to the same primitive at `offset`, so that the primitive has about
// `totalVertices` glTF vertices (unchanged when it has that many already).
// The base's vertex and triangle indices, and its welded numbering, stay as
// they were: a stroke on the base part covers exactly the same region.
scene::Scene padScene(const scene::Scene& base, std::size_t totalVertices, glm::vec3 offset);

// The glTF vertex of instance 0 nearest to `point` (rest pose, linear scan).
std::uint32_t nearestVertex(const scene::Scene& scene, const glm::dvec3& point);

// ---- strokes on the unit sphere ---------------------------------------------

// The light travels along −x, so the term L·N is n.x on the unit sphere. The
// strokes run along a meridian through the point where the term is
// kStrokeTerm (in shade at threshold 0.5, near the boundary), with the light
// brush and band = radius.
inline constexpr double kStrokeTerm = 0.25;

// The full-fidelity stroke of the paper's Table 1: |D| 22,318 with l 2,940;
// searchFullStrokeAspect aims at l within 60 of 2,900.
inline constexpr std::size_t kFullStrokeD = 22'318;
inline constexpr double kFullStrokeL = 2900.0;

// World points on a meridian arc of length `aspect` × `radius`: the great
// circle through +y and the equator point (term, 0, √(1 − term²)), where
// n.x = term, from −length/2 to +length/2 about that point; one point per
// radius of arc (one point when the length is 0). On the unit sphere itself,
// but the editor and the footprint still snap each to the mesh.
std::vector<glm::dvec3> meridianArc(double radius, double aspect, double term);

// A first radius for a stroke along an arc of `aspect` radii whose D should
// hold `targetD` welded vertices at `density` welded vertices per unit area:
// D reaches 2r around the arc, an area of about 4πr² + 4·aspect·r².
double strokeRadiusGuess(std::size_t targetD, double density, double aspect);

// The radius whose D holds `targetD` welded vertices within 0.2 %, searched
// from `r0` (at most 40 trials: ×1.25 or ×0.8 until |D| is bracketed, then
// bisection). `dAt(r)` is |D| of the stroke at radius r (0 when it is
// refused). Returns the radius of the trial closest to targetD.
double searchStrokeRadius(double r0, std::size_t targetD,
                          const std::function<std::size_t(double r)>& dAt);

// The arc length, in radii, of the full-fidelity stroke: bisection of the
// aspect on a log scale in [2, 200] (at most 10 trials) until the stroke,
// sized to kFullStrokeD, extracts within 60 of kFullStrokeL constraint
// points. `extractedAt(aspect)` places that stroke (the caller keeps the last
// one placed: it is the result) and returns its count of extracted points.
// Returns the last aspect tried.
double searchFullStrokeAspect(const std::function<std::size_t(double aspect)>& extractedAt);

}  // namespace locshade::bench
