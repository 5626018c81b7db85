#version 460
#extension GL_GOOGLE_include_directive : require
// Per vertex: position, base colour, and per light the shading terms plus the
// keyframe-blended offsets; term + offset is interpolated and thresholded per
// fragment (eq. 1 / eq. 6). Everything comes in as vertex attributes: on
// llvmpipe a vertex fetch is a vector gather, while every storage-buffer read
// is a loop over the SIMD lanes (pulling these from storage buffers cost about
// a third of the raster pass; see Renderer::Raster).
#include "layout.h"

layout(push_constant) uniform Push { ToonPush pc; };

// The variant (Renderer::Raster): view mode and light count, specialization
// constants shared with toon.frag.
layout(constant_id = 0) const uint kView = kViewToon;
layout(constant_id = 2) const uint kLights = 1;

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec4 inColor;
// (L.N, H.N) of lights 0, 1 and of lights 2, 3: the terms buffer, whose stride
// is 2 floats per light of the frame (the second half is unused below 3 lights).
layout(location = 2) in vec4 inTerms01;
layout(location = 3) in vec4 inTerms23;
// (diffuse, specular) offsets of lights 0, 1 and 2, 3: the frame's blended
// offsets, [vertex][kOffsetSlots] (render::OffsetBinding, written by blend.comp);
// unread when pc.counts.y is 0.
layout(location = 4) in vec4 inOffsets01;
layout(location = 5) in vec4 inOffsets23;

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outDiffuse;   // per light: term + offset (offset view: the term)
layout(location = 2) out vec4 outSpecular;  // per light: term + offset
layout(location = 3) out vec4 outOffset;    // per light: diffuse offset (offset view)

void main() {
  gl_Position = pc.viewProjModel * vec4(inPosition, 1.0);
  outColor = inColor;
  outDiffuse = vec4(-1.0);
  outSpecular = vec4(-1.0);
  outOffset = vec4(0.0);
  const bool edited = pc.counts.y != 0u;
  for (uint l = 0u; l < kLights; ++l) {
    vec4 t4 = l < 2u ? inTerms01 : inTerms23;
    vec4 o4 = l < 2u ? inOffsets01 : inOffsets23;
    vec2 t = (l & 1u) == 0u ? t4.xy : t4.zw;
    vec2 o = edited ? ((l & 1u) == 0u ? o4.xy : o4.zw) : vec2(0.0);
    outOffset[l] = o.x;
    outDiffuse[l] = kView == kViewOffset ? t.x : t.x + o.x;
    outSpecular[l] = t.y + o.y;
  }
}
