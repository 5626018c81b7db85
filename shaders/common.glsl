// Helpers shared by the compute shaders.
#ifndef LOCSHADE_COMMON_GLSL
#define LOCSHADE_COMMON_GLSL
#include "layout.h"

// Flat invocation index; dispatches above 65535 groups fold into y.
#define INVOCATION_INDEX() \
  ((gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * kGroupSize + gl_LocalInvocationID.x)
#define LOAD3(buf, i) vec3(buf[3u * (i)], buf[3u * (i) + 1u], buf[3u * (i) + 2u])
#define STORE3(buf, i, v) \
  buf[3u * (i)] = (v).x;  \
  buf[3u * (i) + 1u] = (v).y; \
  buf[3u * (i) + 2u] = (v).z

// Transforms a normal by the linear part of m: the cofactor matrix, which is
// the inverse transpose scaled by det(m) (the sign of det is restored so a
// mirroring transform keeps outward normals outward). Not normalised.
vec3 transformNormal(mat3 m, vec3 n) {
  mat3 cof = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
  float det = dot(m[0], cof[0]);
  // 1 - 2 [det < 0] rather than a select: no branch on (possibly uniform) data.
  return (1.0 - 2.0 * float(det < 0.0)) * (cof * n);
}

// n / |n|, or +Z for a zero normal.
vec3 unitNormal(vec3 n) {
  float len = length(n);
  return len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
}

// Linear blend skinning: the weighted sum of four joint matrices read from a
// uniform block BLOCK (deform.comp; the vertex stage has its own loop,
// toon_vertex.glsl). On llvmpipe a
// uniform-block read at a per-vertex index is a gather; a storage-buffer read
// is a loop over the SIMD lanes per component.
#define SKIN_MATRIX(BLOCK, JOINTS, WEIGHTS)                            \
  ((WEIGHTS).x * BLOCK[(JOINTS).x] + (WEIGHTS).y * BLOCK[(JOINTS).y] + \
   (WEIGHTS).z * BLOCK[(JOINTS).z] + (WEIGHTS).w * BLOCK[(JOINTS).w])
#endif
