#pragma once
// The RBF sum Σ_j w_j ‖x_i − c_j‖ at many points, in fp64, for the solver's
// residuals (rbf.cpp) and evaluateRbf over a span. Per point the arithmetic
// is exactly evaluateRbf's (same operations, same order: bit-identical), but
// points go 4 at a time so the compiler vectorises across them, and large
// batches run on two threads.
#include <cstddef>
#include <span>

#include <glm/glm.hpp>

namespace locshade::edit::detail {

// centres as separate coordinate arrays (cx, cy, cz, w: `n` each); out[i] is
// the sum at points[i].
void rbfSums(const double* cx, const double* cy, const double* cz, const double* w, std::size_t n,
             std::span<const glm::dvec3> points, std::span<double> out);

}  // namespace locshade::edit::detail
