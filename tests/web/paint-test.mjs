// locshade-paint in headless Chromium (Debian's, driven by playwright-core):
// the server on LeePerrySmith with an empty log, under the validation layer.
//  1. protocol: bad HTTP requests (token, Host, Origin, paths, methods, sizes,
//     a WebSocket without the token) and bad WebSocket messages each get a
//     clear refusal while the server goes on serving;
//  2. the page: dark brush dragged across the cheek changes pixels there and
//     none far from it; Ctrl+Z gives the frame before byte for byte, Ctrl+Shift+Z
//     the one after; Ctrl+S writes the log; locshade-replay renders that log to
//     the page's frame byte for byte; a drag off the mesh shows the session's
//     error and leaves the frame as it was; a stroke on another frame makes a
//     second keyframe; the brush panel is built from state.brushes (each brush
//     shows its own fields). The server must report no validation message.
// Usage: node tests/web/paint-test.mjs --paint BIN --replay BIN --out DIR [--images DIR]
import { spawn, spawnSync } from 'node:child_process';
import { mkdirSync, readFileSync, rmSync, existsSync, writeFileSync } from 'node:fs';
import http from 'node:http';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_FLAGS, CHROMIUM_PATH } from './chromium.mjs';
import { decodePng } from './png.mjs';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const SCENE = join(ROOT, 'assets/LeePerrySmith/LeePerrySmith.glb');
const [W, H] = [960, 540];

function parseArgs(argv) {
  const args = {};
  for (let i = 0; i < argv.length; i += 2) {
    if (!['--paint', '--replay', '--out', '--images'].includes(argv[i]) || argv[i + 1] === undefined) {
      throw new Error(`usage: paint-test.mjs --paint BIN --replay BIN --out DIR [--images DIR] (got ${argv[i]})`);
    }
    args[argv[i].slice(2)] = argv[i + 1];
  }
  if (!args.paint || !args.replay || !args.out) throw new Error('paint-test.mjs: --paint, --replay and --out are required');
  return args;
}

