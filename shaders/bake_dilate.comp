#version 460
#extension GL_GOOGLE_include_directive : require
// The MToon bake's dilation, one texel per pass: an uncovered texel takes
// the mean of its covered 8-neighbours (none: it stays uncovered), so that
// bilinear filtering and mipmaps near a UV seam read offsets of the island,
// not the value of empty texture (bake/uv_bake.h). Covered texels are copied.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer In { float inValues[]; };
layout(std430, binding = 1) writeonly buffer Out { float outValues[]; };
layout(push_constant) uniform Push { BakeTexelPush pc; };

void main() {
  uint i = INVOCATION_INDEX();
  uint w = pc.counts.x;
  uint h = pc.counts.y;
  if (i >= w * h) return;
  float v = inValues[i];
  if (floatBitsToUint(v) != kBakeUncoveredBits) {
    outValues[i] = v;
    return;
  }
  int x = int(i % w);
  int y = int(i / w);
  float sum = 0.0;
  uint n = 0u;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      int nx = x + dx;
      int ny = y + dy;
      if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= int(w) || ny >= int(h)) continue;
      float u = inValues[uint(ny) * w + uint(nx)];
      if (floatBitsToUint(u) == kBakeUncoveredBits) continue;
      sum += u;
      n += 1u;
    }
  }
  outValues[i] = n > 0u ? sum / float(n) : v;
}
