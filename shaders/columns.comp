#version 460
#extension GL_GOOGLE_include_directive : require
// A keyframe offset buffer ([vertex][columns]) copied into one with another
// column count: columns present in both are copied exactly, a new last column
// is 0 (see ColumnsPush in layout.h). One invocation per output float.
#include "common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer In { float inValues[]; };
layout(std430, binding = 1) writeonly buffer Out { float outValues[]; };
layout(push_constant) uniform Push { ColumnsPush pc; };

void main() {
  uint i = INVOCATION_INDEX();
  uint columnsOut = pc.counts.z;
  if (i >= pc.counts.x * columnsOut) return;  // before dividing: columnsOut may be 0
  uint v = i / columnsOut, c = i % columnsOut;
  outValues[i] = c < pc.counts.y ? inValues[v * pc.counts.y + c] : 0.0;
}
