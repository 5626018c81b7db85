#version 460
#extension GL_GOOGLE_include_directive : require
// The MToon bake's raster pass: the interpolated offset as colour, and as
// depth a strictly monotonic map of it into (0, 1), so that where triangles
// overlap in UV space the depth test (LESS) keeps the smallest offset
// (params.y = +1) or the largest (-1): two passes give both, and the resolve
// pass finds texels where overlapping triangles disagree.
#include "layout.h"

layout(push_constant) uniform Push { BakeRasterPush pc; };
layout(location = 0) in float inOffset;
layout(location = 0) out float outValue;

void main() {
  outValue = inOffset;
  gl_FragDepth = 0.5 + pc.params.y * atan(inOffset) * (1.0 / 3.14159265358979);
}
