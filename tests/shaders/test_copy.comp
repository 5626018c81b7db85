#version 460
// Test-only (gpu_validation_test): dst[i] = src[i] + 1 over pc.count floats.
// Two dispatches chained through one buffer with no barrier between them are
// the read-after-write hazard synchronization validation must report.
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uvec4 count; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count.x) return;
  dst[i] = src[i] + 1.0;
}
