#version 460
#extension GL_GOOGLE_include_directive : require
// Per vertex: position, base colour, and per light the shading term plus the
// frame's offset; term + offset is interpolated and thresholded per fragment
// (eq. 1 / eq. 6). The per-vertex work is toon_vertex.glsl's.
#include "toon_vertex.glsl"

layout(location = 0) out vec4 outColor;
// Per light l: diffuse term + offset (offset view: the term) and specular term
// + offset, as (d0, s0, d1, s1) and (d2, s2, d3, s3): below three lights the
// fragment stage reads one slot (toon.frag).
layout(location = 1) out vec4 outTerms01;
layout(location = 2) out vec4 outTerms23;
layout(location = 3) out vec4 outOffset;  // per light: diffuse offset (offset view)

void main() {
  ToonVertex v = toonVertex();
  gl_Position = v.clip;
  outColor = inColor;
  outOffset = v.diffuseOffset;  // 0 beyond kLights
  vec4 diffuse, specular;
  toonTerms(v, diffuse, specular);
  outTerms01 = vec4(diffuse.x, specular.x, diffuse.y, specular.y);
  outTerms23 = vec4(diffuse.z, specular.z, diffuse.w, specular.w);
}
