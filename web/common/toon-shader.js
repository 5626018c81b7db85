// The engine's toon model in GLSL ES 3.00 for WebGL 2: deformation as
// shaders/deform.comp, shading terms as shaders/terms.comp (per vertex, world
// space), offsets added as shaders/toon.vert, bands and colour as
// shaders/toon.frag. Keep the four in step with those files.
//
// Vertex attributes: position, normal, locshadeBaseColor, and skinIndex /
// skinWeight when skinned: at most 5 of WebGL's 16. Keyframe offsets, morph
// deltas and joint matrices are read from float textures by gl_VertexID (the
// glTF vertex index), so any number of keyframes, columns and morph targets
// fits.
import * as THREE from 'three';

// Lights a frame shades with (shaders/layout.h, kMaxLights).
export const MAX_LIGHTS = 4;
// Views (shaders/layout.h): the toon shading, and kViewClasses.
export const VIEW_TOON = 0;
export const VIEW_CLASSES = 4;

const VERTEX = /* glsl */ `
precision highp float;
precision highp int;
precision highp sampler2D;

in vec3 position;
in vec3 normal;
in vec4 locshadeBaseColor;

uniform mat4 uViewProj;       // world -> clip
uniform mat4 uViewProjModel;  // mesh -> clip (rigid primitives, composed in double)
uniform mat4 uModel;          // mesh -> world (rigid and morph-only primitives)
uniform vec3 uEye;
uniform vec4 uLightPosition[LIGHTS];   // xyz, w: type (0 directional, 1 point, 2 spot)
uniform vec4 uLightDirection[LIGHTS];  // the way the light travels
uniform vec4 uLightCone[LIGHTS];       // x: cos(outer), y: cos(inner)
uniform int uVertexCount;

out vec4 vColor;
out vec4 vDiffuse;   // per light: L.N + o
out vec4 vSpecular;  // per light: H.N + o

// texel i of a float texture laid out in rows of width texels
vec4 fetch(sampler2D data, int width, int i) {
  return texelFetch(data, ivec2(i % width, i / width), 0);
}

#ifdef SKINNED
in vec4 skinIndex;
in vec4 skinWeight;
uniform sampler2D uJoints;  // joint j: texels (0..3, j), the columns of world * inverseBind
mat4 joint(float j) {
  int row = int(j);
  return mat4(texelFetch(uJoints, ivec2(0, row), 0), texelFetch(uJoints, ivec2(1, row), 0),
              texelFetch(uJoints, ivec2(2, row), 0), texelFetch(uJoints, ivec2(3, row), 0));
}
#endif

#if MORPH_TARGETS > 0
uniform sampler2D uMorphs;  // [target][vertex][2]: position delta, normal delta
uniform int uMorphWidth;
uniform vec4 uMorphWeights[(MORPH_TARGETS + 3) / 4];
#endif

#if OFFSET_GROUPS > 0
uniform sampler2D uOffsets;  // [keyframe][vertex][group]: columns 4 * group .. 4 * group + 3
uniform int uOffsetWidth;
uniform int uKeyA;
uniform int uKeyB;
uniform float uBlend;
uniform ivec4 uDiffuseColumn;   // per light: the column of its diffuse offset, -1 unedited
uniform ivec4 uSpecularColumn;  // per light: the column of its specular offset, -1 unedited
float column(vec4 o0, vec4 o1, int c) {
  return c < 0 ? 0.0 : c < 4 ? o0[c] : o1[c - 4];
}
#if EXTRA_KEYS > 0
// Light keys and expression deltas (OffsetStore's layers): key uExtraKey[e]
// of the offset texture times weights per column (uExtraW0: columns 0-3,
// uExtraW1: 4-7), zero weights skipped as the engine skips them.
uniform int uExtraKey[EXTRA_KEYS];
uniform vec4 uExtraW0[EXTRA_KEYS];
uniform vec4 uExtraW1[EXTRA_KEYS];
#endif
#endif

// common.glsl transformNormal: the cofactor matrix, sign of det restored.
vec3 transformNormal(mat3 m, vec3 n) {
  mat3 cof = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
  float det = dot(m[0], cof[0]);
  return (det < 0.0 ? -1.0 : 1.0) * (cof * n);
}

// lighting.glsl toLight.
vec3 toLight(int l, vec3 p, out float cone) {
  cone = 1.0;
  int type = int(uLightPosition[l].w);
  if (type == 0) return -uLightDirection[l].xyz;
  vec3 d = uLightPosition[l].xyz - p;
  float len = length(d);
  vec3 dir = len > 0.0 ? d / len : vec3(0.0, 0.0, 1.0);
  if (type == 2) {
    float c = dot(-dir, uLightDirection[l].xyz);
    cone = smoothstep(uLightCone[l].x, max(uLightCone[l].y, uLightCone[l].x + 1e-6), c);
  }
  return dir;
}

void main() {
  int v = gl_VertexID;
  vec3 p = position;
  vec3 nrm = normal;
#if MORPH_TARGETS > 0
  for (int t = 0; t < MORPH_TARGETS; ++t) {
    float w = uMorphWeights[t / 4][t % 4];
    if (w == 0.0) continue;
    p += w * fetch(uMorphs, uMorphWidth, (t * uVertexCount + v) * 2).xyz;
#ifdef MORPH_NORMALS
    nrm += w * fetch(uMorphs, uMorphWidth, (t * uVertexCount + v) * 2 + 1).xyz;
#endif
  }
#endif
#ifdef SKINNED
  mat4 m = skinWeight.x * joint(skinIndex.x) + skinWeight.y * joint(skinIndex.y) +
           skinWeight.z * joint(skinIndex.z) + skinWeight.w * joint(skinIndex.w);
#else
  mat4 m = uModel;
#endif
  vec3 wp = (m * vec4(p, 1.0)).xyz;
  vec3 wn = transformNormal(mat3(m), nrm);
  float len = length(wn);
  wn = len > 0.0 ? wn / len : vec3(0.0, 0.0, 1.0);
#if defined(SKINNED) || MORPH_TARGETS > 0
  gl_Position = uViewProj * vec4(wp, 1.0);
#else
  gl_Position = uViewProjModel * vec4(position, 1.0);
#endif

  vec3 toEye = uEye - wp;
  float eyeLen = length(toEye);
  vec3 view = eyeLen > 0.0 ? toEye / eyeLen : wn;
#if OFFSET_GROUPS > 0
  vec4 o0 = vec4(0.0);
  vec4 o1 = vec4(0.0);
#ifdef TIME_KEYS
  int a = (uKeyA * uVertexCount + v) * OFFSET_GROUPS;
  int b = (uKeyB * uVertexCount + v) * OFFSET_GROUPS;
  o0 = mix(fetch(uOffsets, uOffsetWidth, a), fetch(uOffsets, uOffsetWidth, b), uBlend);
#if OFFSET_GROUPS > 1
  o1 = mix(fetch(uOffsets, uOffsetWidth, a + 1), fetch(uOffsets, uOffsetWidth, b + 1), uBlend);
#endif
#endif
#if EXTRA_KEYS > 0
  for (int e = 0; e < EXTRA_KEYS; ++e) {
    if (uExtraW0[e] == vec4(0.0) && uExtraW1[e] == vec4(0.0)) continue;
    int k = (uExtraKey[e] * uVertexCount + v) * OFFSET_GROUPS;
    o0 += uExtraW0[e] * fetch(uOffsets, uOffsetWidth, k);
#if OFFSET_GROUPS > 1
    o1 += uExtraW1[e] * fetch(uOffsets, uOffsetWidth, k + 1);
#endif
  }
#endif
#endif
  vColor = locshadeBaseColor;
  vDiffuse = vec4(-1.0);
  vSpecular = vec4(-1.0);
  for (int l = 0; l < LIGHTS; ++l) {
    float cone;
    vec3 L = toLight(l, wp, cone);
    vec3 h = L + view;
    float hLen = length(h);
    h = hLen > 0.0 ? h / hLen : wn;
    vec2 o = vec2(0.0);
#if OFFSET_GROUPS > 0
    o = vec2(column(o0, o1, uDiffuseColumn[l]), column(o0, o1, uSpecularColumn[l]));
#endif
    vDiffuse[l] = cone * dot(L, wn) + o.x;
    vSpecular[l] = cone * dot(h, wn) + o.y;
  }
}
`;

