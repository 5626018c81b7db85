#version 460
#extension GL_GOOGLE_include_directive : require
// Vertex pulling from the pass outputs: position, shading terms, offsets,
// base colour. Per light, term + offset is interpolated and thresholded per
// fragment (eq. 1 / eq. 6).
#include "layout.h"

layout(std430, binding = 0) readonly buffer Pos { float pos[]; };
layout(std430, binding = 1) readonly buffer Terms { float terms[]; };
layout(std430, binding = 2) readonly buffer Offsets { float offsets[]; };  // [vertex][column]
layout(std430, binding = 3) readonly buffer Colors { vec4 colors[]; };
// A uniform block: read per fragment, see PipelineLayout's uniformMask.
layout(std140, binding = 4) uniform Frame { FrameData frame; };
layout(push_constant) uniform Push { ToonPush pc; };

layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outDiffuse;   // term + offset per light
layout(location = 2) out vec4 outSpecular;  // term + offset per light
layout(location = 3) out vec4 outOffset;    // diffuse offset per light (offset view)
layout(location = 4) out vec4 outRawDiffuse;  // term alone (unedited view)
layout(location = 5) out vec4 outRawSpecular;

void main() {
  uint v = uint(gl_VertexIndex);
  vec3 p = vec3(pos[3u * v], pos[3u * v + 1u], pos[3u * v + 2u]);
  gl_Position = pc.viewProjModel * vec4(p, 1.0);
  outColor = colors[v];
  uint lights = pc.counts.x;
  uint columns = pc.counts.y;
  outDiffuse = vec4(-1.0);
  outSpecular = vec4(-1.0);
  outOffset = vec4(0.0);
  for (uint l = 0u; l < lights; ++l) {
    float d = terms[(v * lights + l) * 2u];
    float s = terms[(v * lights + l) * 2u + 1u];
    outRawDiffuse[l] = d;
    outRawSpecular[l] = s;
    float od = pc.diffuseSlot[l] >= 0 ? offsets[v * columns + uint(pc.diffuseSlot[l])] : 0.0;
    float os = pc.specularSlot[l] >= 0 ? offsets[v * columns + uint(pc.specularSlot[l])] : 0.0;
    outOffset[l] = od;
    outDiffuse[l] = d + od;
    outSpecular[l] = s + os;
  }
}
