// Per-vertex base colours as the engine computes them (engine/scene/
// load_mesh.cpp loadBaseColors, load_image.cpp sampleTexture): the
// material's baseColorFactor times its base colour texture, sRGB decoded to
// linear, sampled bilinearly between texel centres (or nearest when the
// sampler's magFilter is NEAREST) at the vertex's texture coordinates, wrap
// modes honoured, no mipmaps. The engine shades with these per vertex and
// interpolates them across the triangle; so does the player.

const NEAREST = 9728;
const CLAMP_TO_EDGE = 33071;
const MIRRORED_REPEAT = 33648;

const SRGB_TO_LINEAR = (() => {
  const table = new Float32Array(256);
  for (let i = 0; i < 256; ++i) {
    const c = i / 255;
    table[i] = c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
  }
  return table;
})();

// Decodes an encoded image (PNG, JPEG, WebP) to RGBA8 without premultiplying
// alpha or converting colour spaces: through a WebGL 2 texture, the only
// browser path that keeps every byte of a non-opaque image.
export async function decodeImage(bytes, mimeType) {
  const bitmap = await createImageBitmap(new Blob([bytes], { type: mimeType }), {
    premultiplyAlpha: 'none',
    colorSpaceConversion: 'none',
  });
  const { width, height } = bitmap;
  const canvas = new OffscreenCanvas(1, 1);
  const gl = canvas.getContext('webgl2');
  if (!gl) throw new Error('decoding a texture needs WebGL 2');
  try {
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
    const framebuffer = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
    const rgba = new Uint8Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    return { width, height, rgba };
  } finally {
    bitmap.close();
    gl.getExtension('WEBGL_lose_context')?.loseContext();
  }
}

function wrapCoordinate(t, mode) {
  if (mode === CLAMP_TO_EDGE) return Math.min(Math.max(t, 0), 1);
  if (mode === MIRRORED_REPEAT) {
    const period = t - 2 * Math.floor(t / 2);
    return period > 1 ? 2 - period : period;
  }
  return t - Math.floor(t);
}

function wrapIndex(i, n, mode) {
  if (i >= 0 && i < n) return i;
  if (mode === 10497) return i < 0 ? n - 1 : 0; // REPEAT
  return i < 0 ? 0 : n - 1;
}

function texel(image, x, y, out) {
  const at = (y * image.width + x) * 4;
  out[0] = SRGB_TO_LINEAR[image.rgba[at]];
  out[1] = SRGB_TO_LINEAR[image.rgba[at + 1]];
  out[2] = SRGB_TO_LINEAR[image.rgba[at + 2]];
  out[3] = Math.fround(image.rgba[at + 3] / 255);
  return out;
}

// glm::mix in float: a + t (b - a) rounded as the engine's float maths.
function mix(a, b, t) {
  return Math.fround(Math.fround(a * Math.fround(1 - t)) + Math.fround(b * t));
}

// One sample of `texture` ({image, nearest, wrapS, wrapT}) at (u, v) (float).
export function sampleTexture(texture, u, v, out) {
  const { image } = texture;
  const x = wrapCoordinate(u, texture.wrapS) * image.width;
  const y = wrapCoordinate(v, texture.wrapT) * image.height;
  if (texture.nearest) {
    return texel(image, Math.min(Math.trunc(x), image.width - 1), Math.min(Math.trunc(y), image.height - 1), out);
  }
  const fx = x - 0.5;
  const fy = y - 0.5;
  const x0 = Math.floor(fx);
  const y0 = Math.floor(fy);
  const tx = Math.fround(fx - x0);
  const ty = Math.fround(fy - y0);
  const xa = wrapIndex(x0, image.width, texture.wrapS);
  const xb = wrapIndex(x0 + 1, image.width, texture.wrapS);
  const ya = wrapIndex(y0, image.height, texture.wrapT);
  const yb = wrapIndex(y0 + 1, image.height, texture.wrapT);
  const p = texel(image, xa, ya, [0, 0, 0, 0]);
  const q = texel(image, xb, ya, [0, 0, 0, 0]);
  const r = texel(image, xa, yb, [0, 0, 0, 0]);
  const s = texel(image, xb, yb, [0, 0, 0, 0]);
  for (let c = 0; c < 4; ++c) out[c] = mix(mix(p[c], q[c], tx), mix(r[c], s[c], tx), ty);
  return out;
}

// The base colour texture of glTF material `materialDef` (JSON), or null:
// {image (decoded), texCoord, nearest, wrapS, wrapT}. `images` maps an
// image index to its decoded pixels (a promise).
export async function baseColorTexture(json, materialDef, images) {
  const info = materialDef?.pbrMetallicRoughness?.baseColorTexture;
  if (!info) return null;
  const textureDef = json.textures?.[info.index];
  if (textureDef?.source === undefined) return null; // as the engine: absent
  const sampler = textureDef.sampler !== undefined ? json.samplers?.[textureDef.sampler] ?? {} : {};
  return {
    image: await images(textureDef.source),
    texCoord: info.texCoord ?? 0,
    nearest: sampler.magFilter === NEAREST,
    wrapS: sampler.wrapS ?? 10497,
    wrapT: sampler.wrapT ?? 10497,
  };
}

// RGBA linear base colour per vertex (Float32Array, 4 per vertex) of a
// primitive with `vertexCount` vertices; `uv` is its texture-coordinate
// attribute for the texture's set (three.js BufferAttribute) or null.
export function vertexBaseColors(vertexCount, factor, texture, uv) {
  const out = new Float32Array(vertexCount * 4);
  const f = factor ?? [1, 1, 1, 1];
  const sample = [0, 0, 0, 0];
  for (let i = 0; i < vertexCount; ++i) {
    if (texture && uv) {
      sampleTexture(texture, Math.fround(uv.getX(i)), Math.fround(uv.getY(i)), sample);
      for (let c = 0; c < 4; ++c) out[i * 4 + c] = Math.fround(f[c]) * sample[c];
    } else {
      for (let c = 0; c < 4; ++c) out[i * 4 + c] = f[c];
    }
  }
  return out;
}
