// locshade-paint's page. The engine (the locshade-paint server) owns the scene,
// the strokes and the shading, and renders every frame; this page shows the
// frames it sends 1:1, turns the mouse into strokes, picks and camera moves,
// and lists what the session holds. It owns no shading logic. Everything goes
// through one WebSocket in the messages of README.md, "The painter's protocol" (version 1),
// so what the page does, any other client can do.

const $ = (id) => document.getElementById(id);
const view = $('view');
const overlay = $('overlay');
// willReadFrequently: frames only ever arrive as putImageData, and tests read them back.
const viewContext = view.getContext('2d', { willReadFrequently: true });
const overlayContext = overlay.getContext('2d');

// Orbit radians per pixel of drag; the wheel's zoom is exp(pixels × this).
const ORBIT_PER_PIXEL = 0.01;
const ZOOM_PER_PIXEL = 0.0015;
// The orbit's pitch stops this far (radians) from camera.up, so the turntable never flips.
const POLE = 0.01;
// The protocol takes up to 100000 points and a message up to 4 MiB; 50000 [u, v] pairs
// of full doubles stay well under the latter (a real stroke has a few hundred).
const MAX_POINTS = 50000;
const BOUNDARY = new Set(['light', 'dark']);
// Requests that change the session (or write a file): their success clears a shown error.
const CHANGES = new Set(['paint', 'apply', 'undo', 'redo', 'set-camera', 'set-light', 'set-expression', 'save', 'export']);

// Test hooks (tests drive the page with Playwright and read these; handy from the console too).
// lastError mirrors #error: the last `error` message while it is shown, else null.
const hook = {
  state: null,
  framesShown: 0,
  lastFrame: null,
  lastApplied: null,
  lastError: null,
  lastSaved: null,
  latency: { applied: null, engine: null, shown: null },
  camera: null,
};
window.locshadePaint = hook;

let socket = null;
let connected = false;
let state = null;
// The page's camera: null is the shot's camera; the first orbit, pan or zoom copies the
// camera the last frame was rendered with (a frame's camera is never null) and edits that.
let camera = null;

let nextId = 1;
// id -> { id, type, start, expectsFrame, applied?, engine? }: replies echo the id.
const pending = new Map();
// Requests in flight that end with a frame; a plain render waits until there are none.
let framesPending = 0;
// The render (frame, view, camera) last asked for, as JSON: a render is sent only when the
// wanted one differs, so a slider dragged over 50 frames costs as many renders as the
// server can turn round, not 50.
let lastRenderKey = null;
// The `frame` message whose pixels are the next binary message.
let frameMessage = null;
let lastFrame = null;
// The request type of the error shown in #error (or null).
let errorRequest = null;

let playing = false;
let playStart = 0;
let playTimer = 0;

// The drag in progress: { mode: 'paint' | 'orbit' | 'pan', pointerId, x, y, ... }.
let drag = null;
// The uv under the pointer while it hovers (not dragging), and the last pick's outline there.
let hover = null;
let outline = null;
let pickInFlight = false;
let lastPickKey = null;

// ---------------------------------------------------------------- requests

function request(type, fields = {}) {
  if (!connected) return null;
  const id = nextId++;
  socket.send(JSON.stringify({ type, id, ...fields }));
  const record = { id, type, start: performance.now(), expectsFrame: type === 'render' || 'render' in fields };
  pending.set(id, record);
  if (record.expectsFrame) framesPending++;
  return record;
}

function finish(id) {
  const record = pending.get(id);
  if (!record) return;
  pending.delete(id);
  if (record.expectsFrame) framesPending--;
  if (record.type === 'pick') pickInFlight = false;
}

// Replies come in request order, so a reply to id N means every earlier request has had all
// of its replies: one whose frame never came must not hold the render queue forever.
function settleBefore(id) {
  for (const key of pending.keys()) {
    if (key >= id) break;
    finish(key);
  }
}

const viewMode = () => $('view-mode').value;
const sliderFrame = () => Number($('frame').value);
const wantedRender = () => ({ frame: sliderFrame(), view: viewMode(), camera });
const renderKey = (render) => JSON.stringify(render);

function requestRender() {
  if (!state || !connected || framesPending > 0) return;
  const render = wantedRender();
  const key = renderKey(render);
  if (key === lastRenderKey) return;
  lastRenderKey = key;
  request('render', render);
}

