#include "edit/rbf_sum.h"

#include <cmath>
#include <thread>

// Built with -fno-math-errno (engine/CMakeLists.txt): std::sqrt is then the
// bare instruction, which the compiler can vectorise; nothing reads errno.

namespace locshade::edit::detail {
namespace {

// Sums at points [begin, end), 4 at a time. glm::length(d) is
// sqrt((d.x·d.x + d.y·d.y) + d.z·d.z): written out the same here.
__attribute__((target_clones("avx2", "default"))) void sumRange(
    const double* cx, const double* cy, const double* cz, const double* w, std::size_t n,
    const glm::dvec3* points, double* out, std::size_t begin, std::size_t end) {
  constexpr std::size_t kBlock = 4;
  std::size_t i = begin;
  for (; i + kBlock <= end; i += kBlock) {
    double px[kBlock], py[kBlock], pz[kBlock], sum[kBlock];
    for (std::size_t k = 0; k < kBlock; ++k) {
      px[k] = points[i + k].x;
      py[k] = points[i + k].y;
      pz[k] = points[i + k].z;
      sum[k] = 0.0;
    }
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t k = 0; k < kBlock; ++k) {
        const double dx = px[k] - cx[j], dy = py[k] - cy[j], dz = pz[k] - cz[j];
        sum[k] += w[j] * std::sqrt((dx * dx + dy * dy) + dz * dz);
      }
    }
    for (std::size_t k = 0; k < kBlock; ++k) out[i + k] = sum[k];
  }
  for (; i < end; ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = points[i].x - cx[j], dy = points[i].y - cy[j], dz = points[i].z - cz[j];
      sum += w[j] * std::sqrt((dx * dx + dy * dy) + dz * dz);
    }
    out[i] = sum;
  }
}

// Below this many point-centre pairs a second thread costs more than it saves.
constexpr std::size_t kThreadedPairs = 1u << 18;

}  // namespace

void rbfSums(const double* cx, const double* cy, const double* cz, const double* w, std::size_t n,
             std::span<const glm::dvec3> points, std::span<double> out) {
  const std::size_t count = points.size();
  if (count * n < kThreadedPairs || count < 8) {
    sumRange(cx, cy, cz, w, n, points.data(), out.data(), 0, count);
    return;
  }
  const std::size_t half = (count / 2) & ~std::size_t{3};
  std::thread second([&] { sumRange(cx, cy, cz, w, n, points.data(), out.data(), half, count); });
  sumRange(cx, cy, cz, w, n, points.data(), out.data(), 0, half);
  second.join();
}

}  // namespace locshade::edit::detail
