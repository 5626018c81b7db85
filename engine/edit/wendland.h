#pragma once
// Compactly supported interpolation with Wendland's ψ₃,₁ (C², positive
// definite on R³): the machinery the local corrections share (edit/refine.h,
// the vertex sites of refinement; edit/constraint_correction.h, the
// constraint points of a coarse fit). A sum Σ_j c_j ψ(‖x − x_j‖ / ρ) is 0
// farther than ρ from every centre, so its system is sparse and SPD and it
// is evaluated only near its centres.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace locshade::edit {

// ψ(s) = (1 − s)⁴ (4s + 1) for s < 1, else 0.
double wendland(double s);

namespace detail {

// Points binned in a uniform grid of cell size `cell`, sorted by cell key:
// all points within r ≤ cell of x are in the 27 cells around x's.
class PointGrid {
 public:
  PointGrid(std::span<const glm::dvec3> points, double cell) : cell_(cell) {
    assert(cell > 0.0);
    lo_ = glm::dvec3(std::numeric_limits<double>::infinity());
    for (const glm::dvec3& p : points) lo_ = glm::min(lo_, p);
    entries_.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      entries_.push_back({key(cellOf(points[i])), static_cast<std::uint32_t>(i)});
    std::sort(entries_.begin(), entries_.end());
  }
  // Calls f(index) for every point within r (≤ cell) of x, possibly some a
  // little farther: the caller checks the distance.
  template <class F>
  void near(glm::dvec3 x, F&& f) const {
    const glm::ivec3 c = cellOf(x);
    // x is the key's lowest field: the three cells along x are one key range
    const int x0 = std::max(c.x - 1, 0);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const glm::ivec3 n(x0, c.y + dy, c.z + dz);
        if (n.y < 0 || n.z < 0) continue;
        const std::uint64_t first = key(n), last = key(glm::ivec3(c.x + 1, n.y, n.z));
        auto it = std::lower_bound(entries_.begin(), entries_.end(), Entry{first, 0});
        for (; it != entries_.end() && it->key <= last; ++it) f(it->index);
      }
  }

 private:
  struct Entry {
    std::uint64_t key;
    std::uint32_t index;
    bool operator<(const Entry& o) const {
      return key < o.key || (key == o.key && index < o.index);
    }
  };
  glm::ivec3 cellOf(glm::dvec3 p) const {
    const glm::dvec3 q = glm::floor((p - lo_) / cell_);
    // cells past 2²⁰ per axis (a region a million supports wide) alias, which
    // only costs extra distance checks
    return glm::ivec3(glm::clamp(q, glm::dvec3(-1.0), glm::dvec3(double(1 << 20))));
  }
  static std::uint64_t key(glm::ivec3 c) {
    const auto u = [](int v) { return static_cast<std::uint64_t>(v) & 0x1FFFFF; };
    return u(c.x) | (u(c.y) << 21) | (u(c.z) << 42);
  }
  double cell_;
  glm::dvec3 lo_;
  std::vector<Entry> entries_;
};

// Weights c with Σ_j c_j ψ(‖x_i − x_j‖/ρ) = values_i for every centre i: a
// sparse SPD solve (simplicial Cholesky). Throws locshade::Error (Runtime)
// naming `what` when the system is not positive definite (coincident
// centres). With `residual`, it gets max_i |Σ_j c_j ψ_ij − values_i| (fp64,
// the solve's own rounding).
std::vector<double> wendlandWeights(std::span<const glm::dvec3> centres,
                                    std::span<const double> values, double rho, const char* what,
                                    double* residual = nullptr);

// The sum at x from the centres within ρ, summed in ascending centre order
// (the order a plain loop over every centre uses, so both give the same
// bits). `grid` bins `centres` with cell ρ; scratch is reused storage.
double wendlandSum(const PointGrid& grid, std::span<const glm::dvec3> centres,
                   std::span<const double> weights, double rho, glm::dvec3 x,
                   std::vector<std::uint32_t>& scratch);

}  // namespace detail
}  // namespace locshade::edit
