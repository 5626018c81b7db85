#version 460
// The frame benchmark's yardstick (bench/bare_raster.h): the same triangles
// as a locshade frame, positions only, no per-vertex work but the transform.
layout(push_constant) uniform Push { mat4 viewProj; } pc;
layout(location = 0) in vec3 inPosition;

void main() { gl_Position = pc.viewProj * vec4(inPosition, 1.0); }
