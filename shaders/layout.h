// Buffer layouts and limits shared by C++ and GLSL. Only 16-byte aligned
// members (vec4, mat4, ivec4/uvec4) so std430 and C++ agree without padding
// surprises; per-vertex arrays are tightly packed float arrays (3 floats per
// position) rather than vec3 arrays, which std430 would pad to 16 bytes.
#ifndef LOCSHADE_LAYOUT_H
#define LOCSHADE_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace locshade::gpu::layout {
using vec4 = glm::vec4;
using mat4 = glm::mat4;
using ivec4 = glm::ivec4;
using uvec4 = glm::uvec4;
using uint = std::uint32_t;
#define LOCSHADE_CONST constexpr std::uint32_t
#else
#define LOCSHADE_CONST const uint
#endif

// Workgroup size of every per-vertex compute pass (lavapipe runs 8 lanes per
// SIMD register; 64 keeps every group full on CPUs and GPUs alike).
LOCSHADE_CONST kGroupSize = 64;
// Lights a frame can shade with: each light has a diffuse and a specular term
// per vertex, interpolated as varyings (2 x 4 floats).
LOCSHADE_CONST kMaxLights = 4;
LOCSHADE_CONST kLightDirectional = 0;
LOCSHADE_CONST kLightPoint = 1;
LOCSHADE_CONST kLightSpot = 2;
LOCSHADE_CONST kToneToon = 0;
LOCSHADE_CONST kToneContinuous = 1;
// --view modes of the toon fragment shader.
LOCSHADE_CONST kViewToon = 0;
LOCSHADE_CONST kViewOffset = 1;
LOCSHADE_CONST kViewContours = 2;
LOCSHADE_CONST kViewUnedited = 3;
// Lit / shade / highlight per light, for comparing renderers
// (docs/web-player.md): channel l of lights 0-2 holds 0 (shade), 128/255 (lit) or 1
// (lit with highlight), unencoded.
LOCSHADE_CONST kViewClasses = 4;

struct GpuLight {
  vec4 position;   // xyz: world position (point, spot); w: type
  vec4 direction;  // xyz: unit direction the light travels (directional, spot)
  vec4 color;      // rgb: colour x intensity; a unused
  vec4 cone;       // x: cos(outer), y: cos(inner), z: range (0: infinite)
};

// Everything a frame's shading needs besides per-vertex data.
struct FrameData {
  GpuLight lights[kMaxLights];
  vec4 eye;       // xyz: camera position, world space
  uvec4 counts;   // x: light count, y: tone, z: view mode
  vec4 shading;   // x: threshold d0, y: specular threshold, z: shininess, w: shade level
  vec4 specular;  // rgb: highlight colour, a: unused
};

// Joint matrices a skin may have for deform.comp to read them from a uniform
// block (16 KiB, the smallest maxUniformBufferRange Vulkan allows); larger
// skins read a storage buffer (slower on llvmpipe).
LOCSHADE_CONST kUniformJoints = 256;
LOCSHADE_CONST kSkinNone = 0;
LOCSHADE_CONST kSkinUniform = 1;
LOCSHADE_CONST kSkinStorage = 2;

// deform.comp push constants.
struct DeformPush {
  mat4 model;    // applied when not skinned (morph-only primitives)
  uvec4 counts;  // x: vertices, y: morph targets, z: kSkin*, w: has normal deltas
};

// terms.comp push constants.
struct TermsPush {
  mat4 model;    // positions/normals to world (identity for deformed input)
  uvec4 counts;  // x: vertices, y: light count
};

// Where the raster pass's vertex stage takes positions and normals from
// (toon_vertex.glsl, specialization constant 3):
// rigid: rest geometry, to world by the push constant's model matrix;
LOCSHADE_CONST kVertexRigid = 0;
// deformed: deform.comp's output, already in world space (morph targets, and
// skins beyond kUniformJoints);
LOCSHADE_CONST kVertexDeformed = 1;
// skinned: rest geometry skinned in the vertex stage from the joint block.
LOCSHADE_CONST kVertexSkinned = 2;

