#version 460
#extension GL_GOOGLE_include_directive : require
// The face-map bake's normals (bake/face_map.h): each vertex's unit normal in
// world space at the bake frame, as the shading-term pass computes the N of
// its L.N (terms.comp), written [vertex][3] so that the UV raster carries
// them like offsets (TermsPush: model, counts.x vertices).
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Nrm { float nrm[]; };
layout(std430, binding = 1) writeonly buffer Out { float outNormals[]; };
layout(push_constant) uniform Push { TermsPush pc; };

void main() {
  uint v = INVOCATION_INDEX();
  if (v >= pc.counts.x) return;
  vec3 n = unitNormal(transformNormal(mat3(pc.model), LOAD3(nrm, v)));
  STORE3(outNormals, v, n);
}
