#version 460
#extension GL_GOOGLE_include_directive : require
// The UV bakes: the two raster passes (smallest and largest offset per
// texel) resolved into one value, with the range of the covered texels and
// the texels where overlapping UVs carry offsets further apart than
// params.x (bake/uv_bake.h); with counts.z = 1 also max - min per texel
// (0 where uncovered), which the face map flags texel by texel.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Lo { float lo[]; };
layout(std430, binding = 1) readonly buffer Hi { float hi[]; };
layout(std430, binding = 2) writeonly buffer Out { float outValues[]; };
layout(std430, binding = 3) buffer Stats { uint stats[]; };
layout(std430, binding = 4) writeonly buffer Spread { float outSpread[]; };
layout(push_constant) uniform Push { BakeTexelPush pc; };

// A uint whose unsigned order is the float's order (finite floats).
uint orderKey(float f) {
  uint u = floatBitsToUint(f);
  return (u & 0x80000000u) != 0u ? ~u : u | 0x80000000u;
}

void main() {
  uint i = INVOCATION_INDEX();
  if (i >= pc.counts.x * pc.counts.y) return;
  float a = lo[i];
  float b = hi[i];
  bool spread = pc.counts.z == 1u;
  if (floatBitsToUint(a) == kBakeUncoveredBits) {
    outValues[i] = a;
    if (spread) outSpread[i] = 0.0;
    return;
  }
  outValues[i] = 0.5 * (a + b);
  if (spread) outSpread[i] = b - a;
  atomicAdd(stats[4], 1u);
  atomicMin(stats[0], orderKey(a));
  atomicMax(stats[1], orderKey(b));
  if (b - a > pc.params.x) {
    atomicAdd(stats[2], 1u);
    atomicMin(stats[3], i);
  }
}