// A session change that carries `render`, so its frame comes back with its reply.
function change(type, fields = {}) {
  const render = wantedRender();
  if (request(type, { ...fields, render })) lastRenderKey = renderKey(render);
}

const undo = () => state?.can_undo && change('undo');
const redo = () => state?.can_redo && change('redo');
const save = () => needsOption(state?.log, '--log PATH', 'save the stroke log') && request('save');
const exportScene = () => needsOption(state?.export, '--export PATH', 'export the edited scene') && request('export');
const useView = () => camera && change('set-camera', { camera });

// Ctrl+S reaches here with the button disabled too: say why nothing happens.
function needsOption(path, option, what) {
  if (path) return true;
  if (state) status(`start locshade-paint with ${option} to ${what}`);
  return false;
}

// Everything that waits for a reply (playback, the coalesced render, the hover pick) is
// moved on from here, after each message and each input.
function pump() {
  playStep();
  requestRender();
  sendPick();
}

// ---------------------------------------------------------------- replies

const HANDLERS = {
  state: onState,
  frame: (message) => (frameMessage = message),
  pick: onPick,
  applied: onApplied,
  saved: onSaved,
  exported: onExported,
  error: onError,
};

function onMessage(event) {
  if (event.data instanceof ArrayBuffer) onPixels(event.data);
  else onText(event.data);
  pump();
}

function onText(text) {
  let message;
  try {
    message = JSON.parse(text);
  } catch {
    showError(`the server sent a message that is not JSON: ${text.slice(0, 80)}`);
    return;
  }
  if (Number.isInteger(message.id)) settleBefore(message.id);
  const handler = HANDLERS[message.type];
  if (handler) handler(message, pending.get(message.id));
  else showError(`the server sent an unknown message type: ${message.type}`);
}

function onState(message, record) {
  const first = state === null;
  state = message;
  hook.state = message;
  if (first) setUpControls();
  showSession();
  if (!record) return;
  if (!record.expectsFrame) finish(record.id);
  if (CHANGES.has(record.type)) clearError();
}

function onPixels(buffer) {
  const message = frameMessage;
  frameMessage = null;
  if (!message) {
    showError('the server sent pixels without a frame message');
    return;
  }
  // The image's own size (before-after is twice the state's width).
  const { width, height } = message;
  if (buffer.byteLength !== width * height * 4) {
    showError(`frame ${message.frame}: ${buffer.byteLength} bytes of pixels for ${message.width} × ${message.height}`);
    finish(message.id);
    return;
  }
  resizeCanvases(width, height);
  viewContext.putImageData(new ImageData(new Uint8ClampedArray(buffer), width, height), 0, 0);
  lastFrame = message;
  hook.lastFrame = message;
  hook.framesShown++;
  drawGizmo();
  showWeight();
  const record = pending.get(message.id);
  if (record) {
    reportLatency(record);
    finish(record.id);
    if (errorRequest === record.type || CHANGES.has(record.type)) clearError();
  }
  drawOverlay();
}

function onPick(message, record) {
  if (record) finish(record.id);
  if (errorRequest === 'pick') clearError();
  outline = hover && message.hit && Array.isArray(message.outline) ? message.outline : null;
  drawOverlay();
}

function onApplied(message, record) {
  hook.lastApplied = message;
  clearError();
  if (!record) return;
  record.applied = performance.now() - record.start;
  record.engine = message.record?.ms?.total ?? null;
  hook.latency = { applied: record.applied, engine: record.engine, shown: null };
  $('latency').textContent = `stroke applied in ${ms(record.applied)} ms (engine ${ms(record.engine)} ms), frame shown in … ms`;
}

function reportLatency(record) {
  const shown = performance.now() - record.start;
  if (record.type === 'paint' && record.applied !== undefined) {
    hook.latency = { applied: record.applied, engine: record.engine, shown };
    $('latency').textContent = `stroke applied in ${ms(record.applied)} ms (engine ${ms(record.engine)} ms), frame shown in ${ms(shown)} ms`;
  } else {
    hook.latency = { applied: null, engine: null, shown };
    $('latency').textContent = `frame shown in ${ms(shown)} ms`;
  }
}

