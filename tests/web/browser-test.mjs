// The web player against the engine (docs/web-player.md): every
// sample log is replayed by locshade-replay (toon frames, --view classes
// frames, --export), the export is played by web/player in headless
// Chromium at the same size, and the frames are compared:
//   - lit / shade / highlight classes agree on >= 99.5 % of covered pixels;
//   - the toon image is within TOLERANCE on >= 99 % of covered pixels.
// Side-by-side images (player | engine | difference) go to OUT/<sample>/.
//
// usage: node tests/web/browser-test.mjs --replay PATH --out DIR [--images DIR] [--only NAME]
//   --images DIR also writes the README's side-by-side images there;
//   --only NAME compares one sample (a log's name without .json).
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { basename, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_FLAGS, CHROMIUM_PATH } from './chromium.mjs';
import { classAgreement, differenceHistogram, percentile, sideBySide, withinTolerance } from './compare.mjs';
import { decodePng, encodePng } from './png.mjs';
import { resolvePath, startServer } from './server.mjs';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const WIDTH = 1280;
const HEIGHT = 720;
const VIEW_TOON = 0;
const VIEW_CLASSES = 4;
// The bars: classes on >= 99.5 % of covered pixels, the
// image on >= 99 % within the tolerance.
const CLASS_AGREEMENT = 0.995;
const IMAGE_AGREEMENT = 0.99;
// Largest per-channel difference (of 255) counted as the same colour: 1.
// Measured here (Chromium 156's SwiftShader against lavapipe): untextured
// surfaces match exactly but for silhouettes and band edges, but where a
// texture makes the base colour vary per pixel about 10 % of covered pixels
// differ by exactly one level, evenly up and down: small float differences
// between the two rasterisers' arithmetic (not traced further: varying
// interpolation, pow() in the sRGB encode are candidates) and the 0.3 % of
// JPEG texels that Chromium decodes one to three levels from the
// engine's stb_image, crossing an 8-bit rounding step. Differences of 2 and
// more (0.04-0.6 % of covered pixels) are mostly where rasterisation or a
// band differs, silhouettes and band edges, which TOLERANCE must not hide.
const TOLERANCE = 1;

// Every sample log with its scene and the frames compared (a --frames spec
// and the frames it gives); `readme`: the frame whose side-by-side image
// the README shows.
const SAMPLES = [
  { log: 'strokes/lee-shade-below-eye.json', scene: 'assets/LeePerrySmith/LeePerrySmith.glb', frames: '0', list: [0], readme: 0 },
  { log: 'strokes/lee-remove-dark.json', scene: 'assets/LeePerrySmith/LeePerrySmith.glb', frames: '0', list: [0] },
  { log: 'strokes/lee-remove-highlight.json', scene: 'assets/LeePerrySmith/LeePerrySmith.glb', frames: '0', list: [0] },
  { log: 'strokes/lee-light-region.json', scene: 'assets/LeePerrySmith/LeePerrySmith.glb', frames: '0', list: [0] },
  { log: 'strokes/lee-smooth-boundary.json', scene: 'assets/LeePerrySmith/LeePerrySmith.glb', frames: '0', list: [0] },
  { log: 'strokes/cesiumman-animated.json', scene: 'assets/CesiumMan/CesiumMan.gltf', frames: '0-48:12', list: [0, 12, 24, 36, 48], readme: 12 },
  // Keys beyond time: four light keys blended by the orbiting
  // light's direction; an expression delta under the log's Angry track.
  { log: 'strokes/lee-light-orbit.json', scene: 'assets/LeePerrySmith/LeePerrySmith.glb', frames: '0-96:12', list: [0, 12, 24, 36, 48, 60, 72, 84, 96] },
  { log: 'strokes/robot-angry-brow.json', scene: 'assets/RobotExpressive/RobotExpressive.glb', frames: '0-48:6', list: [0, 6, 12, 18, 24, 30, 36, 42, 48] },
  // 20 keyframes x 2 lights x 2 channels: 80 offset attributes in the file.
  { log: 'tests/web/logs/cesiumman-20-keyframes.json', scene: 'assets/CesiumMan/CesiumMan.gltf', frames: '0-48:6', list: [0, 6, 12, 18, 24, 30, 36, 42, 48], readme: 18, offsetAttributes: 80 },
  // What the samples leave out: morph targets with normal deltas, continuous
  // tone and a moving point light; rigid animated nodes with the default
  // camera (and a key light of its own: under the default key, whose L.N on a
  // face towards the camera is 0.577, the player shades one triangle of the
  // darkened front face lit where the engine has it dark, 7 % of the covered
  // pixels; left for the player's own look); a skin without NORMAL (normals
  // computed).
  { log: 'tests/web/logs/morph-sphere-continuous.json', scene: 'assets/AnimatedMorphSphere/AnimatedMorphSphere.gltf', frames: '0-96:24', list: [0, 24, 48, 72, 96] },
  { log: 'tests/web/logs/box-animated-rigid.json', scene: 'assets/BoxAnimated/BoxAnimated.glb', frames: '0-84:21', list: [0, 21, 42, 63, 84] },
  { log: 'tests/web/logs/simple-skin-computed-normals.json', scene: 'assets/SimpleSkin/SimpleSkin.gltf', frames: '0-96:24', list: [0, 24, 48, 72, 96] },
];


