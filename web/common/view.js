// View and projection matrices in double precision, column-major (as glm
// and WebGL store them), built as engine/render/view.cpp builds them except
// for WebGL's clip space (y up, depth -1..1): the image is the engine's read
// bottom row first.

// Small 3-vector helpers (arrays of three numbers), shared by the player and
// the painter's camera controls.
export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
export const length = (a) => Math.sqrt(dot(a, a));

// a / |a|; the zero vector stays zero.
export function normalize(v) {
  const len = length(v);
  return len > 0 ? [v[0] / len, v[1] / len, v[2] / len] : [0, 0, 0];
}

// The camera's axes as glm::lookAtRH builds them: s (right), u (up) and f
// (forward, toward the target), orthonormal.
export function viewBasis(eye, target, up) {
  const f = normalize(sub(target, eye));
  const s = normalize(cross(f, up));
  return { s, u: cross(s, f), f };
}

// glm::lookAtRH.
export function lookAt(eye, target, up) {
  const { s, u, f } = viewBasis(eye, target, up);
  return [
    s[0], u[0], -f[0], 0,
    s[1], u[1], -f[1], 0,
    s[2], u[2], -f[2], 0,
    -dot(s, eye), -dot(u, eye), dot(f, eye), 1,
  ];
}

// glm::perspectiveRH_NO (OpenGL depth range).
export function perspective(yfov, aspect, znear, zfar) {
  const t = Math.tan(yfov / 2);
  const m = new Array(16).fill(0);
  m[0] = 1 / (aspect * t);
  m[5] = 1 / t;
  m[10] = -(zfar + znear) / (zfar - znear);
  m[11] = -1;
  m[14] = -(2 * zfar * znear) / (zfar - znear);
  return m;
}

// a * b, column-major 4x4.
export function multiply(a, b) {
  const out = new Array(16);
  for (let c = 0; c < 4; ++c) {
    for (let r = 0; r < 4; ++r) {
      let sum = 0;
      for (let k = 0; k < 4; ++k) sum += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = sum;
    }
  }
  return out;
}

// The camera key's view-projection at `aspect` (width / height).
export function viewProjection(camera, aspect) {
  return multiply(perspective(camera.yfov, aspect, camera.znear, camera.zfar), lookAt(camera.eye, camera.target, camera.up));
}
