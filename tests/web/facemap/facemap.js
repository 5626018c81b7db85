// The face map as a face shader reads it (tests/web/facemap-test.mjs): an
// export baked with --bake face-map, loaded by three.js's GLTFLoader, its
// maps decoded from the .glb's images (16 bits, web/common/png-grey.js) and
// the face drawn with the reference face-map shader
// (web/common/face-map-shader.js) at a frame with the export's camera and
// light 0 (extras.locshade), rendered off-screen and read back as RGBA8, top
// row first: R 128 where lit, 0 in shade (the engine's --view classes for
// light 0), alpha 0 where nothing is drawn.
//   window.facemap.load(url) -> info
//   window.facemap.capture(frame, width, height, mode) -> base64 RGBA
// mode 'classes': the reference shader; 'mask': G 255 where the texel the
// shader reads (nearest) is one the bake flagged for that side (the mask's
// flips-more-than-once, turns-lit and overlapping-UV bits), so the test can
// tell the map's errors from what a map cannot hold.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { createFaceMapMaterial, setFaceMapLight } from '/web/common/face-map-shader.js';
import { decodeGreyPng } from '/web/common/png-grey.js';
import { frameView, readMetadata } from '/web/common/metadata.js';
import { lookAt, perspective } from '/web/common/view.js';
import { toBase64, topRowFirst } from '/web/common/capture.js';

const renderer = new THREE.WebGLRenderer({ canvas: document.getElementById('view'), antialias: false, alpha: true });
let loaded = null;

async function imageBytes(parser, index) {
  const image = parser.json.images[index];
  return new Uint8Array(await parser.getDependency('bufferView', image.bufferView));
}

async function load(url) {
  const gltf = await new GLTFLoader().loadAsync(url);
  const meta = readMetadata(gltf.parser.json, gltf.scene.userData, url);
  const face = gltf.parser.json.extras.locshade.face_map;
  if (!face) throw new Error(`${url}: no extras.locshade.face_map (bake with --bake face-map)`);
  const right = await decodeGreyPng(await imageBytes(gltf.parser, face.images.map), `${url}: face map`);
  const left = face.mirrored ? null : await decodeGreyPng(await imageBytes(gltf.parser, face.images.left), `${url}: left face map`);
  const material = createFaceMapMaterial({ right, left, mirrored: face.mirrored, head: face, lit: [128 / 255, 0, 0, 1], shade: [0, 0, 0, 1] });
  const mask = await decodeGreyPng(await imageBytes(gltf.parser, face.images.mask), `${url}: face map mask`);
  const maskMaterial = maskShader(mask, face);
  // Only the face's primitives are drawn (its covered pixels are compared).
  const faceMeshes = new Set(face.primitives.map((p) => `${p.mesh}/${p.primitive}`));
  let drawn = 0;
  const faces = [];
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    o.frustumCulled = false;
    const ref = gltf.parser.associations.get(o);
    if (ref && faceMeshes.has(`${ref.meshes}/${ref.primitives}`)) {
      o.material = material;
      faces.push(o);
      ++drawn;
    } else {
      o.visible = false;
    }
  });
  const scene = new THREE.Scene();
  scene.add(gltf.scene);
  const clip = meta.animation === null ? null : gltf.animations[meta.animation];
  const mixer = clip ? new THREE.AnimationMixer(gltf.scene) : null;
  if (mixer) mixer.clipAction(clip).play();
  loaded = { gltf, meta, scene, mixer, material, maskMaterial, faces };
  return { drawn, bits: right.bits, size: right.width, mirrored: face.mirrored, revision: THREE.REVISION };
}