let failures = 0;
function check(ok, what) {
  console.log(`paint-test: ${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

// Starts locshade-paint and resolves with its URL once it prints it.
export function startPaint(bin, argv, env = {}) {
  return new Promise((resolve, reject) => {
    const child = spawn(bin, argv, { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/open (http:\/\/\S+) in a browser/);
      if (m) resolve({ child, url: m[1], stderr: () => err });
    });
    child.stderr.on('data', (d) => { err += d; });
    child.on('exit', (code) => reject(new Error(`locshade-paint exited (${code}) before printing its URL:\n${err}`)));
  });
}

// One raw HTTP request with exactly the headers given (Host included).
function rawRequest(url, { method = 'GET', path, headers = {}, body } = {}) {
  const u = new URL(url);
  return new Promise((resolve) => {
    const req = http.request({ host: u.hostname, port: u.port, method, path, headers, setHost: false }, (res) => {
      let text = '';
      res.on('data', (d) => { text += d; });
      res.on('end', () => resolve({ status: res.statusCode, text }));
    });
    req.on('upgrade', (res, socket) => { socket.destroy(); resolve({ status: 101, text: '' }); });
    req.on('error', (e) => resolve({ status: 0, text: String(e) }));
    if (body) req.write(body);
    req.end();
  });
}

async function protocolChecks(url, page) {
  const u = new URL(url);
  const host = u.host;
  const token = u.pathname.split('/')[1];
  const base = `/${token}/`;
  const ws = { Connection: 'Upgrade', Upgrade: 'websocket', 'Sec-WebSocket-Version': '13', 'Sec-WebSocket-Key': 'dGhlIHNhbXBsZSBub25jZQ==' };
  const cases = [
    ['the page with the token', { path: base, headers: { Host: host } }, 200],
    ['a wrong token', { path: `/${'0'.repeat(32)}/`, headers: { Host: host } }, 403],
    ['no token', { path: '/', headers: { Host: host } }, 403],
    ['no token, a file name', { path: '/paint.js', headers: { Host: host } }, 403],
    ['a foreign Host (DNS rebinding)', { path: base, headers: { Host: `evil.example:${u.port}` } }, 403],
    ['no Host', { path: base, headers: {} }, 403],
    ['a foreign Origin', { path: base, headers: { Host: host, Origin: 'http://evil.example' } }, 403],
    ['a path with ..', { path: `${base}../../etc/passwd`, headers: { Host: host } }, 404],
    ['an encoded ..', { path: `${base}%2e%2e/%2e%2e/etc/passwd`, headers: { Host: host } }, 404],
    ['a file outside the table', { path: `${base}CMakeLists.txt`, headers: { Host: host } }, 404],
    ['POST', { method: 'POST', path: base, headers: { Host: host, 'Content-Length': '2' }, body: '{}' }, 413],
    ['a huge body', { method: 'PUT', path: base, headers: { Host: host, 'Content-Length': String(64 << 20) } }, 413],
    ['huge headers', { path: base, headers: { Host: host, 'X-Pad': 'x'.repeat(20000) } }, 431],
    ['a WebSocket without the token', { path: '/ws', headers: { Host: host, Origin: `http://${host}`, ...ws } }, 403],
    ['a WebSocket with a foreign Origin', { path: `${base}ws`, headers: { Host: host, Origin: 'http://evil.example', ...ws } }, 403],
    ['a WebSocket with the token', { path: `${base}ws`, headers: { Host: host, Origin: `http://${host}`, ...ws } }, 101],
  ];
  for (const [what, request, status] of cases) {
    const r = await rawRequest(url, request);
    check(r.status === status, `HTTP: ${what}: ${r.status}${r.text ? ` "${r.text.trim().replace(/\s+/g, ' ').slice(0, 70)}"` : ''} (want ${status})`);
  }
  // Bad messages on a WebSocket of the page's own origin.
  const replies = await page.evaluate(async () => {
    const messages = [
      ['malformed JSON', '{"type":"render",'],
      ['not an object', '[]'],
      ['an unknown type', '{"type":"explode"}'],
      ['an unknown field', '{"type":"render","frame":0,"colour":"red"}'],
      ['a stroke with NaN', '{"type":"apply","stroke":{"frame":0,"brush":"dark","radius":NaN,"samples":[{"vertex":1}]}}'],
      ['a stroke with a string NaN', '{"type":"apply","stroke":{"frame":0,"brush":"dark","radius":"NaN","samples":[{"vertex":1}]}}'],
      ['an undo with nothing to undo', '{"type":"undo"}'],
      ['a redo with nothing to redo', '{"type":"redo"}'],
      ['a frame out of range', '{"type":"render","frame":100000}'],
      ['a point off the image', '{"type":"paint","frame":0,"points":[[0.5,"x"]],"stroke":{"brush":"dark","radius":0.2}}'],
    ];
    const socket = new WebSocket(new URL('ws', location.href).href.replace(/^http/, 'ws'));
    await new Promise((resolve) => { socket.onopen = resolve; });
    const out = [];
    for (const [what, text] of messages) {
      const reply = await new Promise((resolve) => { socket.onmessage = (e) => resolve(e.data); socket.send(text); });
      out.push([what, JSON.parse(reply)]);
    }
    // A binary message, then one over the 4 MiB cap: the server closes with 1009.
    const binary = await new Promise((resolve) => { socket.onmessage = (e) => resolve(JSON.parse(e.data)); socket.send(new Uint8Array([1, 2, 3])); });
    out.push(['a binary message', binary]);
    const closed = await new Promise((resolve) => {
      socket.onclose = (e) => resolve(e.code);
      socket.send(`{"type":"hello","pad":"${'x'.repeat(5 << 20)}"}`);
    });
    out.push(['a 5 MiB message', { type: 'close', message: `closed with code ${closed}`, code: closed }]);
    return out;
  });
  for (const [what, reply] of replies) {
    const ok = what === 'a 5 MiB message' ? reply.code === 1009 : reply.type === 'error' && reply.message.length > 10;
    check(ok, `WebSocket: ${what}: ${reply.type} "${reply.message}"`);
  }
  const after = await rawRequest(url, { path: `${base}paint.css`, headers: { Host: host } });
  check(after.status === 200, 'the server still serves after every refusal');
}

