#version 460
#extension GL_GOOGLE_include_directive : require
// offsets[entries[k].x][column] = values[entries[k].y]: writes one value per
// welded vertex to all of its glTF copies.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Entries { uvec2 entries[]; };
layout(std430, binding = 1) readonly buffer Values { float values[]; };
layout(std430, binding = 2) buffer Offsets { float offsets[]; };
layout(push_constant) uniform Push { ScatterPush pc; };

void main() {
  uint k = INVOCATION_INDEX();
  if (k >= pc.counts.x) return;
  uvec2 e = entries[k];
  offsets[e.x * pc.counts.w + pc.counts.z] = values[e.y];
}
