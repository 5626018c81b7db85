// locshade-paint's page. The engine (the locshade-paint server) owns the scene,
// the strokes and the shading, and renders every frame; this page shows the
// frames it sends 1:1, turns the mouse into strokes, picks and camera moves,
// and lists what the session holds. It owns no shading logic. Everything goes
// through one WebSocket in the messages of docs/painter-protocol.md (version 2),
// so what the page does, any other client can do.
//
// This module wires the parts: the protocol client (client.js), the stage with
// its renders (stage.js), the stroke capture on the overlay (stroke.js), the
// camera controls (orbit.js), the light gizmo (gizmo.js) and the panels (brush.js,
// expressions.js, session.js, timeline.js). What they share is `page` below;
// everything else a part keeps to itself.
import { createBrushPanel } from './brush.js';
import { createClient, decodeFrame } from './client.js';
import { createExpressionPanel } from './expressions.js';
import { createGizmo } from './gizmo.js';
import { createOrbitControls } from './orbit.js';
import { createSessionPanel } from './session.js';
import { createStage } from './stage.js';
import { createStrokeCapture } from './stroke.js';
import { createTimeline } from './timeline.js';

const $ = (id) => document.getElementById(id);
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
  viewScale: 1,  // the frame's scale on screen (stage.js: fitted to the stage, never above 1)
  // The frame decoder the page uses, for clients of the page's origin (bench/paint-bench.mjs).
  decodeFrame,
};
window.locshadePaint = hook;

// What the parts share. state: the last `state` message (null before the first);
// lastFrame: the `frame` message of the pixels shown; camera: the page's camera (null is
// the shot's camera).
const page = { $, hook, state: null, lastFrame: null, camera: null };
const overlay = $('overlay');

const client = createClient({
  handlers: { state: onState, pick: onPick, applied: onApplied, saved: onSaved, exported: onExported, error: onError },
  frame: onFrame,
  error: (text) => panel.showError(text),
  open() {
    panel.status('connected');
    client.request('hello');
  },
  close: onClose,
  after: pump,
});
const stage = createStage(page, { client, view: $('view'), overlay, frame: () => timeline.frame(), stage: $('stage') });
const timeline = createTimeline(page, { client, isCurrent: () => stage.isCurrent(), pump });
const panel = createSessionPanel(page, { client });
const expressions = createExpressionPanel(page, {
  onWeight: (expression, weight) => stage.change('set-expression', { expression, frame: timeline.frame(), weight }),
});
const brush = createBrushPanel(page, { expression: expressions.value });
const orbit = createOrbitControls(page, {
  onChange() {
    panel.showUseView();
    capture.clearOutline();
  },
});
const capture = createStrokeCapture(page, {
  overlay,
  client,
  stage,
  orbit,
  radius: brush.radius,
  startStroke(frame) {
    timeline.setPlaying(false);
    timeline.setFrame(frame);
  },
  onStroke: sendPaint,
  pump,
});
const gizmo = createGizmo(page, {
  canvas: $('light-gizmo'),
  canPaint: stage.canPaint,
  onSet: (light, direction) => stage.change('set-light', { light, frame: timeline.frame(), direction }),
});

// Everything that waits for a reply (playback, the coalesced render, the hover pick) is
// moved on from here, after each message and each input.
function pump() {
  timeline.step();
  stage.requestRender();
  capture.sendPick();
}

function showSession() {
  panel.show();
  timeline.show();
}

function showViewMode() {
  const off = stage.viewMode() === 'before-after';
  $('view-note').hidden = !off;
  // The offset view's colour scale (shaders/toon.frag, heat()): shown with that view only.
  $('offset-scale').hidden = stage.viewMode() !== 'offset';
  overlay.classList.toggle('no-paint', off);
  capture.clearOutline();
}

