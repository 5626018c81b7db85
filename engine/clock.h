#pragma once
// The engine's one wall clock for the milliseconds it reports (stroke
// records, frame records, the painter's latency): steady, so a clock change
// never makes a phase negative.
#include <chrono>

namespace locshade {

using Clock = std::chrono::steady_clock;

// Milliseconds from `start` to now.
inline double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace locshade
