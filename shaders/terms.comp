#version 460
#extension GL_GOOGLE_include_directive : require
// Per-frame shading terms of one primitive, per light: the Lambert term L.N
// (the paper's intensity distribution) and Blinn's H.N with H = normalize(L + V),
// V towards the camera eye. Written raw; the offsets are added in toon.vert.
// terms[(v * lightCount + l) * 2 + 0] = L.N, [... + 1] = H.N.
#include "common.glsl"
#include "lighting.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Pos { float pos[]; };
layout(std430, binding = 1) readonly buffer Nrm { float nrm[]; };
layout(std430, binding = 2) readonly buffer Frame { FrameData frame; };
layout(std430, binding = 3) writeonly buffer Terms { float terms[]; };
layout(push_constant) uniform Push { TermsPush pc; };

void main() {
  uint v = INVOCATION_INDEX();
  if (v >= pc.counts.x) return;
  vec3 p = (pc.model * vec4(LOAD3(pos, v), 1.0)).xyz;
  vec3 n = unitNormal(transformNormal(mat3(pc.model), LOAD3(nrm, v)));
  vec3 view = towardsEye(frame.eye.xyz, p, n);
  uint lights = pc.counts.y;
  for (uint l = 0u; l < lights; ++l) {
    vec2 t = shadingTerms(frame.lights[l], uint(frame.lights[l].position.w), p, n, view);
    terms[(v * lights + l) * 2u] = t.x;
    terms[(v * lights + l) * 2u + 1u] = t.y;
  }
}
