// locshade-paint's interactive speed, driving the real server from headless
// Chromium (a page of the server's own origin, its own WebSocket), medians.
// Chromium is driven over a bare DevTools-protocol connection (Runtime only),
// not Playwright: Playwright turns on the Network domain, which copies every
// WebSocket frame to the driver as base64 and cut the scrub rate from ~65 to
// ~15 frames/s, a cost no user's browser pays.
//  - first frame: from spawning the server to the page's first frame drawn;
//  - a LeePerrySmith stroke the size of the sample logs' (dark, radius 0.012
//    of the diagonal, 13 points across the cheek) from sending `paint` to the
//    new frame received and drawn, split into the server's stroke (record
//    ms.total), its render (frame ms.render) and the rest (picks, JSON,
//    transfer, drawing); each stroke is undone before the next;
//  - scrubbing CesiumMan: frames rendered, received and drawn per second,
//    one request in flight (as the page's slider does);
//  - the same stroke and a scrub on a dense static bust (the team's 50k-vertex
//    nefertiti, --bust, skipped when missing) whose light turns over the 48
//    frames (a log with two light keys), so every frame shades anew.
// Each stroke is timed to the new frame's pixels received (onmessage, what an
// independent client measures) and to the frame drawn into a canvas.
// Targets: stroke to frame received <= 8 ms (LeePerrySmith) / 16 ms (bust),
// scrub >= 60 frames/s, first frame <= 2 s, all at 960x540. Prints medians
// only; no target is asserted (shared machines).
// Usage: node bench/paint-bench.mjs [--paint build/cli/locshade-paint] [--reps 15]
//        [--size 960x540] [--validation off] [--bust PATH] [--encodings raw,runs]
// (--encodings raw: a server of protocol version 1, which knows no runs)
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
// The `ws` client bundled in playwright-core (installed, pinned, for the
// browser tests: tests/web, npm ci); Node 20 has no WebSocket without a flag.
const WebSocketClient = createRequire(join(ROOT, 'tests/web/package.json'))('playwright-core/lib/utilsBundle').ws;

const args = { paint: join(ROOT, 'build/cli/locshade-paint'), reps: '15', size: '960x540', validation: 'off', bust: '/work/shared/assets/gltf/static/nefertiti.glb', encodings: 'raw,runs' };
for (let i = 2; i < process.argv.length; i += 2) {
  const key = process.argv[i].replace(/^--/, '');
  if (!(key in args) || process.argv[i + 1] === undefined) {
    console.error('usage: node bench/paint-bench.mjs [--paint BIN] [--reps N] [--size WxH] [--validation off|core] [--bust PATH] [--encodings raw,runs]');
    process.exit(2);
  }
  args[key] = process.argv[i + 1];
}
const reps = Number(args.reps);
const [W, H] = args.size.split('x').map(Number);

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

function startPaint(scene, spawned, extra = []) {
  return new Promise((resolve, reject) => {
    const child = spawn(args.paint, [scene.startsWith('/') ? scene : join(ROOT, scene), '--size', args.size, '--validation', args.validation, ...extra], { stdio: ['ignore', 'pipe', 'inherit'] });
    spawned(child);
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/open (http:\/\/\S+) in a browser/);
      if (m) resolve({ child, url: m[1] });
    });
    child.on('exit', (code) => reject(new Error(`locshade-paint exited (${code})`)));
  });
}

