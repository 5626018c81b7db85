#version 460
#extension GL_GOOGLE_include_directive : require
// Keyframe interpolation (section 3.2): the frame's offsets are the linear
// blend of the two neighbouring keyframes' offsets, out = a + t (b - a)
// (see BlendPush in layout.h for the two output layouts).
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(std430, binding = 2) writeonly buffer Out { float outValues[]; };
layout(push_constant) uniform Push { BlendPush pc; };

void main() {
  uint i = INVOCATION_INDEX();
  if (pc.counts.y == 0u) {
    if (i >= pc.counts.x) return;
    outValues[i] = mix(a[i], b[i], pc.params.x);
    return;
  }
  // one invocation per (vertex, slot): the vertex-attribute layout of the
  // raster pass, so it fetches the offsets with no copy
  uint v = i / kOffsetSlots, s = i % kOffsetSlots;
  if (v >= pc.counts.x) return;
  int c = s < 4u ? pc.slotColumn0[s] : pc.slotColumn1[s - 4u];
  float value = 0.0;
  if (c >= 0) {
    uint k = v * pc.counts.z + uint(c);
    value = mix(a[k], b[k], pc.params.x);
  }
  outValues[i] = value;
}
