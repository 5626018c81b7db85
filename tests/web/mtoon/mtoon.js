// The MToon bake as three-vrm shows it (tests/web/mtoon-test.mjs): a baked
// .glb loaded by three.js's GLTFLoader with three-vrm's
// MToonMaterialLoaderPlugin, posed at a frame with the export's camera and
// light 0 (extras.locshade), rendered off-screen and read back as RGBA8,
// top row first.
//   window.mtoon.load(url, {linearShift}) -> info
//   window.mtoon.capture(frame, width, height, mode) -> base64 RGBA
// mode 'colour': the materials as baked; 'classes': every MToon material
// drawn white where lit and black in shade (litFactor 1, shade colour 0, no
// textures, rim or emission) into a render target (three.js's linear working
// space), so a pixel's red channel is MToon's shading value and >= 128 means
// lit.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MToonMaterialLoaderPlugin } from '@pixiv/three-vrm';
import { frameView, readMetadata } from '/web/common/metadata.js';
import { lookAt, perspective } from '/web/common/view.js';
import { toBase64, topRowFirst } from '/web/common/capture.js';

const renderer = new THREE.WebGLRenderer({ canvas: document.getElementById('view'), antialias: false, alpha: true });
let loaded = null;

// three-vrm 3.5.5 reads shadingShiftTexture as sRGB; the specification
// stores it linear. linearShift: read it as the specification says.
async function load(url, { linearShift = false } = {}) {
  const loader = new GLTFLoader();
  loader.register((parser) => new MToonMaterialLoaderPlugin(parser));
  const gltf = await loader.loadAsync(url);
  const meta = readMetadata(gltf.parser.json, gltf.scene.userData, url);
  const materials = new Set();
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    o.frustumCulled = false;
    for (const m of [o.material].flat()) materials.add(m);
  });
  const mtoon = [...materials].filter((m) => m.isMToonMaterial);
  for (const m of mtoon) {
    if (linearShift && m.shadingShiftTexture) {
      m.shadingShiftTexture.colorSpace = THREE.NoColorSpace;
      m.shadingShiftTexture.needsUpdate = true;
    }
  }
  const scene = new THREE.Scene();
  scene.add(gltf.scene);
  const clip = meta.animation === null ? null : gltf.animations[meta.animation];
  const mixer = clip ? new THREE.AnimationMixer(gltf.scene) : null;
  if (mixer) mixer.clipAction(clip).play();
  loaded = { gltf, meta, scene, mixer, mtoon, original: mtoon.map((m) => snapshot(m)) };
  return {
    materials: materials.size,
    mtoonMaterials: mtoon.length,
    shiftTextures: mtoon.filter((m) => m.shadingShiftTexture).length,
    shiftColorSpace: mtoon.map((m) => m.shadingShiftTexture?.colorSpace ?? null),
    revision: THREE.REVISION,
  };
}

const CLASS_FIELDS = ['litFactor', 'shadeColorFactor', 'map', 'shadeMultiplyTexture', 'emissive', 'emissiveMap', 'parametricRimColorFactor', 'matcapFactor', 'matcapTexture', 'rimMultiplyTexture'];

function snapshot(m) {
  const s = {};
  for (const f of CLASS_FIELDS) s[f] = m[f]?.isColor ? m[f].clone() : m[f];
  return s;
}

function setMode(mode) {
  loaded.mtoon.forEach((m, i) => {
    const o = loaded.original[i];
    for (const f of CLASS_FIELDS) {
      if (mode === 'classes') {
        if (m[f]?.isColor) m[f].set(f === 'litFactor' ? 0xffffff : 0x000000);
        else if (f in o && !o[f]?.isColor) m[f] = null;
      } else if (m[f]?.isColor) m[f].copy(o[f]);
      else m[f] = o[f];
    }
    m.needsUpdate = true;
  });
}

// The camera of the metadata's key at `frame`: view and projection as the
// engine builds them (web/common/view.js).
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

// Light 0 of the frame (the one the bake carries), of intensity pi: MToon's
// direct term is lightColor * mix(shade, lit, shading) / pi.
function lightAt(view, mode) {
  const l = view.lights[0];
  // White for the classes, so that lit reads 1 whatever the light's colour.
  const color = mode === 'classes' ? new THREE.Color(1, 1, 1) : new THREE.Color().setRGB(...l.color, THREE.LinearSRGBColorSpace);
  let light;
  if (l.type === 'directional') {
    light = new THREE.DirectionalLight(color, Math.PI);
    light.position.set(-l.direction[0], -l.direction[1], -l.direction[2]);
    light.target.position.set(0, 0, 0);
  } else if (l.type === 'spot') {
    light = new THREE.SpotLight(color, Math.PI, 0, Math.acos(l.cosOuter), 1 - Math.acos(l.cosInner) / Math.acos(l.cosOuter), 0);
    light.position.set(...l.position);
    light.target.position.set(l.position[0] + l.direction[0], l.position[1] + l.direction[1], l.position[2] + l.direction[2]);
  } else {
    light = new THREE.PointLight(color, Math.PI, 0, 0);
    light.position.set(...l.position);
  }
  return light;
}

function capture(frame, width, height, mode) {
  const { scene, mixer, meta } = loaded;
  if (mixer) mixer.setTime(frame / meta.fps);
  scene.updateMatrixWorld(true);
  const view = frameView(meta, frame);
  const light = lightAt(view, mode);
  scene.add(light);
  if (light.target) {
    scene.add(light.target);
    light.target.updateMatrixWorld(true);
  }
  setMode(mode);
  // Classes go to a render target, which three.js writes in its linear
  // working space (the shading value as it is); colour goes to the canvas,
  // which gets the sRGB output encoding, as a viewer shows it.
  const target = mode === 'classes' ? new THREE.WebGLRenderTarget(width, height, { type: THREE.UnsignedByteType, format: THREE.RGBAFormat, depthBuffer: true, samples: 0, generateMipmaps: false }) : null;
  if (!target) {
    renderer.setPixelRatio(1);
    renderer.setSize(width, height, false);
  }
  try {
    renderer.setRenderTarget(target);
    renderer.setClearColor(0x000000, 0);
    renderer.clear(true, true, true);
    renderer.render(scene, cameraAt(view, width / height));
    const rows = new Uint8Array(width * height * 4);
    if (target) {
      renderer.readRenderTargetPixels(target, 0, 0, width, height, rows);
    } else {
      const gl = renderer.getContext();
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, rows);
    }
    return toBase64(topRowFirst(rows, width, height));
  } finally {
    renderer.setRenderTarget(null);
    target?.dispose();
    scene.remove(light);
    if (light.target) scene.remove(light.target);
  }
}

window.mtoon = { load, capture };
window.mtoonReady = true;