// Headless Chromium with a DevTools socket; one CDP connection to it.
async function launchChromium() {
  const profile = mkdtempSync(join(tmpdir(), 'paint-bench-'));
  const child = spawn('/usr/bin/chromium', ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--remote-debugging-port=0', `--user-data-dir=${profile}`, 'about:blank'], { stdio: ['ignore', 'ignore', 'pipe'] });
  const url = await new Promise((resolve, reject) => {
    let err = '';
    child.stderr.on('data', (d) => {
      err += d;
      const m = err.match(/DevTools listening on (ws:\/\/\S+)/);
      if (m) resolve(m[1]);
    });
    child.on('exit', (code) => reject(new Error(`chromium exited (${code}): ${err}`)));
  });
  const socket = new WebSocketClient(url, { perMessageDeflate: false, maxPayload: 256 << 20 });
  await new Promise((resolve, reject) => { socket.on('open', resolve); socket.on('error', reject); });
  let nextId = 1;
  const waiting = new Map();
  socket.on('message', (data) => {
    const m = JSON.parse(data.toString());
    if (m.id && waiting.has(m.id)) {
      waiting.get(m.id)(m);
      waiting.delete(m.id);
    }
  });
  const send = (method, params = {}, sessionId = undefined) => new Promise((resolve, reject) => {
    const id = nextId++;
    waiting.set(id, (m) => (m.error ? reject(new Error(`${method}: ${m.error.message}`)) : resolve(m.result)));
    socket.send(JSON.stringify({ id, method, params, sessionId }));
  });
  const version = (await send('Browser.getVersion')).product;
  return {
    version,
    async open(pageUrl) {
      const { targetId } = await send('Target.createTarget', { url: pageUrl });
      const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
      return {
        async evaluate(expression) {
          const r = await send('Runtime.evaluate', { expression, awaitPromise: true, returnByValue: true }, sessionId);
          if (r.exceptionDetails) throw new Error(`in the page: ${r.exceptionDetails.exception?.description ?? r.exceptionDetails.text}`);
          return r.result.value;
        },
        close: () => send('Target.closeTarget', { targetId }),
      };
    },
    async close() {
      socket.close();
      child.kill();
      await new Promise((resolve) => (child.exitCode !== null ? resolve() : child.on('exit', resolve)));
      rmSync(profile, { recursive: true, force: true, maxRetries: 5 });
    },
  };
}

// Opens the painter's page and waits for its first frame; returns ms since spawn.
async function firstFrame(browser, scene, extra = []) {
  let child = null;
  const t0 = Date.now();
  const server = await startPaint(scene, (c) => { child = c; }, extra);
  const page = await browser.open(server.url);
  for (;;) {
    const shown = await page.evaluate('Boolean(window.locshadePaint && window.locshadePaint.framesShown > 0)').catch(() => false);
    if (shown) break;
    if (Date.now() - t0 > 60000) throw new Error('no first frame in 60 s');
    await new Promise((r) => setTimeout(r, 5));
  }
  const ms = Date.now() - t0;
  return { ms, page, child };
}

// In the page: a socket of its own, requests one at a time, frames decoded
// (the page's own decodeFrame, web/paint/client.js, from its test hook) and
// drawn. `encoding`:
// what every render asks for ("raw", version 1's, or "runs").
const PAGE_CLIENT = `
window.benchClient = async (encoding) => {
  // a version 1 page has no decoder: its frames are raw
  const decodeFrame = window.locshadePaint.decodeFrame ?? ((encoding, buffer) => buffer);
  const socket = new WebSocket(new URL('ws', location.href).href.replace(/^http/, 'ws'));
  socket.binaryType = 'arraybuffer';
  await new Promise((r) => { socket.onopen = r; });
  const canvas = document.createElement('canvas');
  const ctx = canvas.getContext('2d');
  let waiting = null;
  let replies = [];
  socket.onmessage = (e) => {
    if (typeof e.data === 'string') {
      const m = JSON.parse(e.data);
      replies.push(m);
      // a refusal ends the request (no frame follows)
      if (m.type === 'error') { const done = waiting; waiting = null; const got = replies; replies = []; done(got); }
      return;
    }
    replies.received = performance.now();
    replies.bytes = e.data.byteLength;
    const meta = replies.filter((m) => m.type === 'frame').pop();
    const pixels = decodeFrame(meta.encoding, e.data, meta.width, meta.height);
    replies.decoded = performance.now();
    canvas.width = meta.width; canvas.height = meta.height;
    ctx.putImageData(new ImageData(new Uint8ClampedArray(pixels), meta.width, meta.height), 0, 0);
    const done = waiting; waiting = null; const got = replies; replies = [];
    done(got);
  };
  // raw is asked for by sending no field (a version 1 server refuses one)
  const withEncoding = (m) => (encoding === 'raw' ? m : m.type === 'render' ? { ...m, encoding } : m.render ? { ...m, render: { ...m.render, encoding } } : m);
  // Sends a request that ends with a frame; resolves with its text replies.
  const withFrame = (message) => new Promise((resolve) => { waiting = resolve; socket.send(JSON.stringify(withEncoding(message))); });
  // Sends a request that ends with one text reply of type \`until\`.
  const untilType = (message, until) => new Promise((resolve) => {
    const previous = socket.onmessage;
    socket.onmessage = (e) => { const m = JSON.parse(e.data); if (m.type === until || m.type === 'error') { socket.onmessage = previous; resolve(m); } };
    socket.send(JSON.stringify(message));
  });
  return { withFrame, untilType };
};`;

// Runs fn(arg) in the page through DevTools (the page's CSP allows no inline script).
const inPage = (page, fn, arg) => page.evaluate(`(${fn})(${JSON.stringify(arg)})`);

// The stroke is `points` ([u, v] in [0, 1]²) with the dark brush at a
// radius of 0.012 of the scene's diagonal (the size of the sample logs').
async function strokes(page, points, encoding) {
  await page.evaluate(PAGE_CLIENT);
  return inPage(page, async ({ reps, points, encoding }) => {
    const client = await window.benchClient(encoding);
    const diagonal = window.locshadePaint.state.diagonal;
    const paint = { type: 'paint', frame: 0, camera: null, points, stroke: { brush: 'dark', radius: 0.012 * diagonal }, render: { frame: 0 } };
    const rows = [];
    for (let r = 0; r < reps + 1; r += 1) {
      const t = performance.now();
      const replies = await client.withFrame(paint);
      const total = performance.now() - t;
      const received = replies.received - t;
      const applied = replies.find((m) => m.type === 'applied');
      const frame = replies.find((m) => m.type === 'frame');
      if (!applied) return { error: JSON.stringify(replies) };
      // The same frame rendered again with nothing changed: what the render
      // costs apart from the stroke that preceded it.
      const again = (await client.withFrame({ type: 'render', frame: 0 })).find((m) => m.type === 'frame');
      if (r > 0) rows.push({ total, received, decode: replies.decoded - replies.received, bytes: replies.bytes, stroke: applied.record.ms.total, render: frame.ms.render, again: again.ms.render, encode: frame.ms.encode ?? 0, d: applied.record.d_vertices });
      await client.untilType({ type: 'undo' }, 'state');
    }
    return { rows };
  }, { reps, points, encoding });
}

// The cheek drag of tests/web/paint-test.mjs on LeePerrySmith, 13 points.
function cheekPoints() {
  const points = [];
  for (let i = 0; i <= 12; i += 1) points.push([(425 + (33 * i) / 12) / W, (228 + (4 * i) / 12) / H]);
  return points;
}
// A drag of the same length across the middle of the image (the bust fills
// it under the default camera).
function middlePoints() {
  const points = [];
  for (let i = 0; i <= 12; i += 1) points.push([(462 + (33 * i) / 12) / W, (250 + (4 * i) / 12) / H]);
  return points;
}

function reportStrokes(name, encoding, s) {
  if (s.error) throw new Error(`a stroke on ${name} was refused: ${s.error}`);
  const col = (k) => median(s.rows.map((r) => r[k]));
  console.log(`stroke (${name}, ${encoding}, |D| ${s.rows[0].d}, ${(col('bytes') / 1024).toFixed(0)} KiB): message to frame received median ${col('received').toFixed(1)} ms, drawn ${col('total').toFixed(1)} ms: ` +
    `stroke ${col('stroke').toFixed(1)}, render ${col('render').toFixed(1)}, encode ${col('encode').toFixed(2)}, rest to received (picks, JSON, transfer) ${(col('received') - col('stroke') - col('render') - col('encode')).toFixed(1)}, decode ${col('decode').toFixed(2)} ms; the frame rendered again unchanged: render ${col('again').toFixed(1)} ms`);
}

async function scrub(page, encoding) {
  await page.evaluate(PAGE_CLIENT);
  return inPage(page, async ({ reps, encoding }) => {
    const client = await window.benchClient(encoding);
    const frames = window.locshadePaint.state.frame_count;
    const runs = [];
    const renders = [];
    for (let r = 0; r < Math.max(3, Math.ceil(reps / 5)); r += 1) {
      const t = performance.now();
      for (let f = 0; f < frames; f += 1) {
        const replies = await client.withFrame({ type: 'render', frame: f });
        renders.push(replies.find((m) => m.type === 'frame').ms.render);
      }
      runs.push((frames * 1000) / (performance.now() - t));
    }
    return { frames, runs, renders };
  }, { reps, encoding });
}

function reportScrub(name, encoding, c) {
  console.log(`scrub (${name}, ${encoding}, ${c.frames} frames): median ${median(c.runs).toFixed(1)} frames/s of [${c.runs.map((x) => x.toFixed(1)).join(', ')}] (target >= 60); ` +
    `server render median ${median(c.renders).toFixed(1)} ms per frame`);
}

// The encodings asked for, each twice, interleaved: raw, runs, raw, runs.
const ENCODINGS = [...args.encodings.split(','), ...args.encodings.split(',')];

const browser = await launchChromium();
try {
  console.log(`paint-bench: ${browser.version}, ${args.size}, validation ${args.validation}, ${reps} reps`);
  const firsts = [];
  let lee = null;
  for (let i = 0; i < 3; i += 1) {
    const run = await firstFrame(browser, 'assets/LeePerrySmith/LeePerrySmith.glb');
    firsts.push(run.ms);
    if (i < 2) {
      run.child.kill();
      await run.page.close();
    } else {
      lee = run;
    }
  }
  console.log(`first frame (LeePerrySmith): median ${median(firsts)} ms of [${firsts.join(', ')}] (target <= 2000)`);
  for (const e of ENCODINGS) reportStrokes('LeePerrySmith', e, await strokes(lee.page, cheekPoints(), e));
  lee.child.kill();
  await lee.page.close();

  const cesium = await firstFrame(browser, 'assets/CesiumMan/CesiumMan.gltf');
  console.log(`first frame (CesiumMan): ${cesium.ms} ms`);
  for (const e of ENCODINGS) reportScrub('CesiumMan', e, await scrub(cesium.page, e));
  cesium.child.kill();

  if (!existsSync(args.bust)) {
    console.log(`bust: ${args.bust} not found, skipped (--bust PATH)`);
  } else {
    // The light turns by 90 degrees over the 48 frames of the static shot.
    const dir = mkdtempSync(join(tmpdir(), 'paint-bench-log-'));
    const log = join(dir, 'bust.json');
    writeFileSync(log, JSON.stringify({ locshade: 1, lights: [{ type: 'directional', direction: [0.8, -0.2, -0.6], keys: [{ frame: 0, direction: [0.8, -0.2, -0.6] }, { frame: 47, direction: [-0.8, -0.2, -0.6] }] }], strokes: [] }));
    const bust = await firstFrame(browser, args.bust, ['--log', log]);
    console.log(`first frame (bust): ${bust.ms} ms`);
    for (const e of ENCODINGS) reportStrokes('bust', e, await strokes(bust.page, middlePoints(), e));
    for (const e of ENCODINGS) reportScrub('bust under a moving light', e, await scrub(bust.page, e));
    bust.child.kill();
    rmSync(dir, { recursive: true, force: true });
  }
} finally {
  await browser.close();
}
process.exit(0);  // the servers were killed; nothing else should keep Node alive
