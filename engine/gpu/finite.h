#pragma once
// No NaN or Inf in any buffer: a check of a pass's output buffer once the
// pass has finished (after Context::submit returned), reading the host-mapped
// memory in place. Enabled per context (ContextOptions::checkFinite: debug and
// test builds, and every run with validation), free when disabled.
#include <cstddef>
#include <string_view>

#include "gpu/context.h"

namespace locshade::gpu {

class Buffer;

// Throws locshade::Error (Kind::Runtime) when any of the first `floatCount`
// floats of `buffer` is NaN or Inf. The message names `pass`, the first bad
// index and its value, the vertex and component when `floatsPerVertex` > 0,
// and how many floats are bad, e.g. "GPU pass terms (instance 0) wrote a
// non-finite value: float 0 of 6546 is nan (vertex 0, component 0 of 2);
// 3273 non-finite floats in all (a NaN or Inf among the pass's inputs?)".
void checkFinite(const Buffer& buffer, std::size_t floatCount, std::string_view pass,
                 std::size_t floatsPerVertex = 0);

// For a pass whose outputs the CPU cannot read (the raster pass's vertex
// stage): its per-frame input buffer before the pass, e.g. "GPU pass toon
// (instance 0) joint matrices would read a non-finite input: float 3 of 32 is
// nan; 1 non-finite float in all".
void checkFiniteInput(const Buffer& buffer, std::size_t floatCount, std::string_view pass,
                      std::string_view input);

// The same as checkFinite, only when context.checkFinite().
inline void checkFinite(const Context& context, const Buffer& buffer, std::size_t floatCount,
                        std::string_view pass, std::size_t floatsPerVertex = 0) {
  if (context.checkFinite()) checkFinite(buffer, floatCount, pass, floatsPerVertex);
}

}  // namespace locshade::gpu
