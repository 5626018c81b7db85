#version 460
#extension GL_GOOGLE_include_directive : require
// Toon shading (eq. 1 with the offsets of eq. 6) and its continuous-tone
// variant (section 3.5). Several lights add: each contributes its colour
// inside its own lit band, on top of the shade level:
//   colour = base * (shade + (1 - shade) * sum_l lit_l * colour_l)
//          + sum_l lit_l * highlight_l * colour_l * specular
// with lit_l = [L.N + o >= d0] (toon) or clamp(L.N + o, 0, 1) (continuous) and
// highlight_l = [H.N + o >= d_s] (toon) or clamp(H.N + o, 0, 1)^shininess.
// A highlight shows only inside its light's lit band, as in cel animation: a
// dark-brush stroke over a highlight darkens it too.
#include "layout.h"

// A uniform block: read per fragment, see PipelineLayout's uniformMask.
layout(std140, binding = 0) uniform Frame { FrameData frame; };

// The variant: --view mode and tone (specialization constants, Renderer::Raster).
layout(constant_id = 0) const uint kView = kViewToon;
layout(constant_id = 1) const uint kTone = kToneToon;
// Lights of the frame (1..kMaxLights): the light loops unroll.
layout(constant_id = 2) const uint kLights = 1;
// 1: an 8-bit target (sRGB-encoded here), 0: a float target (linear).
layout(constant_id = 14) const uint kEncodeSrgb = 1;
// 1: the primitive has one base colour and the tone is toon: each pixel reads
// its colour from the palette (layout.h), already clamped and encoded, so the
// base colour is not interpolated and no pixel pays for shade() and pow().
layout(constant_id = 15) const uint kPalette = 0;
layout(std140, binding = 2) uniform Palette { vec4 palette[kPaletteEntries]; };
#include "toon_palette.glsl"

layout(location = 0) in vec4 inColor;
// (diffuse, specular) of lights 0, 1 and of lights 2, 3 (toon.vert): one
// interpolated slot for up to two lights, which is what lavapipe's triangle
// setup and interpolation cost per slot.
layout(location = 1) in vec4 inTerms01;
layout(location = 2) in vec4 inTerms23;
layout(location = 3) in vec4 inOffset;
layout(location = 0) out vec4 fragColor;

vec3 shade(vec4 diffuse, vec4 specular) {
  float d0 = frame.shading.x;
  float ds = frame.shading.y;
  float shininess = frame.shading.z;
  float ambient = frame.shading.w;
  const bool continuous = kTone == kToneContinuous;
  vec3 light = vec3(0.0);
  vec3 highlight = vec3(0.0);
  // The tone is uniform: branch once outside the loop so toon frames never
  // pay for pow() (llvmpipe evaluates both sides of a select).
  if (continuous) {
    for (uint l = 0u; l < kLights; ++l) {
      vec3 c = frame.lights[l].color.rgb;
      float lit = clamp(diffuse[l], 0.0, 1.0);
      light += lit * c;
      highlight += lit * pow(clamp(specular[l], 0.0, 1.0), shininess) * c;
    }
  } else {
    for (uint l = 0u; l < kLights; ++l) {
      vec3 c = frame.lights[l].color.rgb;
      float lit = diffuse[l] >= d0 ? 1.0 : 0.0;
      light += lit * c;
      highlight += (lit * (specular[l] >= ds ? 1.0 : 0.0)) * c;
    }
  }
  return inColor.rgb * (ambient + (1.0 - ambient) * light) + highlight * frame.specular.rgb;
}

// Blue (negative) - white (zero) - red (positive) for the offset view.
vec3 heat(float o) {
  float t = clamp(o, -1.0, 1.0);
  return t < 0.0 ? mix(vec3(1.0), vec3(0.1, 0.3, 1.0), -t) : mix(vec3(1.0), vec3(1.0, 0.15, 0.1), t);
}

// The toon bands of lights 0-2 as channel levels (kViewClasses), whatever
// the tone: 0 shade, 128/255 lit, 1 lit with its highlight.
vec3 classes(vec4 diffuse, vec4 specular) {
  vec3 level = vec3(0.0);
  for (uint l = 0u; l < min(kLights, 3u); ++l) {
    bool lit = diffuse[l] >= frame.shading.x;
    bool highlight = lit && specular[l] >= frame.shading.y;
    level[l] = highlight ? 1.0 : lit ? 128.0 / 255.0 : 0.0;
  }
  return level;
}

void main() {
  const vec4 inDiffuse = vec4(inTerms01.x, inTerms01.z, inTerms23.x, inTerms23.z);
  const vec4 inSpecular = vec4(inTerms01.y, inTerms01.w, inTerms23.y, inTerms23.w);
  if (kPalette != 0u) {
    fragColor = palette[paletteIndex(inDiffuse, inSpecular)];
    return;
  }
  const uint view = kView;
  if (view == kViewClasses) {
    fragColor = vec4(classes(inDiffuse, inSpecular), 1.0);
    return;
  }
  vec3 color;
  // The unedited view draws with the offsets left out (Renderer::recordRaster),
  // so it shades like the toon view.
  if (view == kViewOffset) {
    // toon.vert passes the raw term in this view.
    color = heat(inOffset.x) * (0.6 + 0.4 * clamp(inDiffuse.x, 0.0, 1.0));
  } else {
    color = shade(inDiffuse, inSpecular);
    if (view == kViewContours) {
      // Contour lines of L.N + o of light 0 every 0.1, one pixel wide (Figure 4).
      float f = inDiffuse.x * 10.0;
      float w = fwidth(f);
      float line = 1.0 - smoothstep(0.0, w, abs(fract(f + 0.5) - 0.5));
      color = mix(color, vec3(0.05, 0.55, 0.1), line);
    }
  }
  color = clamp(color, 0.0, 1.0);
  // 8-bit frames go to a UNORM target holding sRGB-encoded values (llvmpipe's
  // sRGB attachment encode costs about as much as the whole toon shader).
  if (kEncodeSrgb != 0u) {
    color = mix(color * 12.92, 1.055 * pow(color, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, color));
  }
  fragColor = vec4(color, 1.0);
}
