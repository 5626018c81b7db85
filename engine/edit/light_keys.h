#pragma once
// Light-direction keys (docs/stroke-log.md "Keys beyond time"): an
// edit keyed to the direction of its light instead of the clock. At render
// time the keys of one light blend by that light's current direction with
// normalised inverse-chord weights (Shepard's method on the sphere):
//
//   w_k = c_k^-p / Σ_j c_j^-p,   c_k = |d − k| (the chord, 2 sin(θ_k / 2)),
//   p = kLightKeyPower,
//
// and exactly w = 1 for a key the direction equals (c_k = 0). Why this scheme
// and not spherical barycentric weights over a triangulation of the keys: it
// is defined for any number and layout of keys without a triangulation to
// build or keep up to date as strokes add keys, including the layout artists
// make most (a light orbiting in one plane, every key on one great circle,
// where a spherical triangulation is degenerate), keys 1e-4 rad apart and
// opposite keys; it is continuous everywhere (the chord is a smooth function of
// the direction, and the weights are continuous where every c_k > 0 and tend
// to the key's one-hot weights at a key) and reproduces each key exactly. Its
// cost is that every key has some weight everywhere; p = 4 keeps the far keys
// small (midway between two keys 90° apart on a 4-key orbit, the two keys
// 135° away get 1.4 % each, against 7.3 % with p = 2) while staying smooth
// (p ≥ 2 gives zero slope at each key). The chord is computed from the
// difference vector, so keys 1e-4 rad apart keep full relative precision;
// weights are scaled by the nearest chord so nothing overflows.
#include <cstddef>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace locshade::edit {

inline constexpr double kLightKeyPower = 4.0;

// The weight of each key (unit directions) at unit direction `d`: every one in
// [0, 1], summing to 1 (within rounding); exactly one-hot when d equals a key
// (the first such). Empty keys: empty weights.
std::vector<double> lightKeyWeights(std::span<const glm::dvec3> keys, glm::dvec3 d);

// The fp64 blend of one value over the keys (the twin of the compose pass).
double blendLightKeys(std::span<const double> values, std::span<const double> weights);

}  // namespace locshade::edit