// The save's record stays pending for the `state` that may follow; the next reply with a later
// id settles it otherwise.
function onSaved(message) {
  hook.lastSaved = message;
  clearError();
  const count = Number.isInteger(message.strokes) ? message.strokes : state ? state.strokes.length : 0;
  status(`saved ${count} ${count === 1 ? 'stroke' : 'strokes'} to ${message.path}`, `${message.bytes} bytes`);
  // What is on disk is now what is applied (a `state` saying so may follow, or not).
  if (state) state.saved = true;
  showSession();
}

function onExported(message, record) {
  if (record) finish(record.id);
  clearError();
  status(`exported the edited scene to ${message.path}`, `${message.bytes} bytes`);
}

function onError(message, record) {
  if (record) finish(record.id);
  hook.lastError = message;
  showError(message.message, message.request ?? null);
}

function onClose(event) {
  connected = false;
  setPlaying(false);
  pending.clear();
  framesPending = 0;
  pickInFlight = false;
  drag = null;
  drawOverlay();
  status('disconnected', `the WebSocket closed (code ${event.code}${event.reason ? `: ${event.reason}` : ''}); reload the page once locshade-paint runs again`);
  // 1009: a message was over the server's 4 MiB limit.
  if (event.code === 1009) showError('the server closed the connection: a message was over its 4 MiB limit');
  if (state) showSession();
}

// ---------------------------------------------------------------- controls

function setUpControls() {
  // Lengths are in the log's units: fractions of the diagonal, or scene units.
  const scale = state.units === 'diagonal' ? 1 : state.diagonal;
  setRange($('radius'), 0.005 * scale, 0.2 * scale, 0.04 * scale);
  setRange($('band'), 0, 0.2 * scale, 0);
  const lights = Math.max(1, state.lights);
  $('light').replaceChildren(...Array.from({ length: lights }, (_, i) => new Option(String(i), String(i))));
  $('refine').checked = state.refine;
  $('units').textContent = state.units === 'diagonal'
    ? 'radius and band: fractions of the scene’s diagonal'
    : `radius and band: scene units (diagonal ${state.diagonal.toPrecision(4)})`;
  $('scene').textContent = `${state.scene} · ${state.width} × ${state.height} · ${state.frame_count} frame${state.frame_count === 1 ? '' : 's'} at ${state.fps} fps · ${state.lights} light${state.lights === 1 ? '' : 's'}`;
  const checks = state.validation_messages ? ` (${state.validation_messages} validation messages)` : '';
  status(`connected${checks}`);
  resizeCanvases(state.width, state.height);
  showBrushFields();
  showLengths();
  showViewMode();
  showExpressions();
}

function setRange(input, min, max, value) {
  input.min = String(min);
  input.max = String(max);
  input.value = String(value);
}

function showSession() {
  const live = connected;
  $('undo').disabled = !live || !state.can_undo;
  $('redo').disabled = !live || !state.can_redo;
  optionButton($('save'), live, state.log, `save the stroke log to ${state.log} (Ctrl+S)`, 'start locshade-paint with --log PATH to save the stroke log');
  optionButton($('export'), live, state.export, `export the edited scene to ${state.export}`, 'start locshade-paint with --export PATH to export the edited scene');
  $('save').classList.toggle('unsaved', state.log !== null && !state.saved);
  $('use-view').disabled = !live || camera === null;
  $('play').disabled = !live || state.frame_count < 2;
  $('frame').max = String(Math.max(0, state.frame_count - 1));
  showFrameLabel();
  showKeyframes();
  showStrokes();
}

// A button that needs a server option: disabled, with a title naming the option, without it.
function optionButton(button, live, path, enabledTitle, missingTitle) {
  button.disabled = !live || path === null || path === undefined;
  button.title = path ? enabledTitle : missingTitle;
}

function showBrushFields() {
  const brush = $('brush').value;
  $('band-field').hidden = !BOUNDARY.has(brush);
  $('refine-field').hidden = !BOUNDARY.has(brush);
  $('magnitude-field').hidden = brush !== 'intensity';
  $('strength-field').hidden = brush !== 'smooth';
  $('iterations-field').hidden = brush !== 'smooth';
}