function parseArgs(argv) {
  const args = {};
  for (let i = 0; i < argv.length; i += 2) {
    const [flag, value] = [argv[i], argv[i + 1]];
    if (!['--replay', '--out', '--images', '--only'].includes(flag) || value === undefined) {
      throw new Error(`usage: browser-test.mjs --replay PATH --out DIR [--images DIR] [--only NAME] (got ${flag})`);
    }
    args[flag.slice(2)] = flag === '--only' ? value : resolve(value);
  }
  if (!args.replay || !args.out) throw new Error('usage: browser-test.mjs --replay PATH --out DIR [--images DIR]');
  return args;
}

const nameOf = (sample) => basename(sample.log, '.json');

// Every log in strokes/ must be compared: a new sample cannot be skipped.
function checkSampleTable() {
  const listed = new Set(SAMPLES.map((s) => s.log));
  const missing = readdirSync(join(ROOT, 'strokes')).filter((f) => f.endsWith('.json') && !listed.has(`strokes/${f}`));
  if (missing.length) throw new Error(`tests/web/browser-test.mjs: SAMPLES has no entry for strokes/${missing.join(', strokes/')}`);
}

function replay(replayPath, sample, out, extra) {
  const args = [join(ROOT, sample.log), join(ROOT, sample.scene), '-o', out, '--frames', sample.frames, '--size', `${WIDTH}x${HEIGHT}`, '--background', 'transparent', '-q', ...extra];
  const run = spawnSync(replayPath, args, { encoding: 'utf8' });
  if (run.status !== 0) throw new Error(`locshade-replay ${args.join(' ')} failed (${run.status}): ${run.stderr}`);
}

// The JSON chunk of a .glb.
function glbJson(glbPath) {
  const bytes = readFileSync(glbPath);
  return JSON.parse(bytes.toString('utf8', 20, 20 + bytes.readUInt32LE(12)));
}

// The number of offset attributes of every primitive of a .glb.
function offsetAttributeCounts(glbPath, prefix) {
  return glbJson(glbPath).meshes.flatMap((m) => m.primitives.map((p) => Object.keys(p.attributes).filter((a) => a.startsWith(prefix)).length));
}

function enginePixels(dir, frame) {
  const file = join(dir, `frame.${String(frame).padStart(4, '0')}.png`);
  const image = decodePng(readFileSync(file), file);
  if (image.width !== WIDTH || image.height !== HEIGHT) throw new Error(`${file}: ${image.width}x${image.height}, expected ${WIDTH}x${HEIGHT}`);
  return image.rgba;
}

async function playerPixels(page, frame, view) {
  const base64 = await page.evaluate(([f, v, w, h]) => window.locshadePlayer.capture(f, v, w, h), [frame, view, WIDTH, HEIGHT]);
  return new Uint8Array(Buffer.from(base64, 'base64'));
}

