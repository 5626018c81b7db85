// Per-vertex light vectors shared by the shading-term pass.
#ifndef LOCSHADE_LIGHTING_GLSL
#define LOCSHADE_LIGHTING_GLSL
#include "layout.h"

// Unit vector from p towards the light, and the spot-cone factor in [0, 1].
vec3 toLight(GpuLight light, vec3 p, out float cone) {
  cone = 1.0;
  uint type = uint(light.position.w);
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
#endif
