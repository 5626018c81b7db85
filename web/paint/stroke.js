// The overlay canvas above the frame, and the pointer on it. A left drag paints:
// each pointer position becomes a uv point of the stroke's centreline (u, v in
// [0, 1] from the image's top-left corner), drawn as a polyline while painting,
// and on release the points go to onStroke. Right or Alt+left drags orbit,
// Shift+left or middle drags pan, the wheel zooms (the orbit controls). While
// the pointer hovers, the brush circle under it: a `pick` per position, at most
// one in flight, and when it returns the latest position goes.
//
// createStrokeCapture(page, deps):
//   deps.overlay: the canvas; deps.client, deps.stage, deps.orbit: the other parts;
//   deps.radius(): the brush's radius; deps.startStroke(frame): a stroke begins
//   on `frame` (playback stops, the slider goes there); deps.onStroke({ frame,
//   camera, points }): a finished stroke; deps.pump(): after each input.
import { wheelPixels } from './orbit.js';

// The protocol takes up to 100000 points and a message up to 4 MiB; 50000 [u, v] pairs
// of full doubles stay well under the latter (a real stroke has a few hundred).
const MAX_POINTS = 50000;

function dragMode(event) {
  if (event.button === 2 || (event.button === 0 && event.altKey)) return 'orbit';
  if (event.button === 1 || (event.button === 0 && event.shiftKey)) return 'pan';
  if (event.button === 0 && !event.ctrlKey && !event.metaKey) return 'paint';
  return null;
}