async function compareSample(page, server, sample, args, log) {
  const name = nameOf(sample);
  const dir = join(args.out, name);
  rmSync(dir, { recursive: true, force: true });
  replay(args.replay, sample, join(dir, 'engine-toon'), ['--export', join(dir, 'export.glb')]);
  replay(args.replay, sample, join(dir, 'engine-classes'), ['--view', 'classes']);
  const offsets = offsetAttributeCounts(join(dir, 'export.glb'), '_LOCSHADE_OFFSET_');
  const failures = [];
  if (sample.offsetAttributes !== undefined && Math.max(...offsets) !== sample.offsetAttributes) {
    failures.push(`the export has ${Math.max(...offsets)} offset attributes on a primitive, expected ${sample.offsetAttributes}`);
  }
  await page.goto(`${server.url}/web/player/index.html?src=/exports/${name}/export.glb`);
  await page.evaluate(() => window.locshadePlayer.loaded);
  const info = await page.evaluate(() => window.locshadePlayer.info());
  const attributes = Math.max(...info.attributes);
  if (attributes > info.maxVertexAttribs) failures.push(`the player binds ${attributes} vertex attributes, beyond MAX_VERTEX_ATTRIBS ${info.maxVertexAttribs}`);
  // docs/export-metadata.md says three.js lowercases the attribute names; keep it true.
  if (info.offsetNames.join() !== '_locshade_offset_0') failures.push(`three.js named the first offset attribute ${info.offsetNames.join(', ')}, not _locshade_offset_0`);
  const frames = [];
  for (const frame of sample.list) {
    const started = Date.now();
    const classes = classAgreement(await playerPixels(page, frame, VIEW_CLASSES), enginePixels(join(dir, 'engine-classes'), frame));
    const player = await playerPixels(page, frame, VIEW_TOON);
    const engine = enginePixels(join(dir, 'engine-toon'), frame);
    const histogram = differenceHistogram(player, engine);
    const image = withinTolerance(histogram, TOLERANCE);
    const result = { frame, covered: classes.union, classes: classes.agree, image, exact: withinTolerance(histogram, 0), p999: percentile(histogram, 0.999), histogram: Array.from(histogram.subarray(0, 8)), ms: Date.now() - started };
    frames.push(result);
    writeFileSync(join(dir, `player.${String(frame).padStart(4, '0')}.png`), encodePng({ width: WIDTH, height: HEIGHT, rgba: player }));
    const side = encodePng(sideBySide(player, engine, WIDTH, HEIGHT, TOLERANCE), 3);
    writeFileSync(join(dir, `side-by-side.${String(frame).padStart(4, '0')}.png`), side);
    if (args.images && sample.readme === frame) writeFileSync(join(args.images, `player-${name}.png`), side);
    if (classes.agree < CLASS_AGREEMENT) failures.push(`frame ${frame}: classes agree on ${(100 * classes.agree).toFixed(3)} % of covered pixels (< ${100 * CLASS_AGREEMENT} %)`);
    if (image < IMAGE_AGREEMENT) failures.push(`frame ${frame}: the image is within ${TOLERANCE}/255 on ${(100 * image).toFixed(3)} % of covered pixels (< ${100 * IMAGE_AGREEMENT} %)`);
    log(`  ${name} frame ${frame}: classes ${(100 * classes.agree).toFixed(3)} %, image ${(100 * image).toFixed(3)} % within ${TOLERANCE}/255 (exact ${(100 * result.exact).toFixed(2)} %, 99.9th percentile ${result.p999}), ${classes.union} covered pixels`);
  }
  return { name, log: sample.log, scene: sample.scene, offsetAttributes: Math.max(...offsets), playerAttributes: attributes, maxVertexAttribs: info.maxVertexAttribs, frames, failures };
}

// The test server serves its table and nothing else.
function checkServer(routes) {
  const failures = [];
  const served = resolvePath(routes, '/web/player/index.html');
  if (served !== join(ROOT, 'web/player/index.html')) failures.push(`/web/player/index.html resolved to ${served}`);
  for (const path of ['/web/../README.md', '/web/%2e%2e/README.md', '/web/player/../../README.md', '/web//player/index.html', '/web/player/', '/README.md', '/web/player%2findex.html/..', '/assets/../strokes/lee-remove-dark.json', '/web/..%5cREADME.md']) {
    const file = resolvePath(routes, path);
    if (file !== null) failures.push(`the server would serve ${path} as ${file}`);
  }
  return failures;
}

// The text of the player's status line once it has settled.
async function settledStatus(page, previous) {
  await page.waitForFunction((before) => {
    const status = document.getElementById('status');
    return status.textContent !== before && !status.textContent.startsWith('loading');
  }, previous);
  return page.evaluate(() => ({ text: document.getElementById('status').textContent, error: document.getElementById('status').classList.contains('error') }));
}

