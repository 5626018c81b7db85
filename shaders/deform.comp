#version 460
#extension GL_GOOGLE_include_directive : require
// Per-frame deformation of one primitive: morph targets, then linear blend
// skinning (or the model matrix). Output in world space. Primitives with
// neither skin nor morphs are never dispatched.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer RestPos { float restPos[]; };
layout(std430, binding = 1) readonly buffer RestNrm { float restNrm[]; };
layout(std430, binding = 2) readonly buffer Joints { uvec4 joints[]; };
layout(std430, binding = 3) readonly buffer Weights { vec4 weights[]; };
layout(std430, binding = 4) readonly buffer JointMatrices { mat4 jointMatrices[]; };
layout(std430, binding = 5) readonly buffer MorphPos { float morphPos[]; };  // [target][vertex][3]
layout(std430, binding = 6) readonly buffer MorphNrm { float morphNrm[]; };
layout(std430, binding = 7) readonly buffer MorphWeights { float morphWeights[]; };
layout(std430, binding = 8) writeonly buffer OutPos { float outPos[]; };
layout(std430, binding = 9) writeonly buffer OutNrm { float outNrm[]; };
layout(push_constant) uniform Push { DeformPush pc; };

void main() {
  uint v = INVOCATION_INDEX();
  uint n = pc.counts.x;
  if (v >= n) return;
  vec3 p = LOAD3(restPos, v);
  vec3 nrm = LOAD3(restNrm, v);
  for (uint t = 0u; t < pc.counts.y; ++t) {
    float w = morphWeights[t];
    if (w == 0.0) continue;
    p += w * LOAD3(morphPos, t * n + v);
    if (pc.counts.w != 0u) nrm += w * LOAD3(morphNrm, t * n + v);
  }
  mat4 m = pc.model;
  if (pc.counts.z != 0u) {
    uvec4 j = joints[v];
    vec4 w = weights[v];
    m = w.x * jointMatrices[j.x] + w.y * jointMatrices[j.y] + w.z * jointMatrices[j.z] +
        w.w * jointMatrices[j.w];
  }
  vec3 wp = (m * vec4(p, 1.0)).xyz;
  vec3 wn = transformNormal(mat3(m), nrm);
  float len = length(wn);
  wn = len > 0.0 ? wn / len : vec3(0.0, 0.0, 1.0);
  STORE3(outPos, v, wp);
  STORE3(outNrm, v, wn);
}
