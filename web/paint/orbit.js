// The page's camera: a turntable orbit, a pan in the view plane and a zoom toward
// the target, each a pure function of a protocol camera ({ eye, target, up, yfov }:
// world units, yfov in radians) and the pointer's motion in pixels; and the
// controls that keep the page's camera (page.camera: null is the shot's camera;
// the first orbit, pan or zoom copies the camera the last frame was rendered with,
// which is never null, and edits that).
import { add, cross, dot, length, normalize, scale, sub } from '../common/view.js';

// Orbit radians per pixel of drag; the wheel's zoom is exp(pixels × this).
export const ORBIT_PER_PIXEL = 0.01;
export const ZOOM_PER_PIXEL = 0.0015;
// The orbit's pitch stops this far (radians) from camera.up, so the turntable never flips.
export const POLE = 0.01;

const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

// Rodrigues: v rotated by angle (radians, right-handed) about the unit axis.
function rotate(v, axis, angle) {
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  return add(add(scale(v, c), scale(cross(axis, v), s)), scale(axis, dot(axis, v) * (1 - c)));
}

// The view's right axis for an eye at target + offset; any axis across up when looking along it.
function rightAxis(offset, up) {
  const right = cross(scale(offset, -1), up);
  if (length(right) > 1e-9 * length(offset)) return normalize(right);
  const other = Math.abs(up[0]) < 0.9 ? [1, 0, 0] : [0, 0, 1];
  return normalize(cross(up, other));
}

// Turntable: yaw about camera.up, pitch about the view's right axis, the eye kept off the poles.
// Dragging right turns the scene right (the eye goes left); dragging down shows more of its top.
export function orbit(c, dx, dy) {
  const up = normalize(c.up);
  let offset = rotate(sub(c.eye, c.target), up, -dx * ORBIT_PER_PIXEL);
  const polar = Math.acos(clamp(dot(offset, up) / length(offset), -1, 1));
  const next = clamp(polar - dy * ORBIT_PER_PIXEL, POLE, Math.PI - POLE);
  offset = rotate(offset, rightAxis(offset, up), next - polar);
  return { ...c, eye: add(c.target, offset) };
}

// Pan in the view plane so the point at the target's depth follows the pointer: the image's
// height (imageHeight pixels) spans 2 · distance · tan(yfov / 2) there.
export function pan(c, dx, dy, imageHeight) {
  const offset = sub(c.eye, c.target);
  const right = rightAxis(offset, normalize(c.up));
  const screenUp = cross(right, normalize(scale(offset, -1)));
  const perPixel = (2 * length(offset) * Math.tan(c.yfov / 2)) / imageHeight;
  const move = add(scale(right, -dx * perPixel), scale(screenUp, dy * perPixel));
  return { ...c, eye: add(c.eye, move), target: add(c.target, move) };
}

// Zoom moves the eye toward the target by a factor, so it never reaches or passes it.
export function zoom(c, pixels) {
  return { ...c, eye: add(c.target, scale(sub(c.eye, c.target), Math.exp(pixels * ZOOM_PER_PIXEL))) };
}

// A wheel event's motion in pixels: deltaMode 1 counts lines, 2 pages (roughly).
export const wheelPixels = (event) => event.deltaY * (event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1);

// The controls over page.camera; onChange(camera) runs after each change.
export function createOrbitControls(page, { onChange }) {
  // The camera to edit: the page's, else (the first time) the one the last frame was shown
  // with. Only the protocol's four fields travel: unknown fields are refused.
  function editable() {
    const c = page.camera ?? page.lastFrame?.camera;
    return c ? { eye: c.eye, target: c.target, up: c.up, yfov: c.yfov } : null;
  }
  function set(next) {
    page.camera = next;
    page.hook.camera = next;
    onChange(next);
  }
  const edit = (move) => {
    const c = editable();
    if (c) set(move(c));
  };
  return {
    orbit: (dx, dy) => edit((c) => orbit(c, dx, dy)),
    pan: (dx, dy, imageHeight) => edit((c) => pan(c, dx, dy, imageHeight)),
    zoom: (pixels) => edit((c) => zoom(c, pixels)),
    // Back to the shot's camera.
    reset: () => set(null),
  };
}