// Test-only: where the texel the reference shader reads is flagged for the
// side the light is on (bits of the face map's mask_bits).
function maskShader(mask, face) {
  const bits = face.mask_bits;
  const texture = new THREE.DataTexture(mask.values, mask.width, mask.height, THREE.RedFormat, THREE.FloatType);
  texture.minFilter = texture.magFilter = THREE.NearestFilter;
  texture.needsUpdate = true;
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader: `
#include <common>
#include <skinning_pars_vertex>
out vec2 vUv;
void main() {
  vUv = uv;
  #include <skinbase_vertex>
  #include <begin_vertex>
  #include <skinning_vertex>
  #include <project_vertex>
}`,
    fragmentShader: `
precision highp float;
uniform sampler2D uMask;
uniform vec3 uRight;
uniform vec3 uUp;
uniform vec3 uTowardsLight;
uniform bool uMirrored;
uniform uint uRightBits;
uniform uint uLeftBits;
in vec2 vUv;
out vec4 outColor;
void main() {
  vec3 l = uTowardsLight - dot(uTowardsLight, uUp) * uUp;
  bool fromRight = dot(uRight, l) >= 0.0;
  vec2 uv = fromRight || !uMirrored ? vUv : vec2(1.0 - vUv.x, vUv.y);
  ivec2 size = textureSize(uMask, 0);
  ivec2 at = clamp(ivec2(floor(uv * vec2(size))), ivec2(0), size - 1);
  uint flags = uint(round(texelFetch(uMask, at, 0).r * 255.0));
  // the mirrored map reads the right sweep at the mirrored texel
  uint wanted = fromRight || uMirrored ? uRightBits : uLeftBits;
  outColor = vec4(0.0, (flags & wanted) != 0u ? 1.0 : 0.0, 0.0, 1.0);
}`,
    uniforms: {
      uMask: { value: texture },
      uRight: { value: new THREE.Vector3(...face.right) },
      uUp: { value: new THREE.Vector3(...face.up) },
      uTowardsLight: { value: new THREE.Vector3(0, 0, 1) },
      uMirrored: { value: face.mirrored },
      uRightBits: { value: bits.right_flips_more_than_once | bits.right_turns_lit | bits.overlapping_uvs },
      uLeftBits: { value: bits.left_flips_more_than_once | bits.left_turns_lit | bits.overlapping_uvs },
    },
  });
}

// The metadata's camera at `frame` as the engine builds it (web/common/view.js).
function cameraAt(view, aspect) {
  const c = view.camera;
  const camera = new THREE.PerspectiveCamera();
  camera.matrixAutoUpdate = false;
  camera.matrixWorldAutoUpdate = false;
  camera.matrixWorldInverse.fromArray(lookAt(c.eye, c.target, c.up));
  camera.matrixWorld.copy(camera.matrixWorldInverse).invert();
  camera.projectionMatrix.fromArray(perspective(c.yfov, aspect, c.znear, c.zfar));
  camera.projectionMatrixInverse.copy(camera.projectionMatrix).invert();
  return camera;
}

function capture(frame, width, height, mode = 'classes') {
  const { scene, mixer, meta, material, maskMaterial, faces } = loaded;
  if (mixer) mixer.setTime(frame / meta.fps);
  scene.updateMatrixWorld(true);
  const view = frameView(meta, frame);
  const d = view.lights[0].direction;
  setFaceMapLight(material, [-d[0], -d[1], -d[2]]);
  maskMaterial.uniforms.uTowardsLight.value.set(-d[0], -d[1], -d[2]);
  for (const o of faces) o.material = mode === 'mask' ? maskMaterial : material;
  const target = new THREE.WebGLRenderTarget(width, height, { type: THREE.UnsignedByteType, format: THREE.RGBAFormat, depthBuffer: true, samples: 0, generateMipmaps: false });
  try {
    renderer.setRenderTarget(target);
    renderer.setClearColor(0x000000, 0);
    renderer.clear(true, true, true);
    renderer.render(scene, cameraAt(view, width / height));
    const rows = new Uint8Array(width * height * 4);
    renderer.readRenderTargetPixels(target, 0, 0, width, height, rows);
    return toBase64(topRowFirst(rows, width, height));
  } finally {
    renderer.setRenderTarget(null);
    target.dispose();
  }
}

window.facemap = { load, capture };
window.facemapReady = true;