const FRAGMENT = /* glsl */ `
precision highp float;
precision highp int;

uniform vec4 uLightColor[LIGHTS];
uniform vec4 uShading;    // x: threshold d0, y: specular threshold, z: shininess, w: shade level
uniform vec3 uHighlight;  // highlight colour
uniform int uView;        // 0 toon, 4 classes

in vec4 vColor;
in vec4 vDiffuse;
in vec4 vSpecular;
out vec4 fragColor;

vec3 shade(vec4 diffuse, vec4 specular) {
  vec3 light = vec3(0.0);
  vec3 highlight = vec3(0.0);
  for (int l = 0; l < LIGHTS; ++l) {
    vec3 c = uLightColor[l].rgb;
#ifdef CONTINUOUS
    float lit = clamp(diffuse[l], 0.0, 1.0);
    light += lit * c;
    highlight += lit * pow(clamp(specular[l], 0.0, 1.0), uShading.z) * c;
#else
    float lit = diffuse[l] >= uShading.x ? 1.0 : 0.0;
    light += lit * c;
    highlight += (lit * (specular[l] >= uShading.y ? 1.0 : 0.0)) * c;
#endif
  }
  float ambient = uShading.w;
  return vColor.rgb * (ambient + (1.0 - ambient) * light) + highlight * uHighlight;
}

// toon.frag classes(): lights 0-2 in R, G, B: 0 shade, 128/255 lit, 1 highlight.
vec3 classes(vec4 diffuse, vec4 specular) {
  vec3 level = vec3(0.0);
  for (int l = 0; l < min(LIGHTS, 3); ++l) {
    bool lit = diffuse[l] >= uShading.x;
    bool highlight = lit && specular[l] >= uShading.y;
    level[l] = highlight ? 1.0 : lit ? 128.0 / 255.0 : 0.0;
  }
  return level;
}

void main() {
  if (uView == 4) {
    fragColor = vec4(classes(vDiffuse, vSpecular), 1.0);
    return;
  }
  vec3 color = clamp(shade(vDiffuse, vSpecular), 0.0, 1.0);
  color = mix(color * 12.92, 1.055 * pow(color, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, color));
  fragColor = vec4(color, 1.0);
}
`;