// The toon fragment stage's palette (toon.frag, Renderer): for a primitive of
// one base colour in the toon tone, every pixel is one of few colours, one per
// combination of (shade, lit, lit + highlight) per light, computed once per
// frame on the CPU (sRGB-encoded for 8-bit targets). Entry index: per light l,
// 2 bits at 2 l: 0 shade, 1 lit, 2 lit and highlighted.
LOCSHADE_CONST kPaletteEntries = 256;  // 4^kMaxLights

// toon.vert/frag push constants (everything else that selects a variant is a
// specialization constant, see Renderer's raster pass).
struct ToonPush {
  mat4 clipFromLocal;      // clip from the vertex stage's local space (composed in double)
  vec4 worldFromLocal[3];  // rows of the affine world-from-local matrix (rigid only)
  vec4 params;             // x: keyframe weight t (two offset keys: mix(a, b, t))
};

// Points each rbf_eval invocation accumulates against every centre it loads
// (register blocking: ~7x faster than one point per invocation on lavapipe,
// see ../shared/guide/pitfalls.md).
LOCSHADE_CONST kRbfPointsPerInvocation = 8;
// Centres per rbf_eval dispatch: one uniform buffer of 16 KiB, the smallest
// maxUniformBufferRange Vulkan allows, so any device takes it.
LOCSHADE_CONST kRbfCentresPerChunk = 1024;

// rbf_eval.comp push constants. Centres are uploaded relative to the fit's
// origin (subtracted in double on the CPU) as vec4(x, y, z, weight); `model`
// maps the positions buffer to world space minus that origin, composed in
// double, so a rigid instance far from the world origin loses no precision.
struct RbfPush {
  mat4 model;    // u = model * p: positions buffer -> world - origin
  vec4 poly;     // P(u) = poly.x + poly.y * u.x + poly.z * u.y + poly.w * u.z, u = p - origin
  uvec4 counts;  // x: target entries, y: centres in this chunk, z: offset column, w: offset columns
  uvec4 flags;   // x: 1 = add to the column's value (a chunk after the first)
};

// intensity.comp push constants: o += magnitude * (1 - smoothstep(0, radius, d)).
struct IntensityPush {
  vec4 params;   // x: magnitude, y: radius
  uvec4 counts;  // x: entries, z: offset column, w: offset columns
};

// smooth.comp push constants (one Jacobi pass over C).
struct SmoothPush {
  vec4 params;   // x: strength
  uvec4 counts;  // x: welded vertices of C, z: offset column, w: offset columns
};

// scatter.comp push constants: offsets[dst][column] = values[src].
struct ScatterPush {
  uvec4 counts;  // x: entries, z: offset column, w: offset columns
};

// blend.comp push constants: out[i] = mix(a[i], b[i], t) for i < counts.x
// floats (seeding a keyframe from its neighbours). Frames are not blended by
// a pass: the raster pass's vertex stage mixes the two keyframes around the
// frame (toon_vertex.glsl), reading slot s = 2 * light + channel from a
// keyframe column.
LOCSHADE_CONST kOffsetSlots = 2 * kMaxLights;
struct BlendPush {
  vec4 params;   // x: t
  uvec4 counts;  // x: floats
};

// columns.comp push constants: a keyframe buffer re-laid out with one column
// more or less, out[v * counts.z + c] = c < counts.y ? in[v * counts.y + c] : 0
// for counts.x vertices (a (light, channel) pair's first stroke adds the last
// column; undoing it removes it).
// layers.comp push constants (session::OffsetStore, light and expression
// keys): per float i of a [vertex][columns] buffer, with c = i % columns,
// mode 0: out = w[c]·a; 1: out += w[c]·a; 2: out += a − b.
struct LayersPush {
  vec4 weights[2];  // w[c] for columns 0-3 and 4-7
  uvec4 counts;     // x: floats, y: columns, z: mode
};

