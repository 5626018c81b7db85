#version 460
// Test-only (gpu_validation_test): dst[0] = src[pc.index.x], with no bounds
// check, so an index past the end of `src` is the out-of-bounds read
// GPU-assisted validation must report (lavapipe itself returns 0 silently).
layout(local_size_x = 1) in;

layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uvec4 index; } pc;

void main() {
  dst[0] = src[pc.index.x];
}