// A material for one primitive. `variant`: {lights, skinned, morphTargets,
// morphNormals, offsetGroups, continuous, doubleSided}.
export function createToonMaterial(variant) {
  const defines = {
    LIGHTS: variant.lights,
    MORPH_TARGETS: variant.morphTargets,
    OFFSET_GROUPS: variant.offsetGroups,
    EXTRA_KEYS: variant.extraKeys ?? 0,
  };
  if (variant.timeKeys ?? true) defines.TIME_KEYS = '';
  if (variant.skinned) defines.SKINNED = '';
  if (variant.morphNormals) defines.MORPH_NORMALS = '';
  if (variant.continuous) defines.CONTINUOUS = '';
  const vec4s = (n) => Array.from({ length: n }, () => new THREE.Vector4());
  const uniforms = {
    uViewProj: { value: new THREE.Matrix4() },
    uViewProjModel: { value: new THREE.Matrix4() },
    uModel: { value: new THREE.Matrix4() },
    uEye: { value: new THREE.Vector3() },
    uLightPosition: { value: vec4s(variant.lights) },
    uLightDirection: { value: vec4s(variant.lights) },
    uLightCone: { value: vec4s(variant.lights) },
    uLightColor: { value: vec4s(variant.lights) },
    uVertexCount: { value: 0 },
    uShading: { value: new THREE.Vector4() },
    uHighlight: { value: new THREE.Vector3() },
    uView: { value: VIEW_TOON },
    uJoints: { value: null },
    uMorphs: { value: null },
    uMorphWidth: { value: 1 },
    uMorphWeights: { value: vec4s(Math.max(1, Math.ceil(variant.morphTargets / 4))) },
    uOffsets: { value: null },
    uOffsetWidth: { value: 1 },
    uKeyA: { value: 0 },
    uKeyB: { value: 0 },
    uBlend: { value: 0 },
    uExtraKey: { value: new Array(Math.max(1, variant.extraKeys ?? 0)).fill(0) },
    uExtraW0: { value: vec4s(Math.max(1, variant.extraKeys ?? 0)) },
    uExtraW1: { value: vec4s(Math.max(1, variant.extraKeys ?? 0)) },
    uDiffuseColumn: { value: [-1, -1, -1, -1] },
    uSpecularColumn: { value: [-1, -1, -1, -1] },
  };
  return new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader: VERTEX,
    fragmentShader: FRAGMENT,
    defines,
    uniforms,
    // As the engine: back faces culled unless the glTF material is double-sided
    // (LocshadeShot.updateDraw turns the side over under a mirroring node).
    side: variant.doubleSided ? THREE.DoubleSide : THREE.FrontSide,
    depthFunc: THREE.LessDepth, // the engine's VK_COMPARE_OP_LESS
    blending: THREE.NoBlending,
    transparent: false,
  });
}
