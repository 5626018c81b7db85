// Per-vertex light vectors and shading terms, shared by the shading-term pass
// (terms.comp) and the raster pass's vertex stage (toon_vertex.glsl), so both
// compute the same numbers.
#ifndef LOCSHADE_LIGHTING_GLSL
#define LOCSHADE_LIGHTING_GLSL
#include "layout.h"

// Unit vector from p towards the light, and the spot-cone factor in [0, 1].
// type: kLight*, light.position.w in the frame block; the raster pass's vertex
// stage passes it as a specialization constant instead, so that no branch
// there depends on a uniform: lavapipe 22.3 then "inlines" the uniform and
// compiles the vertex shader again at every draw (measured: one LLVM compile
// per frame, ~1-2 ms, and RSS growing by ~0.6 MB a frame over a replay).
vec3 toLight(GpuLight light, uint type, vec3 p, out float cone) {
  cone = 1.0;
  if (type == kLightDirectional) return -light.direction.xyz;
  vec3 d = light.position.xyz - p;
  float len = length(d);
  vec3 l = len > 0.0 ? d / len : vec3(0.0, 0.0, 1.0);
  if (type == kLightSpot) {
    float c = dot(-l, light.direction.xyz);
    cone = smoothstep(light.cone.x, max(light.cone.y, light.cone.x + 1e-6), c);
  }
  return l;
}

// Unit vector from p towards the eye (n when p is at the eye).
vec3 towardsEye(vec3 eye, vec3 p, vec3 n) {
  vec3 toEye = eye - p;
  float eyeLen = length(toEye);
  return eyeLen > 0.0 ? toEye / eyeLen : n;
}

// (L.N, H.N) of one light at world position p with unit normal n, times the
// spot-cone factor; H = normalize(L + V), V = towardsEye(...).
vec2 shadingTerms(GpuLight light, uint type, vec3 p, vec3 n, vec3 view) {
  float cone;
  vec3 L = toLight(light, type, p, cone);
  vec3 h = L + view;
  float hLen = length(h);
  h = hLen > 0.0 ? h / hLen : n;
  return cone * vec2(dot(L, n), dot(h, n));
}
#endif
