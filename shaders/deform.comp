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
// Skins of up to kUniformJoints joints read their matrices from a uniform
// block, larger ones from a storage buffer (DeformPush::counts.z). On
// llvmpipe a storage-buffer read at a per-vertex index is a loop over the SIMD
// lanes per component, a uniform-block read a gather: the 64 matrix reads per
// vertex took ~60% of the pass from a storage buffer.
layout(std430, binding = 4) readonly buffer JointMatrices { mat4 jointMatrices[]; };
layout(std140, binding = 10) uniform JointBlock { mat4 jointBlock[kUniformJoints]; };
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
  if (pc.counts.z != kSkinNone) {
    uvec4 j = joints[v];
    vec4 w = weights[v];
    if (pc.counts.z == kSkinUniform) {
      m = SKIN_MATRIX(jointBlock, j, w);
    } else {
      // A loop, not the expression above: llvmpipe runs both sides of a
      // branch under a mask, and a loop of zero trips costs one masked pass.
      m = mat4(0.0);
      const uint taps = pc.counts.z == kSkinStorage ? 4u : 0u;
      for (uint k = 0u; k < taps; ++k) m += w[k] * jointMatrices[j[k]];
    }
  }
  vec3 wp = (m * vec4(p, 1.0)).xyz;
  vec3 wn = unitNormal(transformNormal(mat3(m), nrm));
  STORE3(outPos, v, wp);
  STORE3(outNrm, v, wn);
}
