#version 460
#extension GL_GOOGLE_include_directive : require
// Keyframe interpolation (section 3.2): the frame's offsets are the linear
// blend of the two neighbouring keyframes' offsets, out = a + t (b - a).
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
