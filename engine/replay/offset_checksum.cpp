#include "replay/offset_checksum.h"

#include <algorithm>
#include <bit>
#include <cstdio>

namespace locshade::replay {
namespace {

struct Fnv1a {
  std::uint32_t hash = 2166136261u;
  void add(std::uint32_t word) {
    for (int b = 0; b < 4; ++b) {
      hash ^= (word >> (8 * b)) & 0xFFu;
      hash *= 16777619u;
    }
  }
};

}  // namespace

std::string offsetChecksum(const std::map<std::size_t, std::vector<float>>& attributes) {
  Fnv1a h;
  for (const auto& [n, values] : attributes) {
    std::vector<std::uint32_t> bits;
    bits.reserve(values.size());
    for (const float v : values) bits.push_back(std::bit_cast<std::uint32_t>(v));
    std::sort(bits.begin(), bits.end());
    bits.erase(std::unique(bits.begin(), bits.end()), bits.end());
    h.add(static_cast<std::uint32_t>(n));
    h.add(static_cast<std::uint32_t>(bits.size()));
    for (const std::uint32_t b : bits) h.add(b);
  }
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a32:%08x", h.hash);
  return text;
}

}  // namespace locshade::replay
