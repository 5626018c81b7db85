// The reference face-map shader (docs/face-map.md): a three.js material
// that shades a face lit or in shade from a face threshold map the way
// lilToon's Shadow SDF and Genshin-style face shaders read one, in the
// convention `locshade-replay --bake face-map` writes:
//
//   L_h = the unit direction towards the key light, projected on the head's
//         horizontal plane (forward, right) and normalised
//   lit  = value(uv') >= (1 - dot(forward, L_h)) / 2
//   uv'  = uv for light from the head's right (dot(right, L_h) >= 0); for
//          light from its left the left map at uv, or, when the map is
//          mirrored, the map at (1 - u, v)
//
// value is the map bilinearly filtered between texel centres, clamped at
// the edges, without mipmaps (as the bake's dilation assumes). Nothing here
// depends on locshade: a page passes the map (values in [0, 1], row 0 at
// v = 0) and the head's frame, and sets the light each frame. The browser
// test (tests/web/facemap-test.mjs) compares it with the engine's frames.
import * as THREE from 'three';

const vertexShader = /* glsl */ `
#include <common>
#include <skinning_pars_vertex>
out vec2 vUv;
void main() {
  vUv = uv;
  #include <skinbase_vertex>
  #include <begin_vertex>
  #include <skinning_vertex>
  #include <project_vertex>
}`;

const fragmentShader = /* glsl */ `
precision highp float;
precision highp sampler2D;
uniform sampler2D uRightMap;
uniform sampler2D uLeftMap;
uniform bool uMirrored;
uniform vec3 uForward;
uniform vec3 uRight;
uniform vec3 uUp;
uniform vec3 uTowardsLight;
uniform vec4 uLit;
uniform vec4 uShade;
in vec2 vUv;
out vec4 outColor;

// Bilinear between texel centres, clamped at the edges.
float sampleMap(sampler2D map, vec2 uv) {
  ivec2 size = textureSize(map, 0);
  vec2 p = uv * vec2(size) - 0.5;
  vec2 f = fract(p);
  ivec2 i = ivec2(floor(p));
  ivec2 hi = size - 1;
  float a = texelFetch(map, clamp(i, ivec2(0), hi), 0).r;
  float b = texelFetch(map, clamp(i + ivec2(1, 0), ivec2(0), hi), 0).r;
  float c = texelFetch(map, clamp(i + ivec2(0, 1), ivec2(0), hi), 0).r;
  float d = texelFetch(map, clamp(i + ivec2(1, 1), ivec2(0), hi), 0).r;
  return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

void main() {
  vec3 l = uTowardsLight - dot(uTowardsLight, uUp) * uUp;
  l = length(l) > 0.0 ? normalize(l) : uForward;
  float threshold = (1.0 - dot(uForward, l)) * 0.5;
  float value = dot(uRight, l) >= 0.0 ? sampleMap(uRightMap, vUv)
              : uMirrored ? sampleMap(uRightMap, vec2(1.0 - vUv.x, vUv.y))
                          : sampleMap(uLeftMap, vUv);
  outColor = value >= threshold ? uLit : uShade;
}`;

function mapTexture(map) {
  const texture = new THREE.DataTexture(map.values, map.width, map.height, THREE.RedFormat, THREE.FloatType);
  texture.minFilter = texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.flipY = false;
  texture.needsUpdate = true;
  return texture;
}

// A material for the face. right, left: {width, height, values} (left null
// when mirrored); head: {forward, right, up} (the map's face-map.json or
// extras.locshade.face_map); lit, shade: the colours drawn (RGBA in [0, 1]).
export function createFaceMapMaterial({ right, left = null, mirrored, head, lit = [1, 1, 1, 1], shade = [0, 0, 0, 1] }) {
  if (!mirrored && !left) throw new Error('createFaceMapMaterial: a two-sided map needs its left map');
  const rightTexture = mapTexture(right);
  const leftTexture = mirrored ? rightTexture : mapTexture(left);
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader,
    fragmentShader,
    uniforms: {
      uRightMap: { value: rightTexture },
      uLeftMap: { value: leftTexture },
      uMirrored: { value: mirrored },
      uForward: { value: new THREE.Vector3(...head.forward) },
      uRight: { value: new THREE.Vector3(...head.right) },
      uUp: { value: new THREE.Vector3(...head.up) },
      uTowardsLight: { value: new THREE.Vector3(0, 0, 1) },
      uLit: { value: new THREE.Vector4(...lit) },
      uShade: { value: new THREE.Vector4(...shade) },
    },
  });
}

// The key light's direction for the next frames: `towards` points from the
// face towards the light (a glTF light's direction of travel, negated).
export function setFaceMapLight(material, towards) {
  material.uniforms.uTowardsLight.value.set(...towards);
}

export function disposeFaceMapMaterial(material) {
  const { uRightMap, uLeftMap } = material.uniforms;
  uRightMap.value.dispose();
  if (uLeftMap.value !== uRightMap.value) uLeftMap.value.dispose();
  material.dispose();
}
