// The face map against the engine (docs/face-map.md): the orbiting-light
// sample is baked by locshade-replay with --export --bake face-map at frame
// 0, then the reference face-map shader (web/common/face-map-shader.js)
// draws the baked head in headless Chromium at the light angles of frames
// 6, 12, ..., 90 (the log's light orbits the head once over frames 0-96;
// its light keys are at frames 0, 24, 48 and 72), and its lit / shade
// classes are compared with locshade-replay --view classes (light 0) on the
// face's covered pixels. Frames at a key are printed, not asserted; the
// others are angles the keys do not hold, on both sides of the face.
// A threshold map cannot hold a texel whose state changes more than once as
// the light goes round, or that turns lit further round: the bake flags them
// (face-map-mask.png, extras.locshade.face_map.images.mask), and the page
// draws where the texel it reads is flagged for the light's side. What is
// asserted, at every held-out angle: lit/shade agree on >= 98 % of the
// covered pixels whose texel the map can hold. Printed beside it: the
// agreement on every covered pixel, the share of flagged pixels, and the same
// for the shot without its strokes (the unedited baseline: a whole head has
// such texels, edit or not).
// The map forced to one mirrored side (--face-sides mirrored) is measured
// too and printed, not asserted: the sample's edit is on one cheek only.
// Images (engine classes | face-map shader classes | agreement: white both
// lit, dark both shade, red where they differ) go to OUT/; --images DIR also
// writes the README's face-map-lee-light-orbit.png (the maps and flags) and
// face-map-classes.png.
//
// usage: node tests/web/facemap-test.mjs --replay PATH --out DIR [--images DIR]
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_FLAGS, CHROMIUM_PATH } from './chromium.mjs';
import { panels } from './compare.mjs';
import { decodePng, encodePng } from './png.mjs';
import { startServer } from './server.mjs';
import { decodeGreyPng } from '../../web/common/png-grey.js';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const WIDTH = 1280;
const HEIGHT = 720;
const CLASS_AGREEMENT = 0.98;
const SAMPLE = { name: 'lee-light-orbit', log: 'strokes/lee-light-orbit.json', scene: 'assets/LeePerrySmith/LeePerrySmith.glb', bakeFrame: 0, keys: [0, 24, 48, 72], frames: '6-90:6', first: 6, last: 90, step: 6, readmeFrame: 60 };
const BAKE_SIZE = 1024;

function parseArgs(argv) {
  const args = {};
  for (let i = 0; i < argv.length; i += 2) {
    const [flag, value] = [argv[i], argv[i + 1]];
    if (!['--replay', '--out', '--images'].includes(flag) || value === undefined) throw new Error(`usage: facemap-test.mjs --replay PATH --out DIR [--images DIR] (got ${flag})`);
    args[flag.slice(2)] = resolve(value);
  }
  if (!args.replay || !args.out) throw new Error('usage: facemap-test.mjs --replay PATH --out DIR [--images DIR]');
  return args;
}

function replayOrThrow(replayPath, log, out, extra) {
  const args = [log, join(ROOT, SAMPLE.scene), '-o', out, '--size', `${WIDTH}x${HEIGHT}`, '--background', 'transparent', '-q', ...extra];
  const run = spawnSync(replayPath, args, { encoding: 'utf8' });
  if (run.status !== 0) throw new Error(`locshade-replay failed (${run.status}): ${run.stderr}`);
  return run;
}

const pad = (f) => String(f).padStart(4, '0');

// Lit / shade agreement of two classes frames (R of light 0: shade 0, lit
// 128 and up) over the pixels covered in either, over those whose texel the
// map can hold (G of `mask` 0), and the agreement image (flagged pixels
// that disagree in orange).
function agreement(map, engine, mask) {
  let union = 0, same = 0, held = 0, heldSame = 0;
  const image = new Uint8Array(map.length);
  for (let i = 0; i < map.length / 4; ++i) {
    const m = map[i * 4 + 3] !== 0, e = engine[i * 4 + 3] !== 0;
    if (!m && !e) continue;
    ++union;
    const flagged = m && mask[i * 4 + 1] >= 128;
    const mLit = m && map[i * 4] >= 64, eLit = e && engine[i * 4] >= 64;
    const agree = m && e && mLit === eLit;
    if (agree) ++same;
    if (!flagged) {
      ++held;
      if (agree) ++heldSame;
    }
    image.set(agree ? (mLit ? [235, 235, 235, 255] : [60, 60, 60, 255]) : flagged ? [255, 150, 0, 255] : [255, 40, 40, 255], i * 4);
  }
  return { union, agree: union ? same / union : 1, flagged: union ? (union - held) / union : 0, held: held ? heldSame / held : 1, image };
}

