#include "edit/light_keys.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace locshade::edit {

std::vector<double> lightKeyWeights(std::span<const glm::dvec3> keys, glm::dvec3 d) {
  std::vector<double> w(keys.size(), 0.0);
  if (keys.empty()) return w;
  std::vector<double> chord(keys.size());
  double nearest = INFINITY;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    chord[k] = glm::length(d - keys[k]);
    if (chord[k] == 0.0) {  // at a key: that key alone, bit for bit
      w[k] = 1.0;
      return w;
    }
    nearest = std::min(nearest, chord[k]);
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    w[k] = std::pow(nearest / chord[k], kLightKeyPower);  // in (0, 1]: no overflow
    sum += w[k];
  }
  for (double& x : w) x /= sum;
  return w;
}

double blendLightKeys(std::span<const double> values, std::span<const double> weights) {
  assert(values.size() == weights.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k) sum += weights[k] * values[k];
  return sum;
}

}  // namespace locshade::edit
