#include "bandwidth.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

namespace locshade::bench {

Bandwidth measureBandwidth(int threads, std::size_t bufferBytes, int reps) {
  threads = std::max(threads, 1);
  const std::size_t part = bufferBytes / static_cast<std::size_t>(threads);
  // Written before timing, so no copy pays for first-touch page faults.
  std::unique_ptr<char[]> src(new char[bufferBytes]), dst(new char[bufferBytes]);
  std::memset(src.get(), 1, bufferBytes);
  std::memset(dst.get(), 2, bufferBytes);
  double best = 0.0;
  for (int r = 0; r < reps; ++r) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        const std::size_t at = part * static_cast<std::size_t>(t);
        std::memcpy(dst.get() + at, src.get() + at, part);
      });
    for (std::thread& t : pool) t.join();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    best = std::max(best, 2.0 * double(part) * threads / ms);
  }
  return Bandwidth{best, threads, bufferBytes};
}

}  // namespace locshade::bench