// The brush panel is built from the session's table (state.brushes): the brush list is
// its brushes, each brush shows exactly its own fields (intensity: magnitude, not band),
// and the controls take the table's ranges.
async function brushFieldChecks(page) {
  const brushes = await page.evaluate(() => window.locshadePaint.state.brushes);
  const options = await page.locator('#brush option').evaluateAll((list) => list.map((o) => o.value));
  check(options.join(',') === brushes.map((b) => b.name).join(',') && options.length === 4, `the brush list is state.brushes (${options})`);
  for (const brush of brushes) {
    await page.selectOption('#brush', brush.name);
    const shown = await page.locator('#brush-fields .field').evaluateAll((fields) => fields.filter((f) => !f.hidden).map((f) => f.querySelector('input').id));
    const want = brush.fields.map((f) => f.name);
    check(shown.join(',') === want.join(','), `the ${brush.name} brush shows its fields of state.brushes: [${shown}] (want [${want}])`);
  }
  await page.selectOption('#brush', 'intensity');
  const intensity = { magnitude: await page.locator('#magnitude').isVisible(), band: await page.locator('#band').isVisible(), refine: await page.locator('#refine').isVisible() };
  check(intensity.magnitude && !intensity.band && !intensity.refine, `the intensity brush shows magnitude and not band or refine (${JSON.stringify(intensity)})`);
  const iterations = brushes.find((b) => b.name === 'smooth').fields.find((f) => f.name === 'iterations');
  const input = await page.locator('#iterations').evaluate((e) => ({ type: e.type, min: e.min, max: e.max, value: e.value }));
  check(input.type === 'number' && input.min === String(iterations.min) && input.max === String(iterations.max) && input.value === String(iterations.default),
    `iterations takes the table's range and default (${JSON.stringify(input)}, rule [${iterations.min}, ${iterations.max}] default ${iterations.default})`);
}

const pixels = (page) => page.evaluate(() => {
  const c = document.getElementById('view');
  const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let s = '';
  for (let i = 0; i < data.length; i += 8192) s += String.fromCharCode.apply(null, data.subarray(i, i + 8192));
  return btoa(s);
}).then((b64) => Buffer.from(b64, 'base64'));

async function waitFrames(page, count) {
  await page.waitForFunction((n) => window.locshadePaint.framesShown >= n, count, { timeout: 60000 });
}
const framesShown = (page) => page.evaluate(() => window.locshadePaint.framesShown);

// Pixels that differ, inside and outside a box around the stroke.
function diffCounts(a, b, box) {
  let inside = 0;
  let outside = 0;
  for (let y = 0; y < H; y += 1) {
    for (let x = 0; x < W; x += 1) {
      const i = 4 * (y * W + x);
      if (a[i] === b[i] && a[i + 1] === b[i + 1] && a[i + 2] === b[i + 2] && a[i + 3] === b[i + 3]) continue;
      if (x >= box.x0 && x <= box.x1 && y >= box.y0 && y <= box.y1) inside += 1; else outside += 1;
    }
  }
  return { inside, outside };
}

async function drag(page, from, to, steps = 12) {
  const box = await page.locator('#overlay').boundingBox();
  await page.mouse.move(box.x + from[0], box.y + from[1]);
  await page.mouse.down();
  for (let i = 1; i <= steps; i += 1) {
    await page.mouse.move(box.x + from[0] + ((to[0] - from[0]) * i) / steps, box.y + from[1] + ((to[1] - from[1]) * i) / steps);
  }
  await page.mouse.up();
}

