// The light gizmo: a disc that shows where the chosen light comes from at the
// shown frame, seen from the frame's camera (the dot: filled in front, hollow
// from behind). Dragging the dot sets the light's direction; on release it
// becomes the light's key at this frame (onSet(light, direction), a set-light).
//
// createGizmo(page, { canvas, canPaint, onSet }): the light chosen is #light,
// "from behind" is #gizmo-behind, the direction's text goes to #light-direction.
import { dot, scale, viewBasis } from '../common/view.js';

export function createGizmo(page, { canvas, canPaint, onSet }) {
  const { $ } = page;
  const g = canvas.getContext('2d');
  // The point being dragged ({ x, y, front }), or null.
  let dragged = null;

  const light = () => Number($('light').value);
  // The direction the chosen light travels at the shown frame, or undefined.
  const travels = () => page.lastFrame?.light_directions?.[light()];

  // The camera's basis of the last frame: right, up, and towards the viewer.
  function basis() {
    const c = page.lastFrame?.camera;
    if (!c) return null;
    const { s, u, f } = viewBasis(c.eye, c.target, c.up);
    return { r: s, u, back: scale(f, -1) };
  }

  // Where the chosen light comes from, in the disc: { x, y, front }.
  function pointOfLight() {
    const d = travels();
    const b = basis();
    if (!d || !b) return null;
    const from = scale(d, -1); // the light travels along d
    return { x: dot(from, b.r), y: dot(from, b.u), front: dot(from, b.back) >= 0 };
  }

  function draw(point = dragged ?? pointOfLight()) {
    const half = canvas.width / 2;
    g.clearRect(0, 0, canvas.width, canvas.height);
    g.strokeStyle = '#5f6368';
    g.beginPath();
    g.arc(half, half, half - 2, 0, 2 * Math.PI);
    g.stroke();
    const d = travels();
    $('light-direction').textContent = d ? `travels [${d.map((x) => x.toFixed(3)).join(', ')}]` : 'not a directional light';
    if (!point) return;
    g.beginPath();
    g.arc(half + point.x * (half - 6), half - point.y * (half - 6), 5, 0, 2 * Math.PI);
    g.fillStyle = g.strokeStyle = '#fdd663';
    if (point.front) g.fill();
    else g.stroke();
    if (!dragged) $('gizmo-behind').checked = !point.front;
  }

  // The disc point under the pointer, pulled onto the rim when outside it.
  function pointAt(event) {
    const half = canvas.width / 2;
    let x = (event.offsetX - half) / (half - 6);
    let y = (half - event.offsetY) / (half - 6);
    const len = Math.hypot(x, y);
    if (len > 1) [x, y] = [x / len, y / len];
    return { x, y, front: !$('gizmo-behind').checked };
  }

  canvas.addEventListener('pointerdown', (event) => {
    if (!canPaint() || !travels()) return;
    canvas.setPointerCapture(event.pointerId);
    dragged = pointAt(event);
    draw();
  });
  canvas.addEventListener('pointermove', (event) => {
    if (!dragged) return;
    dragged = pointAt(event);
    draw();
  });
  canvas.addEventListener('pointerup', () => {
    if (!dragged) return;
    const p = dragged;
    dragged = null;
    const b = basis();
    const z = Math.sqrt(Math.max(0, 1 - p.x * p.x - p.y * p.y)) * (p.front ? 1 : -1);
    const from = [0, 1, 2].map((i) => p.x * b.r[i] + p.y * b.u[i] + z * b.back[i]);
    onSet(light(), scale(from, -1));
  });
  canvas.addEventListener('pointercancel', () => {
    dragged = null;
    draw();
  });
  $('gizmo-behind').addEventListener('change', () => draw());
  $('light').addEventListener('change', () => draw());

  return { draw: () => draw() };
}
