#version 460
#extension GL_GOOGLE_include_directive : require
// toon.frag's palette path alone, for toon_narrow.vert: each pixel's colour
// is its palette entry (render/palette.h), chosen from the interpolated terms
// of at most two lights.
#include "layout.h"

layout(std140, binding = 0) uniform Frame { FrameData frame; };
layout(constant_id = 2) const uint kLights = 1;  // 1 or 2
layout(std140, binding = 2) uniform Palette { vec4 palette[kPaletteEntries]; };
#include "toon_palette.glsl"

layout(location = 1) in vec4 inTerms01;
layout(location = 0) out vec4 fragColor;

void main() {
  fragColor = palette[paletteIndex(vec4(inTerms01.x, inTerms01.z, -1.0, -1.0),
                                   vec4(inTerms01.y, inTerms01.w, -1.0, -1.0))];
}
