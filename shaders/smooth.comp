#version 460
#extension GL_GOOGLE_include_directive : require
// One Jacobi pass of the smoothing brush (section 3.4, spec "Smoothing") over
// the welded vertices of C: out[k] = (1 - s) o(v_k) + s * mean of o over the
// one-ring of v_k in the welded graph. Reads only the offset buffer (the
// previous pass's values, via each welded vertex's representative); writes
// the separate `result` array, scattered to every copy by scatter.comp.
// ring: CSR over C's welded vertices; ring entries are representatives.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Rep { uint rep[]; };          // per k
layout(std430, binding = 1) readonly buffer RingStart { uint ringStart[]; };  // k+1 entries
layout(std430, binding = 2) readonly buffer Ring { uint ring[]; };
layout(std430, binding = 3) readonly buffer Offsets { float offsets[]; };
layout(std430, binding = 4) writeonly buffer Result { float result[]; };
layout(push_constant) uniform Push { SmoothPush pc; };

void main() {
  uint k = INVOCATION_INDEX();
  if (k >= pc.counts.x) return;
  uint stride = pc.counts.w;
  uint column = pc.counts.z;
  float own = offsets[rep[k] * stride + column];
  uint a = ringStart[k];
  uint b = ringStart[k + 1u];
  if (a == b) {
    result[k] = own;  // an isolated vertex has nothing to average with
    return;
  }
  float sum = 0.0;
  for (uint i = a; i < b; ++i) sum += offsets[ring[i] * stride + column];
  result[k] = mix(own, sum / float(b - a), pc.params.x);
}
