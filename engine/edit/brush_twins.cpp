#include "edit/brush_twins.h"

#include <algorithm>
#include <cassert>

namespace locshade::edit {

double intensityFalloff(double d, double radius) {
  assert(radius > 0.0);
  const double x = std::clamp(d / radius, 0.0, 1.0);
  return 1.0 - x * x * (3.0 - 2.0 * x);
}

std::vector<double> intensityIncrements(const Footprint& footprint, double magnitude) {
  std::vector<double> out(footprint.size(), 0.0);
  for (std::size_t i = 0; i < footprint.size(); ++i)
    if (footprint.inC[i])
      out[i] = magnitude * intensityFalloff(footprint.distance[i], footprint.radius);
  return out;
}

std::vector<double> smoothOffsets(const Footprint& footprint, const mesh::Topology& topology,
                                  const FloatField& offsets, double strength, int iterations) {
  std::vector<double> value(footprint.size());
  for (std::size_t i = 0; i < footprint.size(); ++i)
    value[i] = offsets.at(topology.representative[footprint.vertices[i]]);
  // o of a welded vertex: this pass's input inside D, the field outside
  const auto read = [&](const std::vector<double>& current, std::uint32_t w) {
    const std::uint32_t local = footprint.localIndex(w);
    return local == Footprint::kNotInD ? offsets.at(topology.representative[w]) : current[local];
  };
  std::vector<double> next = value;
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 0; i < footprint.size(); ++i) {
      if (!footprint.inC[i]) continue;
      const auto ring = topology.neighbours(footprint.vertices[i]);
      if (ring.empty()) continue;  // nothing to average with
      double sum = 0.0;
      for (std::uint32_t n : ring) sum += read(value, n);
      next[i] = (1.0 - strength) * value[i] + strength * sum / double(ring.size());
    }
    value.swap(next);
    next = value;
  }
  return value;
}

}  // namespace locshade::edit
