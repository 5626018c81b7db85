// The raster pass's per-vertex work, shared by toon.vert and the test that
// captures it against the fp64 references (tests/shaders/capture_toon.vert):
// the vertex's world position and unit normal (rest geometry through the
// model matrix, deform.comp's output, or skinned here from the joint block),
// per light the terms L.N and H.N (the same functions as terms.comp), and per
// light and channel the frame's offset (one buffer as it is, or the blend of
// the two neighbouring keyframes, section 3.2, done here instead of a pass).
//
// Everything per vertex is a vertex attribute: on llvmpipe a vertex fetch is
// a vector gather, while a storage-buffer read at a per-vertex index is a loop
// over the SIMD lanes (skinning in deform.comp cost ~10 ms for 47k vertices,
// here it is part of the vertex stage's few ms). Attributes a variant does not
// use read a zero stream (Renderer's raster pass).
#ifndef LOCSHADE_TOON_VERTEX_GLSL
#define LOCSHADE_TOON_VERTEX_GLSL
#extension GL_EXT_control_flow_attributes : require
#include "common.glsl"
#include "lighting.glsl"

// Uniform blocks: read as constants (or a gather at a per-vertex index).
layout(std140, binding = 0) uniform Frame {
  FrameData frame;
};
layout(std140, binding = 1) uniform JointBlock {
  mat4 jointBlock[kUniformJoints];
};
layout(push_constant) uniform Push {
  ToonPush pc;
};

// The variant (specialization constants shared with toon.frag; Renderer).
layout(constant_id = 0) const uint kView = kViewToon;
layout(constant_id = 2) const uint kLights = 1;             // 1..kMaxLights: loops unroll
layout(constant_id = 3) const uint kSource = kVertexRigid;  // kVertex* (layout.h)
layout(constant_id = 4) const uint kOffsetColumns = 0;      // floats per vertex per key; 0: none
layout(constant_id = 5) const uint kOffsetKeys = 1;         // 1: key a as is; 2: mix(a, b, t)
// Column of the offset keys that holds slot s = 2 * light + channel (0
// diffuse, 1 specular); -1: that channel is unedited (offset 0).
layout(constant_id = 6) const int kSlot0 = -1;
layout(constant_id = 7) const int kSlot1 = -1;
layout(constant_id = 8) const int kSlot2 = -1;
layout(constant_id = 9) const int kSlot3 = -1;
layout(constant_id = 10) const int kSlot4 = -1;
layout(constant_id = 11) const int kSlot5 = -1;
layout(constant_id = 12) const int kSlot6 = -1;
layout(constant_id = 13) const int kSlot7 = -1;
// kLight* of light l in bits 2 l, 2 l + 1 (the frame block's position.w, as a
// constant: see toLight in lighting.glsl).
layout(constant_id = 16) const uint kLightTypes = 0;

layout(location = 0) in vec3 inPosition;  // local space (kSource)
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inColor;    // linear base colour
layout(location = 3) in uvec4 inJoints;  // kVertexSkinned only
layout(location = 4) in vec4 inWeights;  // kVertexSkinned only
// Offset keys a and b: columns 0-3 and 4-7 of [vertex][kOffsetColumns].
layout(location = 5) in vec4 inKeyA0;
layout(location = 6) in vec4 inKeyA1;
layout(location = 7) in vec4 inKeyB0;
layout(location = 8) in vec4 inKeyB1;

struct ToonVertex {
  vec4 clip;            // gl_Position
  vec3 world;           // world position
  vec3 normal;          // unit world normal
  vec4 lambert;         // per light: L.N (times the spot cone); 0 beyond kLights
  vec4 blinn;           // per light: H.N
  vec4 diffuseOffset;   // per light: the frame's offset of L.N (0 when unedited)
  vec4 specularOffset;  // per light: the frame's offset of H.N
};

// The weighted sum of the vertex's joint matrices. GpuScene stores each
// vertex's joints by descending weight, so the loop stops at the first zero
// weight; llvmpipe leaves a loop once every lane of its SIMD group has, so a
// group of one- or two-joint vertices gathers one or two matrices, not four
// (unrolled, every tap runs under a mask).
mat4 skinMatrix() {
  mat4 m = mat4(0.0);
  [[dont_unroll]] for (uint k = 0u; k < 4u; ++k) {
    float w = inWeights[k];
    if (w == 0.0) break;
    m += w * jointBlock[inJoints[k]];
  }
  return m;
}

int slotColumn(uint s) {
  const int slots[8] = int[8](kSlot0, kSlot1, kSlot2, kSlot3, kSlot4, kSlot5, kSlot6, kSlot7);
  return kOffsetColumns == 0u ? -1 : slots[s];
}

// The offset of slot s (s and the column are constants once the light loop unrolls).
float slotOffset(uint s) {
  int c = slotColumn(s);
  if (c < 0) return 0.0;
  float a = c < 4 ? inKeyA0[c & 3] : inKeyA1[c & 3];
  if (kOffsetKeys == 1u) return a;
  float b = c < 4 ? inKeyB0[c & 3] : inKeyB1[c & 3];
  return mix(a, b, pc.params.x);
}

ToonVertex toonVertex() {
  ToonVertex v;
  vec3 p = inPosition;
  vec3 n = inNormal;
  if (kSource == kVertexSkinned) {  // as deform.comp
    mat4 m = skinMatrix();
    p = (m * vec4(p, 1.0)).xyz;
    n = transformNormal(mat3(m), n);
  }
  v.clip = pc.clipFromLocal * vec4(p, 1.0);
  if (kSource == kVertexRigid) {  // as terms.comp with the instance matrix
    mat4 model = transpose(
        mat4(pc.worldFromLocal[0], pc.worldFromLocal[1], pc.worldFromLocal[2], vec4(0, 0, 0, 1)));
    p = (model * vec4(p, 1.0)).xyz;
    n = transformNormal(mat3(model), n);
  }
  v.world = p;
  v.normal = unitNormal(n);
  vec3 view = towardsEye(frame.eye.xyz, p, v.normal);
  v.lambert = vec4(0.0);
  v.blinn = vec4(0.0);
  v.diffuseOffset = vec4(0.0);
  v.specularOffset = vec4(0.0);
  for (uint l = 0u; l < kLights; ++l) {
    vec2 t = shadingTerms(frame.lights[l], (kLightTypes >> (2u * l)) & 3u, p, v.normal, view);
    v.lambert[l] = t.x;
    v.blinn[l] = t.y;
    v.diffuseOffset[l] = slotOffset(2u * l);
    v.specularOffset[l] = slotOffset(2u * l + 1u);
  }
  return v;
}

// What the fragment stage thresholds, per light l: L.N + o (the offset view:
// L.N alone, its offset passed apart) and H.N + o; -1 beyond kLights.
void toonTerms(ToonVertex v, out vec4 diffuse, out vec4 specular) {
  diffuse = vec4(-1.0);
  specular = vec4(-1.0);
  for (uint l = 0u; l < kLights; ++l) {
    diffuse[l] = kView == kViewOffset ? v.lambert[l] : v.lambert[l] + v.diffuseOffset[l];
    specular[l] = v.blinn[l] + v.specularOffset[l];
  }
}
#endif
