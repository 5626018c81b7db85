// Float data textures read by gl_VertexID (toon-shader.js): RGBA32F, texel i
// at (i % width, floor(i / width)), nearest, no mipmaps.
import * as THREE from 'three';

// Rows of this many texels: within WebGL 2's guaranteed MAX_TEXTURE_SIZE
// (2048), so the texture works on any WebGL 2 device; 2048 rows of 2048
// texels hold 4M texels (e.g. 20 keyframes x 200k vertices, one group).
export const DATA_WIDTH = 2048;

// A texture of `texels` RGBA float texels from `data` (4 floats a texel,
// zero-padded to whole rows). `what` names the data for the error when it
// does not fit `maxSize` rows.
export function floatTexture(data, texels, maxSize, what) {
  const width = Math.min(DATA_WIDTH, Math.max(1, texels));
  const height = Math.max(1, Math.ceil(texels / width));
  if (height > maxSize) {
    throw new Error(`${what}: ${texels} texels need ${height} rows of ${width}, beyond this device's MAX_TEXTURE_SIZE ${maxSize}`);
  }
  const padded = new Float32Array(width * height * 4);
  padded.set(data.subarray(0, Math.min(data.length, padded.length)));
  const texture = new THREE.DataTexture(padded, width, height, THREE.RGBAFormat, THREE.FloatType);
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.flipY = false;
  texture.needsUpdate = true;
  return { texture, width };
}