// The ways a user opens a file (picker, drop, ?src=) give the same frame;
// files that cannot be played say why; the timeline and play button move.
async function checkOpening(context, server, sample, args) {
  const name = nameOf(sample);
  const glb = join(args.out, name, 'export.glb');
  const frame = sample.readme ?? 0;
  const failures = [];
  const page = await context.newPage();
  try {
    await page.goto(`${server.url}/web/player/index.html?src=/exports/${name}/export.glb`);
    await page.evaluate(() => window.locshadePlayer.loaded);
    const reference = await playerPixels(page, frame, VIEW_TOON);
    const same = async (how) => {
      const pixels = await playerPixels(page, frame, VIEW_TOON);
      if (Buffer.compare(Buffer.from(pixels), Buffer.from(reference)) !== 0) failures.push(`${how}: frame ${frame} differs from the ?src= one`);
    };
    await page.goto(`${server.url}/web/player/index.html`);
    let before = await page.textContent('#status');
    await page.setInputFiles('#file', glb);
    const picked = await settledStatus(page, before);
    const frameCount = glbJson(glb).extras.locshade.frame_count;
    if (picked.error || !picked.text.includes(`${frameCount} frame(s)`)) failures.push(`file picker: status "${picked.text}"`);
    else await same('file picker');
    before = picked.text;
    await page.evaluate(async (url) => {
      const bytes = await (await fetch(url)).arrayBuffer();
      const data = new DataTransfer();
      data.items.add(new File([bytes], 'dropped.glb'));
      document.getElementById('stage').dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }));
    }, `/exports/${name}/export.glb`);
    const dropped = await settledStatus(page, before);
    if (dropped.error || !dropped.text.startsWith('dropped.glb:')) failures.push(`drag and drop: status "${dropped.text}"`);
    else await same('drag and drop');
    await page.fill('#timeline', '12');
    await page.dispatchEvent('#timeline', 'input');
    const shown = await page.textContent('#frame');
    if (sample.list.length > 1 && !shown.startsWith('frame 12 /')) failures.push(`timeline at 12 shows "${shown}"`);
    if (sample.list.length > 1) {
      await page.click('#play');
      await page.waitForFunction(() => !document.getElementById('frame').textContent.startsWith('frame 12 /'), null, { timeout: 5000 }).catch(() => failures.push('play did not advance the frame within 5 s'));
      await page.click('#play');
    }
    // Files that cannot be played, each with a message naming it.
    for (const [src, expect] of [
      ['/assets/Fox/Fox.glb', 'Fox.glb: not a locshade export'],
      [`/exports/${name}/engine-toon/frame.${String(sample.list[0]).padStart(4, '0')}.png`, 'cannot be read as glTF'],
      ['/exports/no-such.glb', 'HTTP 404'],
      ['http://192.0.2.1/x.glb', 'only files served with this page'],
    ]) {
      await page.goto(`${server.url}/web/player/index.html?src=${encodeURIComponent(src)}`);
      const message = await page.evaluate(() => window.locshadePlayer.loaded.then(() => 'loaded', (e) => e.message));
      const status = await page.textContent('#status');
      if (!status.includes(expect) || message === 'loaded') failures.push(`?src=${src}: status "${status}", expected "${expect}"`);
    }
  } finally {
    await page.close();
  }
  return failures;
}

async function main() {
  const started = Date.now();
  const args = parseArgs(process.argv.slice(2));
  checkSampleTable();
  mkdirSync(args.out, { recursive: true });
  if (args.images) mkdirSync(args.images, { recursive: true });
  const routes = { '/web/': join(ROOT, 'web'), '/exports/': args.out, '/assets/': join(ROOT, 'assets') };
  const setupFailures = checkServer(routes);
  const server = await startServer(routes);
  const profile = mkdtempSync(join(args.out, 'chromium-profile-'));
  const context = await chromium.launchPersistentContext(profile, { executablePath: CHROMIUM_PATH, headless: true, args: CHROMIUM_FLAGS, viewport: { width: 1280, height: 800 } });
  const results = [];
  const pageErrors = [];
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && pageErrors.push(m.text()));
    const browser = context.browser()?.version() ?? (await page.evaluate(() => navigator.userAgent));
    console.log(`browser-test: Chromium ${browser}, playwright-core ${JSON.parse(readFileSync(join(ROOT, 'tests/web/node_modules/playwright-core/package.json'))).version}`);
    const chosen = SAMPLES.filter((s) => !args.only || nameOf(s) === args.only);
    if (chosen.length === 0) throw new Error(`--only ${args.only}: no such sample`);
    for (const sample of chosen) results.push(await compareSample(page, server, sample, args, console.log));
    // Opening by picker, drop and ?src=, and refusals, on the animated sample.
    const animated = chosen.find((s) => s.list.length > 1) ?? chosen[0];
    setupFailures.push(...(await checkOpening(context, server, animated, args)).map((f) => `${nameOf(animated)}: ${f}`));
  } finally {
    await context.close();
    await server.close();
    rmSync(profile, { recursive: true, force: true });
  }
  const failures = setupFailures.concat(results.flatMap((r) => r.failures.map((f) => `${r.name}: ${f}`)), pageErrors.map((e) => `page error: ${e}`));
  const seconds = (Date.now() - started) / 1000;
  writeFileSync(join(args.out, 'summary.json'), JSON.stringify({ tolerance: TOLERANCE, seconds, results, failures }, null, 1));
  for (const r of results) {
    const worst = (key) => Math.min(...r.frames.map((f) => f[key]));
    console.log(`browser-test: ${r.name}: ${r.frames.length} frame(s), classes >= ${(100 * worst('classes')).toFixed(3)} %, image >= ${(100 * worst('image')).toFixed(3)} % within ${TOLERANCE}/255; ${r.offsetAttributes} offset attributes in the file, ${r.playerAttributes} vertex attributes bound`);
  }
  console.log(`browser-test: ${failures.length ? 'FAILED' : 'passed'} in ${seconds.toFixed(1)} s`);
  for (const f of failures) console.error(`browser-test: ${f}`);
  process.exit(failures.length ? 1 : 0);
}

main().catch((error) => {
  console.error(`browser-test: ${error.stack ?? error}`);
  process.exit(1);
});
