// How far the web player's frames are from locshade-replay's: pure
// functions over RGBA8 images (top row first), for browser-test.mjs.

// A pixel is covered when something was drawn there: the engine and the
// player both clear to transparent black and draw opaque.
const covered = (rgba, i) => rgba[i * 4 + 3] !== 0;

// Agreement of the lit / shade / highlight classes (--view classes): the
// share of pixels covered in either image whose classes are equal in both
// (a pixel covered in only one counts against it).
export function classAgreement(player, engine) {
  let union = 0;
  let same = 0;
  for (let i = 0; i < player.length / 4; ++i) {
    const p = covered(player, i), e = covered(engine, i);
    if (!p && !e) continue;
    ++union;
    if (p && e && player[i * 4] === engine[i * 4] && player[i * 4 + 1] === engine[i * 4 + 1] && player[i * 4 + 2] === engine[i * 4 + 2]) ++same;
  }
  return { union, agree: union ? same / union : 1 };
}

// Per-pixel difference of the toon images: the largest channel difference
// (RGBA, 0..255) of each pixel covered in either image, as a histogram.
export function differenceHistogram(player, engine) {
  const histogram = new Uint32Array(256);
  for (let i = 0; i < player.length / 4; ++i) {
    if (!covered(player, i) && !covered(engine, i)) continue;
    let d = 0;
    for (let c = 0; c < 4; ++c) d = Math.max(d, Math.abs(player[i * 4 + c] - engine[i * 4 + c]));
    ++histogram[d];
  }
  return histogram;
}

// Share of the histogram's pixels within `tolerance`.
export function withinTolerance(histogram, tolerance) {
  let total = 0, within = 0;
  histogram.forEach((n, d) => {
    total += n;
    if (d <= tolerance) within += n;
  });
  return total ? within / total : 1;
}

// The smallest difference that `share` of the histogram's pixels are within.
export function percentile(histogram, share) {
  const total = histogram.reduce((a, b) => a + b, 0);
  let seen = 0;
  for (let d = 0; d < 256; ++d) {
    seen += histogram[d];
    if (seen >= share * total) return d;
  }
  return 255;
}

// The box around everything covered in either image, with `pad` pixels.
function coveredBox(a, b, width, height, pad) {
  let x0 = width, y0 = height, x1 = -1, y1 = -1;
  for (let y = 0; y < height; ++y) {
    for (let x = 0; x < width; ++x) {
      const i = y * width + x;
      if (covered(a, i) || covered(b, i)) {
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
    }
  }
  if (x1 < 0) return { x: 0, y: 0, w: width, h: height };
  x0 = Math.max(0, x0 - pad); y0 = Math.max(0, y0 - pad);
  x1 = Math.min(width - 1, x1 + pad); y1 = Math.min(height - 1, y1 + pad);
  return { x: x0, y: y0, w: x1 - x0 + 1, h: y1 - y0 + 1 };
}

// Player | engine | difference (black where equal, grey levels of 64 per
// unit up to `tolerance`, red beyond), cropped to what is covered and scaled
// by 1/`scale` (box filter), over grey.
export function sideBySide(player, engine, width, height, tolerance, scale = 2) {
  const difference = new Uint8Array(player.length);
  for (let i = 0; i < player.length / 4; ++i) {
    let d = 0;
    for (let k = 0; k < 4; ++k) d = Math.max(d, Math.abs(player[i * 4 + k] - engine[i * 4 + k]));
    const rgb = d > tolerance ? [255, 40, 40] : [Math.min(255, 64 * d), Math.min(255, 64 * d), Math.min(255, 64 * d)];
    difference.set([...rgb, Math.max(player[i * 4 + 3], engine[i * 4 + 3]) > 0 ? 255 : 0], i * 4);
  }
  return panels([player, engine, difference], width, height, scale);
}

// Images (RGBA8, width x height) side by side, cropped to what the first two
// cover and scaled by 1/`scale` (box filter), over grey.
export function panels(images, width, height, scale = 2) {
  const box = coveredBox(images[0], images[1], width, height, 16);
  const w = Math.floor(box.w / scale), h = Math.floor(box.h / scale);
  const gap = 4;
  const stride = images.length * w + (images.length - 1) * gap;
  const out = new Uint8Array(stride * h * 4);
  const grey = 96;
  out.fill(40);
  images.forEach((image, p) => {
    for (let y = 0; y < h; ++y) {
      for (let x = 0; x < w; ++x) {
        const sum = [0, 0, 0];
        for (let sy = 0; sy < scale; ++sy) {
          for (let sx = 0; sx < scale; ++sx) {
            const i = (box.y + y * scale + sy) * width + box.x + x * scale + sx;
            const alpha = image[i * 4 + 3] / 255;
            for (let c = 0; c < 3; ++c) sum[c] += alpha * image[i * 4 + c] + (1 - alpha) * grey;
          }
        }
        const at = (y * stride + p * (w + gap) + x) * 4;
        for (let c = 0; c < 3; ++c) out[at + c] = Math.round(sum[c] / (scale * scale));
        out[at + 3] = 255;
      }
    }
  });
  return { width: stride, height: h, rgba: out };
}
