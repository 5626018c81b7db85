#version 460
#extension GL_GOOGLE_include_directive : require
// Benchmark only: shaders/rbf_eval.comp as it was before its centres moved to
// a uniform buffer (centres in a storage buffer, any count, one dispatch),
// kept so the benchmark shows what that move bought on the device it runs on.
// Evaluates the offset function of eq. 7, f(p) = sum_i w_i |p - x_i| + P(p),
// at the posed vertices of D only, writing the keyframe's offset column.
// targets[k] = (glTF vertex to write, glTF vertex whose position is used: the
// welded representative, so every copy of a welded vertex gets one value).
// Each invocation accumulates kRbfPointsPerInvocation targets against every
// centre it loads (register blocking); the sum runs in one fixed order, so the
// result is bit-identical run to run.
#include "../shaders/common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Pos { float pos[]; };
layout(std430, binding = 1) readonly buffer Targets { uvec2 targets[]; };
layout(std430, binding = 2) readonly buffer Centres { vec4 centres[]; };
layout(std430, binding = 3) buffer Offsets { float offsets[]; };
layout(push_constant) uniform Push { RbfPush pc; };

#define K kRbfPointsPerInvocation

void main() {
  uint first = INVOCATION_INDEX() * K;
  uint count = pc.counts.x;
  if (first >= count) return;
  vec3 u[K];
  float sum[K];
  for (uint j = 0u; j < K; ++j) {
    uint k = min(first + j, count - 1u);
    u[j] = (pc.model * vec4(LOAD3(pos, targets[k].y), 1.0)).xyz;
    sum[j] = 0.0;
  }
  for (uint i = 0u; i < pc.counts.y; ++i) {
    vec4 c = centres[i];
    for (uint j = 0u; j < K; ++j) sum[j] += c.w * length(u[j] - c.xyz);
  }
  for (uint j = 0u; j < K; ++j) {
    uint k = first + j;
    if (k >= count) break;
    float p = pc.poly.x + dot(pc.poly.yzw, u[j]);
    offsets[targets[k].x * pc.counts.w + pc.counts.z] = sum[j] + p;
  }
}
