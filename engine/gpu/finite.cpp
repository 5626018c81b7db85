#include "gpu/finite.h"

#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "error.h"
#include "gpu/buffer.h"

namespace locshade::gpu {

namespace {

// `what` follows "GPU pass <pass>": "wrote a non-finite value" or "would read
// a non-finite input"; `hint` closes the message.
void check(const Buffer& buffer, std::size_t floatCount, std::string_view pass,
           std::size_t floatsPerVertex, std::string_view what, std::string_view hint) {
  assert(floatCount * sizeof(float) <= buffer.size());
  const auto* words = static_cast<const std::uint32_t*>(buffer.mapped());
  // NaN and Inf are the floats whose exponent bits are all ones.
  constexpr std::uint32_t kExponent = 0x7f800000u;
  std::size_t first = floatCount;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < floatCount; ++i) {
    if ((words[i] & kExponent) != kExponent) continue;
    if (bad++ == 0) first = i;
  }
  if (bad == 0) return;
  float value;
  std::memcpy(&value, &words[first], sizeof(value));
  std::string message = "GPU pass " + std::string(pass) + " " + std::string(what) + ": float " +
                        std::to_string(first) + " of " + std::to_string(floatCount) + " is " +
                        (std::isnan(value) ? "nan"
                         : value > 0       ? "+inf"
                                           : "-inf");
  if (floatsPerVertex > 0)
    message += " (vertex " + std::to_string(first / floatsPerVertex) + ", component " +
               std::to_string(first % floatsPerVertex) + " of " + std::to_string(floatsPerVertex) +
               ")";
  message += "; " + std::to_string(bad) + " non-finite float" + (bad == 1 ? "" : "s") + " in all" +
             std::string(hint);
  throw Error(message, Error::Kind::Runtime);
}

}  // namespace

void checkFinite(const Buffer& buffer, std::size_t floatCount, std::string_view pass,
                 std::size_t floatsPerVertex) {
  check(buffer, floatCount, pass, floatsPerVertex, "wrote a non-finite value",
        " (a NaN or Inf among the pass's inputs?)");
}

void checkFiniteInput(const Buffer& buffer, std::size_t floatCount, std::string_view pass,
                      std::string_view input) {
  check(buffer, floatCount, std::string(pass) + " " + std::string(input), 0,
        "would read a non-finite input", "");
}

}  // namespace locshade::gpu
