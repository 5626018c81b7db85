#version 460
#extension GL_GOOGLE_include_directive : require
// toon.vert for the commonest frame: a palette (flat-coloured instance, toon
// tone, toon or unedited view) and at most two lights. The fragment stage
// (toon_narrow.frag) reads nothing but the terms of lights 0 and 1, so this
// writes one varying instead of toon.vert's four: lavapipe's vertex stage
// and triangle setup run on one thread, and every varying costs both.
#include "toon_vertex.glsl"

layout(location = 1) out vec4 outTerms01;  // (d0, s0, d1, s1) as toon.vert

void main() {
  ToonVertex v = toonVertex();
  gl_Position = v.clip;
  vec4 diffuse, specular;
  toonTerms(v, diffuse, specular);  // kLights <= 2 here
  outTerms01 = vec4(diffuse.x, specular.x, diffuse.y, specular.y);
}
