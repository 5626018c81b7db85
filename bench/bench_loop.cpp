#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "bench_eval.h"

namespace locshade::bench {

namespace {

// Points [begin, end): 8 at a time against every centre (the shader's
// register blocking), so the compiler vectorises across points without
// reassociating any sum; built for AVX2 where the CPU has it (lavapipe's
// JIT uses 256-bit vectors too) and for baseline x86-64 otherwise. This file is
// built with -fno-math-errno (bench/CMakeLists.txt): sqrt of a sum of
// squares never sets errno, and with errno GCC keeps sqrt scalar.
__attribute__((target_clones("avx2", "default"))) void sumRange(const glm::vec3* points,
                                                                const glm::vec4* centres,
                                                                std::size_t centreCount, float* out,
                                                                std::size_t begin,
                                                                std::size_t end) {
  constexpr std::size_t kBlock = 8;
  std::size_t i = begin;
  for (; i + kBlock <= end; i += kBlock) {
    float px[kBlock], py[kBlock], pz[kBlock], sum[kBlock];
    for (std::size_t k = 0; k < kBlock; ++k) {
      px[k] = points[i + k].x;
      py[k] = points[i + k].y;
      pz[k] = points[i + k].z;
      sum[k] = 0.0f;
    }
    for (std::size_t j = 0; j < centreCount; ++j) {
      const glm::vec4 c = centres[j];
      for (std::size_t k = 0; k < kBlock; ++k) {
        const float dx = px[k] - c.x, dy = py[k] - c.y, dz = pz[k] - c.z;
        sum[k] += c.w * std::sqrt(dx * dx + dy * dy + dz * dz);
      }
    }
    for (std::size_t k = 0; k < kBlock; ++k) out[i + k] = sum[k];
  }
  for (; i < end; ++i) {
    float sum = 0.0f;
    for (std::size_t j = 0; j < centreCount; ++j) {
      const glm::vec4 c = centres[j];
      const float dx = points[i].x - c.x, dy = points[i].y - c.y, dz = points[i].z - c.z;
      sum += c.w * std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    out[i] = sum;
  }
}

}  // namespace

void cpuSumFp32(std::span<const glm::vec3> points, std::span<const glm::vec4> centres,
                std::span<float> out, unsigned threads) {
  threads = std::max(1u, threads);
  const std::size_t n = points.size();
  const auto work = [&](std::size_t begin, std::size_t end) {
    sumRange(points.data(), centres.data(), centres.size(), out.data(), begin, end);
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k)
    pool.emplace_back(work, n * k / threads, n * (k + 1) / threads);
  work(0, n / threads);
  for (std::thread& th : pool) th.join();
}

}  // namespace locshade::bench
