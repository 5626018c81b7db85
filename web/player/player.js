// The player page: opens a locshade export (file picker, drag and drop, or
// ?src= on this page's own origin), plays it with a timeline, and shades it
// as the engine does (web/common/locshade-shot.js).
import * as THREE from 'three';
import { capturePixels, toBase64 } from '../common/capture.js';
import { loadShot } from '../common/locshade-shot.js';
import { VIEW_TOON } from '../common/toon-shader.js';

const $ = (id) => document.getElementById(id);
const canvas = $('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, alpha: true });
let shot = null;
let frame = 0;
let playing = false;
let last = 0;
let view = VIEW_TOON;

function status(text, error = false) {
  $('status').textContent = text;
  $('status').classList.toggle('error', error);
}

// The canvas keeps the export's aspect (its camera was resolved for it).
function resize() {
  if (!shot) return;
  const box = $('stage').getBoundingClientRect();
  const width = Math.max(1, Math.min(box.width - 32, (window.innerHeight - 128) * shot.aspect));
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(Math.round(width), Math.round(width / shot.aspect));
  draw();
}

function draw() {
  if (!shot) return;
  shot.setFrame(frame);
  shot.render(renderer, view);
  $('timeline').value = String(frame);
  $('frame').textContent = `frame ${frame.toFixed(playing ? 0 : 2).replace(/\.00$/, '')} / ${shot.frameCount - 1}`;
}

function tick(now) {
  if (!playing || !shot) return;
  const dt = last ? (now - last) / 1000 : 0;
  last = now;
  const end = shot.frameCount - 1;
  frame = end > 0 ? (frame + dt * shot.fps) % end : 0;
  draw();
  requestAnimationFrame(tick);
}

function setPlaying(on) {
  playing = on && shot !== null && shot.frameCount > 1;
  $('play').textContent = playing ? '❚❚' : '▶';
  $('play').setAttribute('aria-label', playing ? 'pause' : 'play');
  last = 0;
  if (playing) requestAnimationFrame(tick);
}

async function open(buffer, name) {
  status(`loading ${name} …`);
  setPlaying(false);
  const next = await loadShot(buffer, name, { maxTextureSize: renderer.capabilities.maxTextureSize });
  shot?.dispose();
  shot = next;
  frame = 0;
  const m = shot.meta;
  $('timeline').max = String(shot.frameCount - 1);
  $('keys').replaceChildren(...m.keyframes.map((k) => Object.assign(document.createElement('option'), { value: String(k) })));
  $('controls').hidden = false;
  status(`${name}: ${shot.frameCount} frame(s) at ${m.fps} fps, keyframes ${m.keyframes.join(', ') || 'none'}, ${m.lights.length} light(s)`);
  resize();
  return shot;
}

async function openSafely(load, name) {
  try {
    return await open(await load(), name);
  } catch (error) {
    status(error.message, true);
    throw error;
  }
}

// ?src= names a file on this page's own origin (a relative path or a URL).
function openSource(src) {
  const url = new URL(src, location.href);
  if (url.origin !== location.origin) {
    status(`?src=${src}: only files served with this page can be opened (${location.origin})`, true);
    return Promise.reject(new Error('cross-origin src'));
  }
  return openSafely(async () => {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`?src=${src}: HTTP ${response.status} ${response.statusText}`);
    return response.arrayBuffer();
  }, url.pathname.split('/').pop());
}

$('file').addEventListener('change', () => {
  const file = $('file').files[0];
  if (file) openSafely(() => file.arrayBuffer(), file.name).catch(() => {});
});
$('stage').addEventListener('dragover', (e) => {
  e.preventDefault();
  $('drop').hidden = false;
});
$('drop').addEventListener('dragleave', () => ($('drop').hidden = true));
$('stage').addEventListener('drop', (e) => {
  e.preventDefault();
  $('drop').hidden = true;
  const file = e.dataTransfer.files[0];
  if (file) openSafely(() => file.arrayBuffer(), file.name).catch(() => {});
});
$('play').addEventListener('click', () => setPlaying(!playing));
$('timeline').addEventListener('input', () => {
  setPlaying(false);
  frame = Number($('timeline').value);
  draw();
});
$('mode').addEventListener('change', () => {
  view = Number($('mode').value);
  draw();
});
window.addEventListener('resize', resize);

const src = new URLSearchParams(location.search).get('src');
const loaded = src ? openSource(src) : Promise.resolve(null);

// For tests (tests/web/browser-test.mjs): the loaded shot, and frames at an
// exact size as base64 RGBA, top row first.
window.locshadePlayer = {
  loaded: loaded.then(() => true),
  info: () => shot && { frameCount: shot.frameCount, keyframes: shot.meta.keyframes, columns: shot.meta.columns.length, attributes: shot.attributeCounts(), offsetNames: shot.offsetAttributeNames(), maxVertexAttribs: renderer.getContext().getParameter(renderer.getContext().MAX_VERTEX_ATTRIBS), deltas: shot.draws.filter((d) => d.offsets?.deltas.length).map((d) => d.offsets.deltas) },
  capture: (f, v, width, height) => toBase64(capturePixels(renderer, shot, f, v, width, height)),
};