export function createStrokeCapture(page, deps) {
  const { overlay, client, stage, orbit } = deps;
  const context = overlay.getContext('2d');
  // The drag in progress: { mode: 'paint' | 'orbit' | 'pan', pointerId, x, y, ... }.
  let drag = null;
  // The uv under the pointer while it hovers (not dragging), and the last pick's outline there.
  let hover = null;
  let outline = null;
  let pickRecord = null;
  let lastPickKey = null;

  // Pointer positions are CSS pixels of the overlay as shown, which may be scaled to fit the
  // stage (stage.js): uv is the position over the size shown.
  const uvOf = (event) => [event.offsetX / overlay.clientWidth, event.offsetY / overlay.clientHeight];
  const onImage = (event) =>
    event.offsetX >= 0 && event.offsetY >= 0 && event.offsetX <= overlay.clientWidth && event.offsetY <= overlay.clientHeight;

  function polyline(uvs, closed) {
    const c = context;
    c.beginPath();
    uvs.forEach(([u, v], i) => {
      if (i === 0) c.moveTo(u * overlay.width, v * overlay.height);
      else c.lineTo(u * overlay.width, v * overlay.height);
    });
    // A one-point stroke is a dot.
    if (uvs.length === 1) c.arc(uvs[0][0] * overlay.width, uvs[0][1] * overlay.height, 1.5, 0, 2 * Math.PI);
    if (closed) c.closePath();
    c.lineJoin = 'round';
    c.lineCap = 'round';
    c.lineWidth = 3;
    c.strokeStyle = 'rgba(0, 0, 0, 0.6)';
    c.stroke();
    c.lineWidth = 1.5;
    c.strokeStyle = '#ffffff';
    c.stroke();
  }

  // The stroke's centreline while painting, else the brush circle under the pointer. Each
  // line is drawn dark under light so it shows on any shading.
  function draw() {
    context.clearRect(0, 0, overlay.width, overlay.height);
    if (drag?.mode === 'paint') polyline(drag.points, false);
    else if (outline && hover && stage.canPaint()) polyline(outline, true);
  }

  // The stroke is painted on the frame shown when it starts, seen from the camera it was shown with.
  function startStroke(event) {
    drag.frame = page.lastFrame.frame;
    drag.camera = page.camera;
    deps.startStroke(drag.frame);
    drag.points = [uvOf(event)];
    drag.last = [event.offsetX, event.offsetY];
  }

  function extendStroke(event) {
    const x = event.offsetX;
    const y = event.offsetY;
    if (Math.hypot(x - drag.last[0], y - drag.last[1]) < 1) return;
    // Off the image (the pointer is captured): no point; the centreline resumes where it comes back.
    if (!onImage(event)) return;
    if (drag.points.length >= MAX_POINTS) return;
    drag.points.push(uvOf(event));
    drag.last = [x, y];
    draw();
  }

  function onPointerDown(event) {
    if (drag || !page.state || !page.lastFrame) return;
    const mode = dragMode(event);
    if (!mode || (mode === 'paint' && !stage.canPaint())) return;
    event.preventDefault();
    // preventDefault keeps the focus where it was; a focused number field must not keep it.
    document.activeElement?.blur?.();
    overlay.setPointerCapture(event.pointerId);
    drag = { mode, pointerId: event.pointerId, x: event.clientX, y: event.clientY };
    if (mode === 'paint') startStroke(event);
    draw();
  }

  function onPointerMove(event) {
    if (!drag) {
      hover = stage.canPaint() ? uvOf(event) : null;
      deps.pump();
      return;
    }
    if (event.pointerId !== drag.pointerId) return;
    if (drag.mode === 'paint') {
      extendStroke(event);
      return;
    }
    const dx = event.clientX - drag.x;
    const dy = event.clientY - drag.y;
    drag.x = event.clientX;
    drag.y = event.clientY;
    if (drag.mode === 'orbit') orbit.orbit(dx, dy);
    else orbit.pan(dx, dy, overlay.clientHeight || overlay.height);
    deps.pump();
  }

  function onPointerUp(event) {
    if (!drag || event.pointerId !== drag.pointerId) return;
    const done = drag;
    drag = null;
    if (overlay.hasPointerCapture(event.pointerId)) overlay.releasePointerCapture(event.pointerId);
    if (done.mode === 'paint') deps.onStroke({ frame: done.frame, camera: done.camera, points: done.points });
    // Pick again where the pointer is now (the outline was hidden during the drag).
    hover = stage.canPaint() && onImage(event) ? uvOf(event) : null;
    lastPickKey = null;
    draw();
    deps.pump();
  }

  function cancel() {
    drag = null;
    draw();
  }

  function onPointerLeave() {
    if (drag) return;
    hover = null;
    outline = null;
    lastPickKey = null;
    draw();
  }

  function onWheel(event) {
    event.preventDefault();
    if (!page.state || !page.lastFrame) return;
    orbit.zoom(wheelPixels(event));
    deps.pump();
  }

  overlay.addEventListener('pointerdown', onPointerDown);
  overlay.addEventListener('pointermove', onPointerMove);
  overlay.addEventListener('pointerup', onPointerUp);
  overlay.addEventListener('pointercancel', cancel);
  overlay.addEventListener('lostpointercapture', cancel);
  overlay.addEventListener('pointerleave', onPointerLeave);
  overlay.addEventListener('wheel', onWheel, { passive: false });
  overlay.addEventListener('contextmenu', (event) => event.preventDefault());

  return {
    draw,
    // The session went away: a drag in progress ends with nothing sent.
    cancel,
    // The outline no longer matches the view (a new camera or view mode).
    clearOutline() {
      outline = null;
      draw();
    },
    // The brush circle's pick, when one is due.
    sendPick() {
      if (!hover || drag || (pickRecord && client.isPending(pickRecord.id)) || !stage.canPaint()) return;
      const pick = { frame: page.lastFrame.frame, uv: hover, camera: page.camera, radius: deps.radius() };
      const key = JSON.stringify(pick);
      if (key === lastPickKey) return;
      const record = client.request('pick', pick);
      if (record) {
        lastPickKey = key;
        pickRecord = record;
      }
    },
    onPick(message) {
      outline = hover && message.hit && Array.isArray(message.outline) ? message.outline : null;
      draw();
    },
  };
}