function showLengths() {
  $('radius-value').textContent = Number($('radius').value).toPrecision(3);
  const band = Number($('band').value);
  $('band-value').textContent = band > 0 ? band.toPrecision(3) : '= radius';
  $('strength-value').textContent = Number($('strength').value).toFixed(2);
}

function showViewMode() {
  const off = viewMode() === 'before-after';
  $('view-note').hidden = !off;
  overlay.classList.toggle('no-paint', off);
  outline = null;
  drawOverlay();
}

function showFrameLabel() {
  const last = state ? Math.max(0, state.frame_count - 1) : 0;
  $('frame-label').textContent = `frame ${sliderFrame()} / ${last}`;
}

function setFrame(frame) {
  $('frame').value = String(frame);
  showFrameLabel();
}

// One tick per keyframe under the slider, at the thumb's centre for that frame (the CSS insets
// #keyframes by half the thumb's width).
function showKeyframes() {
  const last = Math.max(1, state.frame_count - 1);
  const tick = (frame, className, title) => {
    const element = document.createElement('span');
    element.className = className;
    element.dataset.frame = String(frame);
    element.style.left = `${(frame / last) * 100}%`;
    element.title = title;
    return element;
  };
  // time keyframes, and the frames light keys were painted at (green)
  $('keyframes').replaceChildren(
    ...state.keyframes.map((frame) => tick(frame, 'keyframe', `keyframe ${frame}`)),
    ...(state.light_keys ?? []).map((k) => tick(k.frame, 'keyframe light-key', `light ${k.light} key painted at frame ${k.frame}, direction [${k.direction.map((x) => x.toFixed(3)).join(', ')}]`)),
  );
}

function showStrokes() {
  const list = $('strokes');
  const grew = state.strokes.length > list.children.length;
  list.replaceChildren(...state.strokes.map(strokeItem));
  if (grew) $('strokes-panel').scrollTop = $('strokes-panel').scrollHeight;
}

// One record of report.json's `strokes`, in two lines: what it was and how it went, then
// where the time went.
function strokeItem(record, i) {
  const item = document.createElement('li');
  const refine = `refine ${record.refine_passes ?? '—'}${record.refinement ? ` ${record.refinement}` : ''}`;
  const head = [
    `${record.brush} ${record.channel} light ${record.light} frame ${record.frame}${record.key && record.key !== 'time' ? ` key ${record.key}${record.key === 'expression' ? ` (target ${record.morph_target})` : ''}` : ''}`,
    `|C| ${record.c_vertices} |D| ${record.d_vertices} l ${record.constraint_points}`,
    `${record.solver || '—'}`,
    refine,
    `C ok ${fixed(record.frac_C_ok, 3)} region error ${fixed(record.region_error, 3)}`,
  ].join(' · ');
  const t = record.ms ?? {};
  const times = ['pose', 'footprint', 'constraints', 'solve', 'evaluation', 'smoothing', 'transfer', 'total']
    .map((name) => `${name} ${fixed(t[name], 1)}`).join(' ');
  item.append(span('index', `#${record.index ?? i}`), span('head', head), document.createElement('br'), span('ms', `ms: ${times}`));
  if (record.note) item.title = record.note;
  return item;
}

function span(className, text) {
  const element = document.createElement('span');
  element.className = className;
  element.textContent = text;
  return element;
}

const fixed = (x, digits) => (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(digits) : '—');
const ms = (x) => fixed(x, 1);

function status(text, title = '') {
  $('status').textContent = text;
  $('status').title = title;
}

function showError(message, requestType = null) {
  $('error').textContent = message;
  errorRequest = requestType;
}

function clearError() {
  $('error').textContent = '';
  errorRequest = null;
  hook.lastError = null;
}

// The view and the overlay are always the frame's size, as attributes and in CSS: one canvas
// pixel per CSS pixel, so pixels read back exactly and offsetX / width is the image's u.
function resizeCanvases(width, height) {
  for (const canvas of [view, overlay]) {
    if (canvas.width !== width) canvas.width = width;
    if (canvas.height !== height) canvas.height = height;
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
  }
}

// ---------------------------------------------------------------- playback

function setPlaying(on) {
  playing = on && connected && state !== null && state.frame_count > 1;
  clearTimeout(playTimer);
  $('play').textContent = playing ? '❚❚' : '▶';
  $('play').setAttribute('aria-label', playing ? 'pause' : 'play');
  // The clock starts at the frame on the slider, so play resumes where it stopped.
  if (playing) playStart = performance.now() - (sliderFrame() / state.fps) * 1000;
}

