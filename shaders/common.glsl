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
  return (det < 0.0 ? -1.0 : 1.0) * (cof * n);
}
#endif
