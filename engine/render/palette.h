#pragma once
// The toon palette (shaders/layout.h, kPaletteEntries): the colours a
// primitive of one base colour can take in the toon tone, one per combination
// of shade / lit / lit + highlight per light, computed in double as
// toon.frag's shade(), clamped and (for 8-bit targets) sRGB-encoded as there.
#include <array>
#include <span>

#include <glm/glm.hpp>

#include "render/view.h"
#include "shaders/layout.h"

namespace locshade::render {

struct ShadingParams;

using Palette = std::array<glm::vec4, gpu::layout::kPaletteEntries>;

// Entry i: per light l (of the first kMaxLights of `lights`), state
// (i >> 2 l) & 3 = 0 shade, 1 lit, 2 lit and highlighted (3: as 2, unused);
// alpha 1. baseColor: linear RGB.
Palette toonPalette(const glm::dvec3& baseColor, std::span<const LightState> lights,
                    const ShadingParams& shading, bool encodeSrgb);

}  // namespace locshade::render
