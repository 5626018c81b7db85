// Greyscale PNGs (8 or 16 bits, not interlaced) decoded in the browser with
// the platform's DecompressionStream, for maps whose 16 bits matter: an
// <img> or ImageBitmap gives WebGL 8 bits per channel. Used by the
// reference face-map shader (face-map-shader.js). Plain data out: values
// in [0, 1], row 0 first (the glTF image's top row, v = 0).

function paeth(a, b, c) {
  const p = a + b - c;
  const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

async function inflate(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// {width, height, bits, values: Float32Array} from the PNG's bytes; throws
// an Error naming `name` for anything else than a greyscale PNG.
export async function decodeGreyPng(bytes, name) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const signature = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
  if (bytes.length < 8 || signature.some((b, i) => bytes[i] !== b)) throw new Error(`${name}: not a PNG`);
  let width = 0, height = 0, bits = 0;
  const parts = [];
  for (let at = 8; at + 8 <= bytes.length;) {
    const length = view.getUint32(at);
    const type = String.fromCharCode(...bytes.subarray(at + 4, at + 8));
    const body = bytes.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = view.getUint32(at + 8);
      height = view.getUint32(at + 12);
      bits = body[8];
      if (body[9] !== 0 || (bits !== 8 && bits !== 16) || body[12] !== 0) throw new Error(`${name}: expected an 8- or 16-bit greyscale PNG, not interlaced (colour type ${body[9]}, ${bits} bits)`);
    } else if (type === 'IDAT') {
      parts.push(body);
    } else if (type === 'IEND') {
      break;
    }
    at += 12 + length;
  }
  const data = await inflate(new Uint8Array(await new Blob(parts).arrayBuffer()));
  const bpp = bits / 8;
  const stride = width * bpp;
  if (data.length < height * (stride + 1)) throw new Error(`${name}: the image data ends early`);
  const rows = new Uint8Array(height * stride);
  for (let y = 0; y < height; ++y) {
    const filter = data[y * (stride + 1)];
    const src = data.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = rows.subarray(y * stride, (y + 1) * stride);
    const up = y > 0 ? rows.subarray((y - 1) * stride, y * stride) : new Uint8Array(stride);
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? out[x - bpp] : 0, b = up[x], c = x >= bpp ? up[x - bpp] : 0;
      const p = [0, a, b, (a + b) >> 1, paeth(a, b, c)][filter];
      if (p === undefined) throw new Error(`${name}: row ${y} has filter type ${filter}`);
      out[x] = (src[x] + p) & 0xff;
    }
  }
  const values = new Float32Array(width * height);
  const top = bits === 16 ? 65535 : 255;
  for (let t = 0; t < values.length; ++t) values[t] = (bits === 16 ? (rows[2 * t] << 8) | rows[2 * t + 1] : rows[t]) / top;
  return { width, height, bits, values };
}
