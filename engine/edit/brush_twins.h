#pragma once
// The fp64 CPU twins of the intensity and smoothing brushes' GPU passes
// (shaders/intensity.comp; smooth.comp + scatter.comp), on the footprint's
// welded vertices: what `--cpu-reference` writes and what the tests compare
// the GPU with. The boundary brushes' twin is edit::evaluateRbf (rbf.h).
//
// Every glTF copy of a welded vertex carries the same offset (each pass
// writes all copies), so a twin reads a welded vertex w at
// topology.representative[w] and returns one value per welded vertex.
#include <vector>

#include "edit/fields.h"
#include "edit/footprint.h"
#include "mesh/topology.h"

namespace locshade::edit {

// The intensity brush's falloff (spec "Intensity falloff"): 1 − smoothstep(0,
// radius, d), i.e. 1 on the centreline, 0 at d ≥ radius. radius > 0.
double intensityFalloff(double d, double radius);

// The intensity brush's increment per local index of the footprint (its
// footprint has reach = radius, so D = C): magnitude · intensityFalloff(d).
// Vertices of D outside C (none for this brush) get 0.
std::vector<double> intensityIncrements(const Footprint& footprint, double magnitude);

// `iterations` Jacobi passes of the smoothing brush (spec "Smoothing") over
// C, all in fp64: each pass replaces o(v), v in C, by (1 − strength)·o(v) +
// strength · mean of o over v's welded one-ring, every vertex read from the
// previous pass; neighbours outside C keep their value from `offsets` (per
// glTF vertex). An isolated vertex keeps its value. Returns the final value
// per local index of the footprint (the input value outside C).
// strength in (0, 1], iterations ≥ 0.
std::vector<double> smoothOffsets(const Footprint& footprint, const mesh::Topology& topology,
                                  const FloatField& offsets, double strength, int iterations);

}  // namespace locshade::edit
