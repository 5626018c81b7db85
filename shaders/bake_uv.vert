#version 460
#extension GL_GOOGLE_include_directive : require
// The MToon bake's raster pass (bake/uv_bake.h): a primitive drawn in UV
// space, TEXCOORD_0 as its position, carrying its offset at the bake frame,
// mix(a, b, t) as the toon pass's vertex stage mixes the two keyframes
// around a frame (toon_vertex.glsl), so each vertex carries the same float.
// glTF's UV origin is the image's first (top-left) texel; Vulkan's NDC
// (-1, -1) is the framebuffer's first texel: uv * 2 - 1 maps one onto the
// other without a flip.
#include "layout.h"

layout(location = 0) in vec2 inUv;
// Keyframe buffers as storage buffers at the vertex's index: slower than
// vertex attributes on llvmpipe, but one pipeline serves every column layout
// and a bake draws each primitive twice, once.
layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(push_constant) uniform Push { BakeRasterPush pc; };
layout(location = 0) out float outOffset;

void main() {
  uint i = uint(gl_VertexIndex) * pc.counts.x + pc.counts.y;
  outOffset = mix(a[i], b[i], pc.params.x);
  gl_Position = vec4(inUv * 2.0 - 1.0, 0.0, 1.0);
}