// The engine's classes at every frame of the sample, for `log`.
function engineClasses(args, log, dir) {
  replayOrThrow(args.replay, log, dir, ['--frames', SAMPLE.frames, '--view', 'classes']);
  const frames = new Map();
  for (let f = SAMPLE.first; f <= SAMPLE.last; f += SAMPLE.step) {
    const file = join(dir, `frame.${pad(f)}.png`);
    frames.set(f, decodePng(readFileSync(file), file).rgba);
  }
  return frames;
}

// Bakes `log`'s face map into OUT/<label>.glb (its files in OUT/<label>/).
function bake(args, log, label, extra = []) {
  const glb = join(args.out, `${label}.glb`);
  replayOrThrow(args.replay, log, join(args.out, label), ['--frames', String(SAMPLE.bakeFrame), '--export', glb, '--bake', 'face-map', '--bake-frame', String(SAMPLE.bakeFrame), '--bake-size', String(BAKE_SIZE), ...extra]);
  return { url: `/exports/${label}.glb`, meta: JSON.parse(readFileSync(join(args.out, label, 'face-map.json'), 'utf8')) };
}

async function capture(page, frame, mode) {
  const base64 = await page.evaluate(([f, w, h, m]) => window.facemap.capture(f, w, h, m), [frame, WIDTH, HEIGHT, mode]);
  return new Uint8Array(Buffer.from(base64, 'base64'));
}

async function compareAll(page, server, baked, engine) {
  await page.goto(`${server.url}/facemap/index.html`);
  await page.waitForFunction(() => window.facemapReady === true);
  const info = await page.evaluate((url) => window.facemap.load(url), baked.url);
  if (info.drawn === 0) throw new Error(`${baked.url}: the page drew no face primitive`);
  const out = new Map();
  for (const [frame, classes] of engine) {
    const pixels = await capture(page, frame, 'classes');
    const mask = await capture(page, frame, 'mask');
    out.set(frame, { ...agreement(pixels, classes, mask), pixels });
  }
  return { info, results: out };
}

// The maps and flags side by side, 8 bits, at most 512 texels a side each.
async function mapsImage(dir, meta) {
  const files = [meta.files.map, ...(meta.files.left ? [meta.files.left] : [])];
  const images = [];
  for (const file of files) {
    const map = await decodeGreyPng(new Uint8Array(readFileSync(join(dir, file))), file);
    const rgba = new Uint8Array(map.width * map.height * 4);
    map.values.forEach((v, t) => rgba.set([Math.round(255 * v), Math.round(255 * v), Math.round(255 * v), 255], t * 4));
    images.push({ width: map.width, height: map.height, rgba });
  }
  images.push(decodePng(readFileSync(join(dir, meta.files.flags)), meta.files.flags));
  const scale = Math.max(1, Math.ceil(images[0].width / 512));
  return panels(images.map((i) => i.rgba), images[0].width, images[0].height, scale);
}