struct ColumnsPush {
  uvec4 counts;  // x: vertices, y: columns in, z: columns out
};

// The MToon bake (bake/uv_bake.h). bake_uv.vert / .frag draw a primitive
// with TEXCOORD_0 as its position and write its offset
// mix(a[i], b[i], params.x), i = vertex * counts.x + counts.y, as colour, and
// as depth a monotonic map of it (0.5 + params.y * atan(o) / pi): params.y
// = +1 keeps the smallest value where triangles overlap (depth test LESS),
// -1 the largest. A texel no triangle covers keeps kBakeUncovered.
LOCSHADE_CONST kBakeUncoveredBits = 0x7F61B1E6u;  // 3.0e38f
struct BakeRasterPush {
  vec4 params;   // x: t, y: +1 (keep the minimum) or -1 (the maximum)
  uvec4 counts;  // x: floats per vertex, y: column
};
// bake_resolve.comp: per texel, out = (min + max) / 2 of the two raster
// passes; stats: [0] smallest min, [1] largest max (order-preserving keys of
// the floats), [2] texels whose max - min > params.x, [3] the first of them,
// [4] covered texels.
// bake_dilate.comp: an uncovered texel takes the mean of its covered
// neighbours (8-connected), for counts.x x counts.y texels.
struct BakeTexelPush {
  vec4 params;   // x: the largest max - min that is not a conflict
  uvec4 counts;  // x: width, y: height, z: 1 = bake_resolve.comp also writes max - min
};

// The face-map bake (bake/face_map.h, docs/face-map.md). face_sweep.comp
// reads per texel a vector x of `channels` floats, planar [channel][texel]:
// the world normal (3), the offset of the key light's diffuse channel
// without its light keys, then each of its light keys' offsets; and rows of
// the same channels padded with zeros to a multiple of 4 floats, [row][channel]:
// (L.x, L.y, L.z, 1, w_0 .. w_K-1), L the
// unit vector towards the light at one angle of the sweep and w_k the light
// keys' blend weights there, so that row . x - d0 = L.N + o - d0, lit where
// >= 0. The rows are six sets: right and left at the sweep's elevation
// (counts.z angles 0..pi each), then right above, right below, left above,
// left below it (counts.w angles each).
LOCSHADE_CONST kFaceMaxKeys = 24;
LOCSHADE_CONST kFaceMaxChannels = 4 + kFaceMaxKeys;
// Bits of a texel's flags (outFlags).
LOCSHADE_CONST kFaceCovered = 1u;
LOCSHADE_CONST kFaceRightFlipsTwice = 2u;  // lit, shade, lit (or more) as the light goes round
LOCSHADE_CONST kFaceRightTurnsLit = 4u;    // shade at the front, lit further round
LOCSHADE_CONST kFaceLeftFlipsTwice = 8u;
LOCSHADE_CONST kFaceLeftTurnsLit = 16u;
LOCSHADE_CONST kFaceOverlap = 32u;         // overlapping UVs carry different normals or offsets
LOCSHADE_CONST kFaceRightElevation = 64u;  // the edit's angle moves with the light's elevation
LOCSHADE_CONST kFaceLeftElevation = 128u;
// A texel without an edit (every offset 0) is swept in closed form instead:
// L(angle).N - d0 = cos(e) (cos(angle) F.N + side sin(angle) R.N) + sin(e) U.N - d0,
// from the head's frame (forward, right, up) and the sets' elevations e.
struct FaceSweepPush {
  vec4 params;   // x: main step (rad), y: elevation step (rad), z: elevation tolerance (rad), w: d0
  uvec4 counts;  // x: texels, y: channels, z: angles per main set, w: angles per elevation set
  vec4 forward;  // xyz: the head's forward (world)
  vec4 right;    // xyz: its right
  vec4 up;       // xyz: its up
  vec4 elevations;  // x: the sweep's, y: above, z: below (radians)
};

#ifdef __cplusplus
}  // namespace locshade::gpu::layout
#endif
#undef LOCSHADE_CONST
#endif