// In a 1440 x 900 window the 960-pixel frame does not fit beside the panels: it is shown scaled
// down, whole, and a drag maps through the same scale (the same cheek, the same pixels change).
async function smallWindowChecks(page, cheek, after) {
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.waitForFunction(() => window.locshadePaint.viewScale < 1, null, { timeout: 10000 });
  const view = await page.locator('#view').boundingBox();
  const panel = await page.locator('#strokes-panel').boundingBox();
  const scale = await page.evaluate(() => window.locshadePaint.viewScale);
  check(view.x + view.width <= panel.x + 0.5 && Math.abs(view.width - W * scale) < 1,
    `1440 x 900: the frame is shown whole at ${scale.toFixed(3)} (${view.width.toFixed(0)} px wide, ending at ${(view.x + view.width).toFixed(0)}, the strokes panel at ${panel.x.toFixed(0)})`);
  check(Buffer.compare(await pixels(page), after) === 0, '1440 x 900: the canvas still holds the frame\'s pixels, byte for byte');
  const n = await framesShown(page);
  const scaled = (p) => [p[0] * scale, p[1] * scale];
  await drag(page, scaled(cheek.from), scaled(cheek.to));
  await waitFrames(page, n + 1);
  const twice = await pixels(page);
  const d = diffCounts(after, twice, { x0: 360, x1: 530, y0: 160, y1: 300 });
  check(d.inside > 0 && d.outside === 0, `1440 x 900: a drag on the scaled frame paints the same cheek (${d.inside} pixels changed there, ${d.outside} elsewhere)`);
  const m = await framesShown(page);
  await page.keyboard.press('Control+z');
  await waitFrames(page, m + 1);
  await page.setViewportSize({ width: 1700, height: 1000 });
  await page.waitForFunction(() => window.locshadePaint.viewScale === 1, null, { timeout: 10000 });
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const start = Date.now();
  rmSync(args.out, { recursive: true, force: true });
  mkdirSync(args.out, { recursive: true });
  const logPath = join(args.out, 'painted.json');
  const { child, url, stderr } = await startPaint(args.paint, [SCENE, '--log', logPath, '--export', join(args.out, 'painted.glb'), '--size', `${W}x${H}`, '--validation', 'core']);
  const browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: CHROMIUM_FLAGS });
  try {
    const playwrightVersion = JSON.parse(readFileSync(join(ROOT, 'tests/web/node_modules/playwright-core/package.json'))).version;
    console.log(`paint-test: Chromium ${browser.version()}, playwright-core ${playwrightVersion}`);
    const page = await browser.newPage({ viewport: { width: 1700, height: 1000 } });
    page.on('pageerror', (e) => check(false, `no page error: ${e.message}`));
    await page.goto(url);
    await waitFrames(page, 1);
    check(true, `first frame shown ${Date.now() - start} ms after start (server start included)`);

    await protocolChecks(url, page);
    await brushFieldChecks(page);

    const before = await pixels(page);
    // Dark brush, radius 0.012 of the diagonal (the sample logs' size), across the cheek.
    await page.selectOption('#brush', 'dark');
    await page.evaluate(() => {
      const r = document.getElementById('radius');
      r.value = String(0.012 * window.locshadePaint.state.diagonal);
      r.dispatchEvent(new Event('input', { bubbles: true }));
    });
    const cheek = { from: [425, 228], to: [458, 232] };
    let n = await framesShown(page);
    await drag(page, cheek.from, cheek.to);
    await page.waitForFunction(() => window.locshadePaint.lastApplied !== null, null, { timeout: 60000 });
    await waitFrames(page, n + 1);
    const applied = await page.evaluate(() => window.locshadePaint.lastApplied);
    const after = await pixels(page);
    const d = diffCounts(before, after, { x0: 360, x1: 530, y0: 160, y1: 300 });
    check(applied.stroke.brush === 'dark' && 'triangle' in applied.stroke.samples[0], `the stroke is recorded as triangle samples on "${applied.stroke.target}" (${applied.stroke.samples.length} samples, |D| ${applied.record.d_vertices})`);
    check(d.inside > 20 && d.outside === 0, `pixels changed near the cheek (${d.inside}) and nowhere far from it (${d.outside})`);
    const listed = await page.locator('#strokes li').count();
    check(listed === 1, `the stroke list shows the stroke (${listed})`);
    const latency = await page.evaluate(() => window.locshadePaint.latency);
    check(latency.applied > 0 && latency.shown >= latency.applied, `latency readout: applied ${latency.applied?.toFixed(1)} ms, shown ${latency.shown?.toFixed(1)} ms (${await page.locator('#latency').textContent()})`);

    n = await framesShown(page);
    await page.keyboard.press('Control+z');
    await waitFrames(page, n + 1);
    check(Buffer.compare(await pixels(page), before) === 0, 'Ctrl+Z: the frame before the stroke, byte for byte');
    n = await framesShown(page);
    await page.keyboard.press('Control+Shift+z');
    await waitFrames(page, n + 1);
    check(Buffer.compare(await pixels(page), after) === 0, 'Ctrl+Shift+Z: the frame after the stroke, byte for byte');

    await smallWindowChecks(page, cheek, after);
    for (const [mode, shown] of [['offset', true], ['toon', false]]) {
      const k = await framesShown(page);
      await page.selectOption('#view-mode', mode);
      await waitFrames(page, k + 1);
      check((await page.locator('#offset-scale').isVisible()) === shown, `the offset view's colour scale is ${shown ? 'shown' : 'hidden'} in the ${mode} view`);
    }

    await page.keyboard.press('Control+s');
    await page.waitForFunction(() => window.locshadePaint.lastSaved !== null, null, { timeout: 30000 });
    check(existsSync(logPath), `Ctrl+S wrote ${logPath}`);
    const replayOut = join(args.out, 'replay');
    const replay = spawnSync(args.replay, [logPath, SCENE, '--out', replayOut, '--size', `${W}x${H}`, '--frames', '0'], { encoding: 'utf8' });
    check(replay.status === 0, `locshade-replay on the saved log (${replay.status}${replay.status ? `: ${replay.stderr.trim()}` : ''})`);
    if (replay.status === 0) {
      const png = decodePng(readFileSync(join(replayOut, 'frame.0000.png')), 'frame.0000.png');
      check(png.width === W && Buffer.compare(Buffer.from(png.rgba), after) === 0, "locshade-replay's frame 0 of the saved log equals the page's frame byte for byte");
    }

    // A drag off the mesh: the session's error, the frame unchanged.
    n = await framesShown(page);
    await drag(page, [20, 20], [80, 30]);
    await page.waitForFunction(() => window.locshadePaint.lastError !== null, null, { timeout: 30000 });
    const error = await page.locator('#error').textContent();
    check(error.includes('points lands on a surface'), `a drag off the mesh is refused: "${error}"`);
    check(Buffer.compare(await pixels(page), after) === 0 && (await framesShown(page)) === n, 'and the frame is unchanged');

    // Another frame: a second keyframe.
    await page.evaluate(() => {
      const f = document.getElementById('frame');
      f.value = '12';
      f.dispatchEvent(new Event('input', { bubbles: true }));
      f.dispatchEvent(new Event('change', { bubbles: true }));
    });
    await page.waitForFunction(() => window.locshadePaint.lastFrame.frame === 12, null, { timeout: 30000 });
    n = await framesShown(page);
    await drag(page, [440, 200], [470, 205]);
    await page.waitForFunction(() => window.locshadePaint.state.keyframes.length === 2, null, { timeout: 60000 });
    await waitFrames(page, n + 1);
    const keyframes = await page.evaluate(() => window.locshadePaint.state.keyframes);
    const markers = await page.locator('#keyframes .keyframe').count();
    check(keyframes.join(',') === '0,12' && markers === 2, `painting on frame 12 adds a keyframe: [${keyframes}] with ${markers} markers`);

    // The light gizmo: with the strokes undone, a drag sets the light's direction at
    // frame 12 (a key of the log's light); a stroke keyed to the light then makes a light key.
    for (let i = 0; i < 2; i += 1) {
      n = await framesShown(page);
      await page.keyboard.press('Control+z');
      await waitFrames(page, n + 1);
    }
    const lightBefore = await page.evaluate(() => window.locshadePaint.lastFrame.light_directions[0]);
    const gizmo = await page.locator('#light-gizmo').boundingBox();
    const dot = await page.evaluate(() => {
      const c = window.locshadePaint.lastFrame.camera;
      const d = window.locshadePaint.lastFrame.light_directions[0];
      const sub = (a, b) => a.map((x, i) => x - b[i]);
      const norm = (v) => v.map((x) => x / Math.hypot(...v));
      const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
      const f = norm(sub(c.target, c.eye));
      const r = norm(cross(f, c.up));
      const u = cross(r, f);
      const from = d.map((x) => -x);
      return [from[0] * r[0] + from[1] * r[1] + from[2] * r[2], from[0] * u[0] + from[1] * u[1] + from[2] * u[2]];
    });
    const half = gizmo.width / 2;
    const at = [gizmo.x + half + dot[0] * (half - 6), gizmo.y + half - dot[1] * (half - 6)];
    n = await framesShown(page);
    await page.mouse.move(at[0], at[1]);
    await page.mouse.down();
    await page.mouse.move(at[0] - 12, at[1] + 8, { steps: 4 });
    await page.mouse.up();
    await waitFrames(page, n + 1);
    const lightAfter = await page.evaluate(() => window.locshadePaint.lastFrame.light_directions[0]);
    const turned = Math.acos(Math.min(1, lightBefore.reduce((a, x, i) => a + x * lightAfter[i], 0) / Math.hypot(...lightBefore) / Math.hypot(...lightAfter)));
    check(turned > 0.01 && turned < 0.5, `the light gizmo turns the light at frame 12 by ${turned.toFixed(3)} rad`);
    await page.selectOption('#key', 'light');
    n = await framesShown(page);
    await drag(page, [440, 200], [470, 205]);
    await page.waitForFunction(() => (window.locshadePaint.state.light_keys ?? []).length === 1, null, { timeout: 60000 });
    await waitFrames(page, n + 1);
    const keyed = await page.evaluate(() => window.locshadePaint.lastApplied);
    const lightMarkers = await page.locator('#keyframes .light-key').count();
    check(keyed.record.key === 'light' && keyed.stroke.key === 'light' && lightMarkers === 1, `a stroke keyed to the light makes a light key (record key "${keyed.record.key}", ${lightMarkers} light-key marker)`);
    check(!(await page.locator('#no-expressions').isHidden()), 'LeePerrySmith has no morph targets: the page says so');

    const state = await page.evaluate(() => window.locshadePaint.state);
    check(state.validation_messages === 0, `no validation message from the server (${state.validation_messages})`);
    if (args.images) {
      mkdirSync(args.images, { recursive: true });
      await page.screenshot({ path: join(args.images, 'paint-page.png') });
      console.log(`paint-test: wrote ${join(args.images, 'paint-page.png')}`);
    }
  } finally {
    await browser.close();
    child.kill('SIGTERM');
  }
  const log = stderr();
  if (log.includes('validation:')) check(false, `validation messages:\n${log}`);
  await expressionChecks(args);
  console.log(`paint-test: ${failures === 0 ? 'passed' : `${failures} check(s) failed`} in ${((Date.now() - start) / 1000).toFixed(1)} s`);
  process.exit(failures === 0 ? 0 : 1);
}