// While playing, the next frame is asked for as soon as the last one is shown, and it is the
// frame the clock says (so a slow render drops frames rather than slowing time). A render
// quicker than 1 / fps waits for the next frame's time instead.
function playStep() {
  if (!playing || framesPending > 0) return;
  const elapsed = ((performance.now() - playStart) / 1000) * state.fps;
  const frame = Math.floor(elapsed) % state.frame_count;
  if (frame !== sliderFrame()) {
    setFrame(frame);
    return;
  }
  if (renderKey(wantedRender()) !== lastRenderKey) return;
  clearTimeout(playTimer);
  playTimer = setTimeout(pump, Math.max(1, ((Math.floor(elapsed) + 1 - elapsed) / state.fps) * 1000));
}

// ---------------------------------------------------------------- pointer

// Painting needs the single view on screen as well as chosen: before-after is twice as wide,
// and its uv would not be the image's.
const canPaint = () => connected && state !== null && lastFrame !== null && viewMode() !== 'before-after' && lastFrame.view !== 'before-after';

function dragMode(event) {
  if (event.button === 2 || (event.button === 0 && event.altKey)) return 'orbit';
  if (event.button === 1 || (event.button === 0 && event.shiftKey)) return 'pan';
  if (event.button === 0 && !event.ctrlKey && !event.metaKey) return 'paint';
  return null;
}

const uvOf = (event) => [event.offsetX / overlay.width, event.offsetY / overlay.height];

function onPointerDown(event) {
  if (drag || !state || !lastFrame) return;
  const mode = dragMode(event);
  if (!mode || (mode === 'paint' && !canPaint())) return;
  event.preventDefault();
  // preventDefault keeps the focus where it was; a focused number field must not keep it.
  document.activeElement?.blur?.();
  overlay.setPointerCapture(event.pointerId);
  drag = { mode, pointerId: event.pointerId, x: event.clientX, y: event.clientY };
  if (mode === 'paint') startStroke(event);
  drawOverlay();
}

// The stroke is painted on the frame shown when it starts, seen from the camera it was shown with.
function startStroke(event) {
  setPlaying(false);
  drag.frame = lastFrame.frame;
  drag.camera = camera;
  setFrame(drag.frame);
  drag.points = [uvOf(event)];
  drag.last = [event.offsetX, event.offsetY];
}

function extendStroke(event) {
  const x = event.offsetX;
  const y = event.offsetY;
  if (Math.hypot(x - drag.last[0], y - drag.last[1]) < 1) return;
  // Off the image (the pointer is captured): no point; the centreline resumes where it comes back.
  if (x < 0 || y < 0 || x > overlay.width || y > overlay.height) return;
  if (drag.points.length >= MAX_POINTS) return;
  drag.points.push(uvOf(event));
  drag.last = [x, y];
  drawOverlay();
}