async function main() {
  const started = Date.now();
  const args = parseArgs(process.argv.slice(2));
  rmSync(args.out, { recursive: true, force: true });
  mkdirSync(args.out, { recursive: true });
  if (args.images) mkdirSync(args.images, { recursive: true });
  const log = join(ROOT, SAMPLE.log);
  const unedited = join(args.out, 'unedited.json');
  writeFileSync(unedited, JSON.stringify({ ...JSON.parse(readFileSync(log, 'utf8')), strokes: [] }));
  const edited = bake(args, log, 'edited');
  const baseline = bake(args, unedited, 'unedited');
  const mirrored = bake(args, log, 'mirrored', ['--face-sides', 'mirrored']);
  const engineEdited = engineClasses(args, log, join(args.out, 'engine-edited'));
  const engineUnedited = engineClasses(args, unedited, join(args.out, 'engine-unedited'));

  const routes = { '/web/': join(ROOT, 'web'), '/facemap/': join(ROOT, 'tests/web/facemap'), '/exports/': args.out };
  const server = await startServer(routes);
  const profile = mkdtempSync(join(args.out, 'chromium-profile-'));
  const context = await chromium.launchPersistentContext(profile, { executablePath: CHROMIUM_PATH, headless: true, args: CHROMIUM_FLAGS, viewport: { width: 1280, height: 800 } });
  const failures = [];
  const rows = [];
  const pageErrors = [];
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && pageErrors.push(m.text()));
    const playwright = JSON.parse(readFileSync(join(ROOT, 'tests/web/node_modules/playwright-core/package.json'))).version;
    console.log(`facemap-test: Chromium ${context.browser()?.version() ?? ''}, playwright-core ${playwright}`);
    const e = await compareAll(page, server, edited, engineEdited);
    const b = await compareAll(page, server, baseline, engineUnedited);
    const m = await compareAll(page, server, mirrored, engineEdited);
    console.log(`  map: ${e.info.size}x${e.info.size}, ${e.info.bits} bits, ${edited.meta.mirrored ? 'one mirrored map' : 'right and left maps'}; head forward [${edited.meta.forward.map((v) => v.toFixed(3))}] (${edited.meta.forward_from}), up (${edited.meta.up_from}), elevation ${edited.meta.elevation_degrees.toFixed(2)} degrees`);
    const u = edited.meta.unrepresentable;
    console.log(`  unrepresentable of ${edited.meta.covered_texels} face texels: ${u.flips_more_than_once.texels} flip more than once, ${u.turns_lit.texels} turn lit, ${u.overlapping_uvs.texels} overlapping UVs, ${u.depends_on_elevation.texels} edits depend on the elevation (unedited: ${baseline.meta.unrepresentable.flips_more_than_once.texels}, ${baseline.meta.unrepresentable.turns_lit.texels}, ${baseline.meta.unrepresentable.overlapping_uvs.texels}, ${baseline.meta.unrepresentable.depends_on_elevation.texels})`);
    for (const [frame, r] of e.results) {
      const angle = ((frame / 96) * 360) % 360;
      const atKey = SAMPLE.keys.includes(frame);
      const base = b.results.get(frame);
      const mir = m.results.get(frame);
      rows.push({ frame, angle, atKey, covered: r.union, agree: r.agree, held: r.held, flagged: r.flagged, baseline: base.agree, baselineHeld: base.held, baselineFlagged: base.flagged, mirrored: mir.agree, mirroredHeld: mir.held });
      const pct = (x) => `${(100 * x).toFixed(3)} %`;
      console.log(`  frame ${frame} (light ${angle.toFixed(1)} degrees round the head${atKey ? ', a key: not asserted' : ''}): lit/shade agree on ${pct(r.held)} of the pixels the map can hold, ${pct(r.agree)} of all ${r.union} covered (${pct(r.flagged)} flagged); unedited ${pct(base.held)} / ${pct(base.agree)} (${pct(base.flagged)} flagged); one mirrored map ${pct(mir.held)} / ${pct(mir.agree)}`);
      const side = encodePng(panels([engineEdited.get(frame), r.pixels, r.image], WIDTH, HEIGHT, 2), 3);
      writeFileSync(join(args.out, `side-by-side.${pad(frame)}.png`), side);
      if (args.images && frame === SAMPLE.readmeFrame) writeFileSync(join(args.images, 'face-map-classes.png'), side);
      if (atKey) continue;
      for (const [what, x] of [['the edit', r.held], ['the unedited shot', base.held]])
        if (x < CLASS_AGREEMENT) failures.push(`frame ${frame} (${what}): lit/shade agree on ${pct(x)} of the pixels the map can hold (< ${100 * CLASS_AGREEMENT} %)`);
    }
    if (args.images) writeFileSync(join(args.images, 'face-map-lee-light-orbit.png'), encodePng(await mapsImage(join(args.out, 'edited'), edited.meta), 3));
  } finally {
    await context.close();
    await server.close();
    rmSync(profile, { recursive: true, force: true });
  }
  failures.push(...pageErrors.map((e) => `page error: ${e}`));
  const seconds = (Date.now() - started) / 1000;
  writeFileSync(join(args.out, 'summary.json'), JSON.stringify({ seconds, bakeSize: BAKE_SIZE, rows, unrepresentable: edited.meta.unrepresentable, failures }, null, 1));
  const heldOut = rows.filter((r) => !r.atKey);
  const worst = Math.min(...heldOut.map((r) => r.held));
  const worstAll = Math.min(...heldOut.map((r) => r.agree));
  console.log(`facemap-test: ${heldOut.length} held-out angle(s), lit/shade agreement >= ${(100 * worst).toFixed(3)} % where the map can hold the texel, >= ${(100 * worstAll).toFixed(3)} % of every covered pixel: ${failures.length ? 'FAILED' : 'passed'} in ${seconds.toFixed(1)} s`);
  for (const f of failures) console.error(`facemap-test: ${f}`);
  process.exit(failures.length ? 1 : 0);
}

main().catch((error) => {
  console.error(`facemap-test: ${error.stack ?? error}`);
  process.exit(1);
});
