#version 460
#extension GL_GOOGLE_include_directive : require
// The offsets of a frame beyond the time keys: the light-key blend
// Σ_k w_k·L_k (edit/light_keys.h) and the expression deltas Σ_j w_j·Δ_j, one
// key buffer per dispatch accumulated into `out` (session::FrameComposer), and
// a stroke's change added to a key buffer (out += a − b).
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(std430, binding = 2) buffer Out { float outValues[]; };
layout(push_constant) uniform Push { LayersPush pc; };

void main() {
  uint i = INVOCATION_INDEX();
  if (i >= pc.counts.x) return;
  uint c = i % pc.counts.y;
  float w = pc.weights[c >> 2][c & 3u];
  if (pc.counts.z == 0u)
    outValues[i] = w * a[i];
  else if (pc.counts.z == 1u)
    outValues[i] = outValues[i] + w * a[i];
  else {
    // only where the stroke changed something: elsewhere the key keeps its
    // bits (x + 0 would turn -0 into +0)
    float d = a[i] - b[i];
    if (d != 0.0) outValues[i] = outValues[i] + d;
  }
}
