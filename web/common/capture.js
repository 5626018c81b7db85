// Off-screen frames at an exact size, read back as the engine writes them:
// RGBA8, top row first. Used by the browser tests (tests/web/).
import * as THREE from 'three';

// Renders `shot` at `frame` in `view` at width x height and returns its
// pixels (Uint8Array, width * height * 4, top row first). The depth buffer is
// 32-bit float, as the engine's.
export function capturePixels(renderer, shot, frame, view, width, height) {
  const target = new THREE.WebGLRenderTarget(width, height, {
    type: THREE.UnsignedByteType,
    format: THREE.RGBAFormat,
    depthBuffer: true,
    depthTexture: new THREE.DepthTexture(width, height, THREE.FloatType),
    samples: 0,
    generateMipmaps: false,
  });
  try {
    shot.setFrame(frame, width / height);
    shot.render(renderer, view, target);
    const rows = new Uint8Array(width * height * 4);
    renderer.readRenderTargetPixels(target, 0, 0, width, height, rows);
    return topRowFirst(rows, width, height);
  } finally {
    target.depthTexture.dispose();
    target.dispose();
  }
}

// RGBA8 rows as WebGL reads them (bottom to top) in the engine's order, top
// row first.
export function topRowFirst(rows, width, height) {
  const out = new Uint8Array(rows.length);
  const stride = width * 4;
  for (let y = 0; y < height; ++y) out.set(rows.subarray((height - 1 - y) * stride, (height - y) * stride), y * stride);
  return out;
}

// Bytes as base64, in chunks (String.fromCharCode takes a bounded argument list).
export function toBase64(bytes) {
  let text = '';
  for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(text);
}
