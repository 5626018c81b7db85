#include "render/palette.h"

#include <algorithm>
#include <cmath>

#include "render/renderer.h"
#include "scene/srgb.h"

namespace locshade::render {
namespace {

// toon.frag's encode.
double encodeSrgb(double c) {
  return scene::linearToSrgb(c);
}

}  // namespace

Palette toonPalette(const glm::dvec3& baseColor, std::span<const LightState> lights,
                    const ShadingParams& shading, bool encode) {
  const std::size_t count = std::min<std::size_t>(lights.size(), gpu::layout::kMaxLights);
  const double ambient = shading.shadeLevel;
  Palette palette{};
  for (std::uint32_t i = 0; i < palette.size(); ++i) {
    glm::dvec3 light(0.0), highlight(0.0);
    for (std::size_t l = 0; l < count; ++l) {
      const std::uint32_t state = (i >> (2 * l)) & 3u;
      const glm::dvec3 c = lights[l].color;
      if (state >= 1) light += c;      // lit: L.N + o >= d0
      if (state >= 2) highlight += c;  // and highlighted: H.N + o >= d_s
    }
    glm::dvec3 color = baseColor * (ambient + (1.0 - ambient) * light) +
                       highlight * glm::dvec3(shading.specularColor);
    color = glm::clamp(color, 0.0, 1.0);
    if (encode) color = {encodeSrgb(color.r), encodeSrgb(color.g), encodeSrgb(color.b)};
    palette[i] = glm::vec4(glm::vec3(color), 1.0f);
  }
  return palette;
}

}  // namespace locshade::render
