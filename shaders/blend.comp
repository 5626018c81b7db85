#version 460
#extension GL_GOOGLE_include_directive : require
// Keyframe seeding (stroke-log spec, "Keyframe seeding"): a new keyframe
// starts from the linear blend of its two neighbours, out = mix(a, b, t), the
// same mix the raster pass's vertex stage makes for a frame (section 3.2).
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(std430, binding = 2) writeonly buffer Out { float outValues[]; };
layout(push_constant) uniform Push { BlendPush pc; };

void main() {
  uint i = INVOCATION_INDEX();
  if (i >= pc.counts.x) return;
  outValues[i] = mix(a[i], b[i], pc.params.x);
}