// The first state: controls sized for the scene and the session.
function setUp(state) {
  brush.setUp(state);
  $('scene').textContent = `${state.scene} · ${state.width} × ${state.height} · ${state.frame_count} frame${state.frame_count === 1 ? '' : 's'} at ${state.fps} fps · ${state.lights} light${state.lights === 1 ? '' : 's'}`;
  const checks = state.validation_messages ? ` (${state.validation_messages} validation messages)` : '';
  panel.status(`connected${checks}`);
  stage.resize(state.width, state.height);
  showViewMode();
  expressions.show();
}

// ---------------------------------------------------------------- replies

function onState(message, record) {
  const first = page.state === null;
  page.state = message;
  hook.state = message;
  if (first) setUp(message);
  showSession();
  if (record && CHANGES.has(record.type)) panel.clearError();
}

function onFrame(message, pixels, record) {
  stage.show(message, pixels);
  gizmo.draw();
  expressions.showWeight();
  if (record) {
    panel.showShown(record);
    if (panel.errorRequest() === record.type || CHANGES.has(record.type)) panel.clearError();
  }
  capture.draw();
}

function onPick(message) {
  if (panel.errorRequest() === 'pick') panel.clearError();
  capture.onPick(message);
}

function onApplied(message, record) {
  hook.lastApplied = message;
  panel.clearError();
  if (record) panel.showApplied(record, message);
}

function onSaved(message) {
  hook.lastSaved = message;
  panel.clearError();
  const { state } = page;
  const count = Number.isInteger(message.strokes) ? message.strokes : state ? state.strokes.length : 0;
  panel.status(`saved ${count} ${count === 1 ? 'stroke' : 'strokes'} to ${message.path}`, `${message.bytes} bytes`);
  // What is on disk is now what is applied (a `state` saying so may follow, or not).
  if (state) {
    state.saved = true;
    showSession();
  }
}

function onExported(message) {
  panel.clearError();
  panel.status(`exported the edited scene to ${message.path}`, `${message.bytes} bytes`);
}

function onError(message) {
  hook.lastError = message;
  panel.showError(message.message, message.request ?? null);
}

function onClose(event) {
  timeline.setPlaying(false);
  capture.cancel();
  panel.status('disconnected', `the WebSocket closed (code ${event.code}${event.reason ? `: ${event.reason}` : ''}); reload the page once locshade-paint runs again`);
  // 1009: a message was over the server's 4 MiB limit.
  if (event.code === 1009) panel.showError('the server closed the connection: a message was over its 4 MiB limit');
  if (page.state) showSession();
}

// ---------------------------------------------------------------- requests

// The stroke goes with the frame and camera it was painted on, and renders them.
function sendPaint({ frame, camera, points }) {
  const render = { frame, view: stage.viewMode(), camera };
  stage.send('paint', { frame, camera, points, stroke: brush.strokeFields() }, render);
}

const undo = () => page.state?.can_undo && stage.change('undo');
const redo = () => page.state?.can_redo && stage.change('redo');
const save = () => panel.needsOption(page.state?.log, '--log PATH', 'save the stroke log') && client.request('save');
const exportScene = () => panel.needsOption(page.state?.export, '--export PATH', 'export the edited scene') && client.request('export');
const useView = () => page.camera && stage.change('set-camera', { camera: page.camera });

window.addEventListener('keydown', (event) => {
  if (!(event.ctrlKey || event.metaKey) || event.altKey) return;
  const key = event.key.toLowerCase();
  if (key === 'z' && !event.shiftKey) undo();
  else if ((key === 'z' && event.shiftKey) || key === 'y') redo();
  else if (key === 's') save();
  else return;
  event.preventDefault();
});
// A new radius re-picks the brush circle.
$('radius').addEventListener('input', pump);
$('view-mode').addEventListener('change', () => {
  showViewMode();
  pump();
});
$('reset-view').addEventListener('click', () => {
  orbit.reset();
  pump();
});
$('use-view').addEventListener('click', useView);
$('undo').addEventListener('click', undo);
$('redo').addEventListener('click', redo);
$('save').addEventListener('click', save);
$('export').addEventListener('click', exportScene);

stage.resize(overlay.width, overlay.height);
client.connect();
