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
  vec3 n = transformNormal(mat3(pc.model), LOAD3(nrm, v));
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
  vec3 toEye = frame.eye.xyz - p;
  float eyeLen = length(toEye);
  vec3 view = eyeLen > 0.0 ? toEye / eyeLen : n;
  uint lights = pc.counts.y;
  for (uint l = 0u; l < lights; ++l) {
    float cone;
    vec3 L = toLight(frame.lights[l], p, cone);
    vec3 h = L + view;
    float hLen = length(h);
    h = hLen > 0.0 ? h / hLen : n;
    terms[(v * lights + l) * 2u] = cone * dot(L, n);
    terms[(v * lights + l) * 2u + 1u] = cone * dot(h, n);
  }
}
