#version 460
#extension GL_GOOGLE_include_directive : require
// Intensity brush (section 3.4): o += magnitude * (1 - smoothstep(0, radius, d))
// over C. entries[k] = (glTF vertex, floatBits(d)), every copy of a welded
// vertex listed with the welded vertex's d.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Entries { uvec2 entries[]; };
layout(std430, binding = 1) buffer Offsets { float offsets[]; };
layout(push_constant) uniform Push { IntensityPush pc; };

void main() {
  uint k = INVOCATION_INDEX();
  if (k >= pc.counts.x) return;
  uvec2 e = entries[k];
  float d = uintBitsToFloat(e.y);
  uint slot = e.x * pc.counts.w + pc.counts.z;
  offsets[slot] += pc.params.x * (1.0 - smoothstep(0.0, pc.params.y, d));
}
