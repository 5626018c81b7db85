#pragma once
// The host's memory bandwidth, the floor under any per-vertex pass on
// lavapipe (whose "GPU" memory is host memory): a pass that must read and
// write B bytes cannot take less than B / bandwidth. Measured as memcpy
// between two buffers much larger than the last-level cache, split over
// `threads` threads (lavapipe runs a dispatch on one thread per core), best
// of `reps` copies: the floor is the fastest the machine was seen to move
// bytes, not a typical figure.
#include <cstddef>

namespace locshade::bench {

struct Bandwidth {
  double bytesPerMs = 0.0;  // bytes read + bytes written, per millisecond
  int threads = 0;
  std::size_t bufferBytes = 0;
  double gbPerS() const { return bytesPerMs * 1e3 / 1e9; }
  // The time in ms to move `bytes` (read + written) at this bandwidth.
  double floorMs(double bytes) const { return bytesPerMs > 0.0 ? bytes / bytesPerMs : 0.0; }
};

Bandwidth measureBandwidth(int threads = 2, std::size_t bufferBytes = std::size_t{256} << 20,
                           int reps = 5);

}  // namespace locshade::bench