// The expression slider and an expression key, on RobotExpressive: the slider
// sets the Angry weight at frame 12 (a key of the log's expression track), a stroke keyed to
// Angry makes a delta, and with the weight back at 0 the frame is the unedited one byte for
// byte (a delta at weight 0 adds nothing).
async function expressionChecks(args) {
  const scene = join(ROOT, 'assets/RobotExpressive/RobotExpressive.glb');
  const logPath = join(args.out, 'robot.json');
  const sample = JSON.parse(readFileSync(join(ROOT, 'strokes/robot-angry-brow.json'), 'utf8'));
  writeFileSync(logPath, JSON.stringify({ locshade: 1, animation: sample.animation, units: sample.units, camera: sample.camera, lights: sample.lights, strokes: [] }));
  const { child, url, stderr } = await startPaint(args.paint, [scene, '--log', logPath, '--size', `${W}x${H}`, '--validation', 'core']);
  const browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: CHROMIUM_FLAGS });
  try {
    const page = await browser.newPage({ viewport: { width: 1700, height: 1000 } });
    page.on('pageerror', (e) => check(false, `no page error: ${e.message}`));
    await page.goto(url);
    await waitFrames(page, 1);
    const names = await page.evaluate(() => window.locshadePaint.state.expressions);
    check(names.join(',') === 'Angry,Surprised,Sad', `the page offers the scene's morph targets (${names})`);
    await page.evaluate(() => {
      const f = document.getElementById('frame');
      f.value = '12';
      f.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await page.waitForFunction(() => window.locshadePaint.lastFrame.frame === 12, null, { timeout: 30000 });
    const neutral = await pixels(page);
    const setWeight = async (w) => {
      const n = await framesShown(page);
      await page.evaluate((weight) => {
        const slider = document.getElementById('weight');
        slider.value = String(weight);
        slider.dispatchEvent(new Event('input', { bubbles: true }));
        slider.dispatchEvent(new Event('change', { bubbles: true }));
      }, w);
      await waitFrames(page, n + 1);
    };
    await page.selectOption('#expression', 'Angry');
    await setWeight(1);
    const weights = await page.evaluate(() => window.locshadePaint.lastFrame.expression_weights);
    check(weights.Angry === 1, `the weight slider keys Angry to 1 at frame 12 (${JSON.stringify(weights)})`);
    const angry = await pixels(page);
    await page.selectOption('#brush', 'dark');
    await page.selectOption('#key', 'expression');
    await page.evaluate(() => {
      const r = document.getElementById('radius');
      r.value = '0.06';
      r.dispatchEvent(new Event('input', { bubbles: true }));
    });
    let n = await framesShown(page);
    await drag(page, [432, 167], [528, 167]);
    await page.waitForFunction(() => (window.locshadePaint.state.deltas ?? []).length === 1, null, { timeout: 60000 });
    await waitFrames(page, n + 1);
    const applied = await page.evaluate(() => window.locshadePaint.lastApplied);
    const painted = await pixels(page);
    check(applied.record.key === 'expression' && applied.stroke.expression === 'Angry' && Buffer.compare(painted, angry) !== 0, `a stroke keyed to Angry makes a delta and changes the angry frame (C ok ${applied.record.frac_C_ok})`);
    await setWeight(0);
    check(Buffer.compare(await pixels(page), neutral) === 0, 'with Angry back at 0 the frame is the neutral one, byte for byte');
    const state = await page.evaluate(() => window.locshadePaint.state);
    check(state.validation_messages === 0, `no validation message from the server (${state.validation_messages})`);
  } finally {
    await browser.close();
    child.kill('SIGTERM');
  }
  if (stderr().includes('validation:')) check(false, `validation messages:\n${stderr()}`);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    console.error(`paint-test: ${e.stack ?? e}`);
    process.exit(1);
  });
}
