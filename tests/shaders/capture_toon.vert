#version 460
#extension GL_GOOGLE_include_directive : require
// render_test's capture of the raster pass's vertex stage: the same per-vertex
// function as toon.vert (toon_vertex.glsl) with the same inputs, drawn as one
// point per vertex; each vertex stores its results for the fp64 comparison
// and is placed outside the clip volume, so nothing is rasterised.
#include "../shaders/toon_vertex.glsl"

// Per vertex: clip (4), world (3), normal (3), lambert (4), blinn (4),
// diffuse offset (4), specular offset (4).
const uint kCaptureFloats = 26u;
layout(std430, binding = 2) writeonly buffer Capture { float captured[]; };

void store(inout uint at, vec4 v, uint n) {
  for (uint k = 0u; k < n; ++k) captured[at + k] = v[k];
  at += n;
}

void main() {
  ToonVertex v = toonVertex();
  uint at = uint(gl_VertexIndex) * kCaptureFloats;
  store(at, v.clip, 4u);
  store(at, vec4(v.world, 0.0), 3u);
  store(at, vec4(v.normal, 0.0), 3u);
  store(at, v.lambert, 4u);
  store(at, v.blinn, 4u);
  store(at, v.diffuseOffset, 4u);
  store(at, v.specularOffset, 4u);
  gl_Position = vec4(0.0, 0.0, -1.0, 1.0);  // z < 0: clipped
  gl_PointSize = 1.0;
}