function onPointerMove(event) {
  if (!drag) {
    hover = canPaint() ? uvOf(event) : null;
    pump();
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
  if (drag.mode === 'orbit') orbit(dx, dy);
  else pan(dx, dy);
  pump();
}

function onPointerUp(event) {
  if (!drag || event.pointerId !== drag.pointerId) return;
  const done = drag;
  drag = null;
  if (overlay.hasPointerCapture(event.pointerId)) overlay.releasePointerCapture(event.pointerId);
  if (done.mode === 'paint') sendPaint(done);
  // Pick again where the pointer is now (the outline was hidden during the drag).
  hover = canPaint() && event.offsetX >= 0 && event.offsetY >= 0 && event.offsetX <= overlay.width && event.offsetY <= overlay.height ? uvOf(event) : null;
  lastPickKey = null;
  drawOverlay();
  pump();
}

function onPointerCancel() {
  drag = null;
  drawOverlay();
}

function sendPaint(stroke) {
  const render = { frame: stroke.frame, view: viewMode(), camera: stroke.camera };
  const record = request('paint', { frame: stroke.frame, camera: stroke.camera, points: stroke.points, stroke: strokeFields(), render });
  if (record) lastRenderKey = renderKey(render);
}

// The brush fields of a stroke-log stroke: only those that apply to the brush, since the log
// refuses the others. A number field left empty goes as null (JSON has no NaN), so the
// server's message names it.
function strokeFields() {
  const brush = $('brush').value;
  const stroke = { brush, channel: $('channel').value, light: Number($('light').value), radius: Number($('radius').value) };
  if (BOUNDARY.has(brush)) {
    const band = Number($('band').value);
    if (band > 0) stroke.band = band; // 0 is "same as radius", the log's default
    stroke.refine = $('refine').checked;
  } else if (brush === 'intensity') {
    stroke.magnitude = $('magnitude').valueAsNumber;
  } else {
    stroke.strength = Number($('strength').value);
    stroke.iterations = $('iterations').valueAsNumber;
  }
  const key = $('key').value;
  if (key !== 'time') stroke.key = key;
  if (key === 'expression') stroke.expression = expressionValue();
  return stroke;
}

// The expression chosen: a name, or an index for unnamed targets (state.expressions).
function expressionValue() {
  const option = $('expression').selectedOptions[0];
  if (!option) return null;
  return option.dataset.index !== undefined ? Number(option.dataset.index) : option.value;
}

// ---------------------------------------------------------------- light gizmo and expression

// The camera's basis of the last frame: right, up, and towards the viewer.
function cameraBasis() {
  const c = lastFrame?.camera;
  if (!c) return null;
  const f = normalize(sub(c.target, c.eye));
  const r = normalize(cross(f, c.up));
  return { r, u: cross(r, f), back: f.map((x) => -x) };
}

// Where the chosen light comes from at the shown frame, in the gizmo's disc: {x, y, front}.
function gizmoPoint() {
  const d = lastFrame?.light_directions?.[Number($('light').value)];
  const basis = cameraBasis();
  if (!d || !basis) return null;
  const from = d.map((x) => -x); // the light travels along d
  return { x: dot(from, basis.r), y: dot(from, basis.u), front: dot(from, basis.back) >= 0 };
}

function drawGizmo(point = gizmoDrag ?? gizmoPoint()) {
  const canvas = $('light-gizmo');
  const g = canvas.getContext('2d');
  const half = canvas.width / 2;
  g.clearRect(0, 0, canvas.width, canvas.height);
  g.strokeStyle = '#5f6368';
  g.beginPath();
  g.arc(half, half, half - 2, 0, 2 * Math.PI);
  g.stroke();
  const d = lastFrame?.light_directions?.[Number($('light').value)];
  $('light-direction').textContent = d ? `travels [${d.map((x) => x.toFixed(3)).join(', ')}]` : 'not a directional light';
  if (!point) return;
  g.beginPath();
  g.arc(half + point.x * (half - 6), half - point.y * (half - 6), 5, 0, 2 * Math.PI);
  g.fillStyle = g.strokeStyle = '#fdd663';
  if (point.front) g.fill();
  else g.stroke();
  if (!gizmoDrag) $('gizmo-behind').checked = !point.front;
}

let gizmoDrag = null;

function gizmoAt(event) {
  const canvas = $('light-gizmo');
  const half = canvas.width / 2;
  let x = (event.offsetX - half) / (half - 6);
  let y = (half - event.offsetY) / (half - 6);
  const len = Math.hypot(x, y);
  if (len > 1) [x, y] = [x / len, y / len];
  return { x, y, front: !$('gizmo-behind').checked };
}

function onGizmoDown(event) {
  if (!canPaint() || !lastFrame?.light_directions?.[Number($('light').value)]) return;
  $('light-gizmo').setPointerCapture(event.pointerId);
  gizmoDrag = gizmoAt(event);
  drawGizmo();
}

function onGizmoMove(event) {
  if (!gizmoDrag) return;
  gizmoDrag = gizmoAt(event);
  drawGizmo();
}

// On release the direction becomes the light's key at this frame (set-light).
function onGizmoUp() {
  if (!gizmoDrag) return;
  const p = gizmoDrag;
  gizmoDrag = null;
  const basis = cameraBasis();
  const z = Math.sqrt(Math.max(0, 1 - p.x * p.x - p.y * p.y)) * (p.front ? 1 : -1);
  const from = [0, 1, 2].map((i) => p.x * basis.r[i] + p.y * basis.u[i] + z * basis.back[i]);
  change('set-light', { light: Number($('light').value), frame: sliderFrame(), direction: from.map((x) => -x) });
}

function showExpressions() {
  const names = state.expressions ?? [];
  $('no-expressions').hidden = names.length > 0;
  $('expression-field').hidden = names.length === 0;
  $('weight-field').hidden = names.length === 0;
  const keyOption = [...$('key').options].find((o) => o.value === 'expression');
  keyOption.disabled = names.length === 0;
  const chosen = $('expression').value;
  $('expression').replaceChildren(...names.map((name) => {
    const option = new Option(typeof name === 'number' ? `target ${name}` : name, String(name));
    if (typeof name === 'number') option.dataset.index = String(name);
    return option;
  }));
  if (names.map(String).includes(chosen)) $('expression').value = chosen;
}

// The slider follows the shown frame's weight of the chosen expression (its log track).
function showWeight() {
  if (weightDragging) return;
  const weight = lastFrame?.expression_weights?.[String(expressionValue())];
  $('weight').value = String(weight ?? 0);
  $('weight-value').textContent = weight === undefined ? 'animation' : Number(weight).toFixed(2);
}

let weightDragging = false;

function sendWeight() {
  weightDragging = false;
  const expression = expressionValue();
  if (expression === null) return;
  change('set-expression', { expression, frame: sliderFrame(), weight: Number($('weight').value) });
}



// The brush circle: at most one pick in flight; when it returns, the latest position goes.
function sendPick() {
  if (!hover || drag || pickInFlight || !canPaint()) return;
  const pick = { frame: lastFrame.frame, uv: hover, camera, radius: Number($('radius').value) };
  const key = JSON.stringify(pick);
  if (key === lastPickKey) return;
  if (request('pick', pick)) {
    lastPickKey = key;
    pickInFlight = true;
  }
}

function onPointerLeave() {
  if (drag) return;
  hover = null;
  outline = null;
  lastPickKey = null;
  drawOverlay();
}

// The overlay shows the stroke's centreline while painting, else the brush circle under the
// pointer. Each line is drawn dark under light so it shows on any shading.
function drawOverlay() {
  overlayContext.clearRect(0, 0, overlay.width, overlay.height);
  if (drag?.mode === 'paint') drawPolyline(drag.points, false);
  else if (outline && hover && canPaint()) drawPolyline(outline, true);
}

function drawPolyline(uvs, closed) {
  const c = overlayContext;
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

// ---------------------------------------------------------------- camera

const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const length = (a) => Math.sqrt(dot(a, a));
const normalize = (a) => scale(a, 1 / (length(a) || 1));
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

// The camera to edit: the page's, else (the first time) the one the last frame was shown with.
// Only the protocol's four fields travel: unknown fields are refused.
function editableCamera() {
  const c = camera ?? lastFrame?.camera;
  return c ? { eye: c.eye, target: c.target, up: c.up, yfov: c.yfov } : null;
}

function setCamera(next) {
  camera = next;
  hook.camera = next;
  $('use-view').disabled = !connected || next === null;
  outline = null;
  drawOverlay();
}

// Turntable: yaw about camera.up, pitch about the view's right axis, the eye kept off the poles.
// Dragging right turns the scene right (the eye goes left); dragging down shows more of its top.
function orbit(dx, dy) {
  const c = editableCamera();
  if (!c) return;
  const up = normalize(c.up);
  let offset = rotate(sub(c.eye, c.target), up, -dx * ORBIT_PER_PIXEL);
  const polar = Math.acos(clamp(dot(offset, up) / length(offset), -1, 1));
  const next = clamp(polar - dy * ORBIT_PER_PIXEL, POLE, Math.PI - POLE);
  offset = rotate(offset, rightAxis(offset, up), next - polar);
  setCamera({ ...c, eye: add(c.target, offset) });
}

// Pan in the view plane so the point at the target's depth follows the pointer: the image's
// height spans 2 · distance · tan(yfov / 2) there.
function pan(dx, dy) {
  const c = editableCamera();
  if (!c) return;
  const offset = sub(c.eye, c.target);
  const right = rightAxis(offset, normalize(c.up));
  const screenUp = cross(right, normalize(scale(offset, -1)));
  const perPixel = (2 * length(offset) * Math.tan(c.yfov / 2)) / (lastFrame?.height || overlay.height);
  const move = add(scale(right, -dx * perPixel), scale(screenUp, dy * perPixel));
  setCamera({ ...c, eye: add(c.eye, move), target: add(c.target, move) });
}

// Zoom moves the eye toward the target by a factor, so it never reaches or passes it.
function zoom(pixels) {
  const c = editableCamera();
  if (!c) return;
  const offset = scale(sub(c.eye, c.target), Math.exp(pixels * ZOOM_PER_PIXEL));
  setCamera({ ...c, eye: add(c.target, offset) });
}

function onWheel(event) {
  event.preventDefault();
  if (!state || !lastFrame) return;
  // deltaMode 1 counts lines, 2 pages: roughly in pixels.
  const pixels = event.deltaY * (event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1);
  zoom(pixels);
  pump();
}

// ---------------------------------------------------------------- wiring

function onKeyDown(event) {
  if (!(event.ctrlKey || event.metaKey) || event.altKey) return;
  const key = event.key.toLowerCase();
  if (key === 'z' && !event.shiftKey) undo();
  else if ((key === 'z' && event.shiftKey) || key === 'y') redo();
  else if (key === 's') save();
  else return;
  event.preventDefault();
}

function wire() {
  overlay.addEventListener('pointerdown', onPointerDown);
  overlay.addEventListener('pointermove', onPointerMove);
  overlay.addEventListener('pointerup', onPointerUp);
  overlay.addEventListener('pointercancel', onPointerCancel);
  overlay.addEventListener('lostpointercapture', onPointerCancel);
  overlay.addEventListener('pointerleave', onPointerLeave);
  overlay.addEventListener('wheel', onWheel, { passive: false });
  overlay.addEventListener('contextmenu', (event) => event.preventDefault());
  window.addEventListener('keydown', onKeyDown);

  $('brush').addEventListener('change', showBrushFields);
  $('light-gizmo').addEventListener('pointerdown', onGizmoDown);
  $('light-gizmo').addEventListener('pointermove', onGizmoMove);
  $('light-gizmo').addEventListener('pointerup', onGizmoUp);
  $('light-gizmo').addEventListener('pointercancel', () => {
    gizmoDrag = null;
    drawGizmo();
  });
  $('gizmo-behind').addEventListener('change', () => drawGizmo());
  $('light').addEventListener('change', () => drawGizmo());
  $('expression').addEventListener('change', showWeight);
  $('weight').addEventListener('input', () => {
    weightDragging = true;
    $('weight-value').textContent = Number($('weight').value).toFixed(2);
  });
  $('weight').addEventListener('change', sendWeight);
  for (const id of ['radius', 'band', 'strength']) {
    $(id).addEventListener('input', () => {
      showLengths();
      pump(); // a new radius re-picks the brush circle
    });
  }
  $('frame').addEventListener('input', () => {
    setPlaying(false);
    showFrameLabel();
    pump();
  });
  $('keyframes').addEventListener('click', (event) => {
    const tick = event.target.closest('.keyframe');
    if (!tick || !state) return;
    setPlaying(false);
    setFrame(Number(tick.dataset.frame));
    pump();
  });
  $('view-mode').addEventListener('change', () => {
    showViewMode();
    pump();
  });
  $('play').addEventListener('click', () => {
    setPlaying(!playing);
    pump();
  });
  $('reset-view').addEventListener('click', () => {
    setCamera(null);
    pump();
  });
  $('use-view').addEventListener('click', useView);
  $('undo').addEventListener('click', undo);
  $('redo').addEventListener('click', redo);
  $('save').addEventListener('click', save);
  $('export').addEventListener('click', exportScene);
}

// The WebSocket is at ws beside the page (/TOKEN/ws): relative, so the token comes along.
function connect() {
  const url = new URL('ws', location.href);
  url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
  socket = new WebSocket(url);
  socket.binaryType = 'arraybuffer';
  socket.addEventListener('open', () => {
    connected = true;
    status('connected');
    request('hello');
  });
  socket.addEventListener('message', onMessage);
  socket.addEventListener('close', onClose);
}

resizeCanvases(view.width, view.height);
showBrushFields();
showLengths();
wire();
connect();
