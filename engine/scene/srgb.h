#pragma once
// The sRGB transfer functions (IEC 61966-2-1), one home for the engine:
// glTF colours and textures decoded to linear, frames encoded as toon.frag
// encodes them. T is float or double; each computes in T.
#include <cmath>

namespace locshade::scene {

// sRGB-encoded value in [0, 1] -> linear.
template <class T>
T srgbToLinear(T v) {
  return v <= T(0.04045) ? v / T(12.92) : std::pow((v + T(0.055)) / T(1.055), T(2.4));
}

// Linear value in [0, 1] -> sRGB-encoded, as toon.frag's
// mix(12.92 c, 1.055 c^(1/2.4) - 0.055, step(0.0031308, c)).
template <class T>
T linearToSrgb(T c) {
  return c >= T(0.0031308) ? T(1.055) * std::pow(c, T(1.0) / T(2.4)) - T(0.055) : T(12.92) * c;
}

}  // namespace locshade::scene
