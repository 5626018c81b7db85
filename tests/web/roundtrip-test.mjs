// Expression edits through other tools, in the web player (docs/export-metadata.md,
// "What the file carries"): an expression-keyed export
// (tests/web/logs/morph-sphere-expression.json: a dark stroke keyed to
// AnimatedMorphSphere's first morph target, whose weight the log turns on
// over frames 0 -> 12 -> 36 -> 48) played as another tool leaves it.
//   - the primitive's extras dropped (what Blender's exporter does): the
//     player takes the delta table from the mesh's extras.locshade_primitives
//     and plays; classes agree with the engine on >= 99.5 % of covered pixels;
//   - every offset attribute dropped, the extras kept (Blender's default
//     export): the player refuses, naming the primitive and Blender's
//     Include -> Attributes;
//   - with --dir, a folder scripts/blender-test.sh made: Blender's own
//     re-exports, kept.glb (Include -> Custom Properties and Attributes),
//     stripped.glb (Custom Properties only: refused as above) and
//     defaults.glb (every default: no metadata either, refused as not an
//     export). kept.glb plays with the export's delta
//     table (read from the mesh's extras): at frame 0, no morph target on,
//     its classes agree with the engine's on >= 99.5 %; at later frames
//     Blender's exporter has replaced the morph targets' normal deltas with
//     its own (the morphed sphere shades otherwise, edit or not: measured
//     and printed, not asserted), so what is asserted there is that the
//     edit shows where the expression is on (some pixel changes class
//     against the same file with its offsets zeroed) and nowhere it is off.
// usage: node tests/web/roundtrip-test.mjs --replay PATH --out DIR
//        node tests/web/roundtrip-test.mjs --dir DIR   (export.glb, frame.NNNN.png, kept.glb, stripped.glb)
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_FLAGS, CHROMIUM_PATH } from './chromium.mjs';
import { classAgreement } from './compare.mjs';
import { decodePng } from './png.mjs';
import { startServer } from './server.mjs';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const WIDTH = 1280;
const HEIGHT = 720;
const VIEW_CLASSES = 4;
const CLASS_AGREEMENT = 0.995;
const FRAMES = [0, 12, 24, 36, 48];
const LOG = 'tests/web/logs/morph-sphere-expression.json';
const SCENE = 'assets/AnimatedMorphSphere/AnimatedMorphSphere.gltf';
const HINT = /Include -> Attributes checked \(export_attributes=True\)/;
// The log's weight of its expression at FRAMES.
const WEIGHT = new Map([[0, 0], [12, 1], [24, 1], [36, 1], [48, 0]]);

function parseArgs(argv) {
  const args = {};
  for (let i = 0; i < argv.length; i += 2) {
    const [flag, value] = [argv[i], argv[i + 1]];
    if (!['--replay', '--out', '--dir'].includes(flag) || value === undefined) throw new Error(`usage: roundtrip-test.mjs --replay PATH --out DIR | --dir DIR (got ${flag})`);
    args[flag.slice(2)] = resolve(value);
  }
  if (!args.dir && !(args.replay && args.out)) throw new Error('usage: roundtrip-test.mjs --replay PATH --out DIR | --dir DIR');
  return args;
}

// The GLB's JSON and BIN chunks, and a GLB of changed JSON with the same BIN.
function readGlb(path) {
  const bytes = readFileSync(path);
  const jsonLength = bytes.readUInt32LE(12);
  const json = JSON.parse(bytes.toString('utf8', 20, 20 + jsonLength));
  const binAt = 20 + jsonLength;
  const bin = bytes.length > binAt ? bytes.subarray(binAt + 8, binAt + 8 + bytes.readUInt32LE(binAt)) : Buffer.alloc(0);
  return { json, bin };
}

function writeGlb(path, json, bin) {
  let text = Buffer.from(JSON.stringify(json), 'utf8');
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const chunk = (type, body) => {
    const head = Buffer.alloc(8);
    head.writeUInt32LE(body.length, 0);
    head.writeUInt32LE(type, 4);
    return Buffer.concat([head, body]);
  };
  const body = Buffer.concat([chunk(0x4e4f534a, text), chunk(0x004e4942, bin)]);
  const header = Buffer.alloc(12);
  header.write('glTF', 0, 'latin1');
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + body.length, 8);
  writeFileSync(path, Buffer.concat([header, body]));
}

// What Blender does to the edited primitives, done by hand: `strip`
// false drops their extras, true drops their offset attributes too.
function edited(path, out, strip) {
  const { json, bin } = readGlb(path);
  for (const mesh of json.meshes) {
    const listed = mesh.extras?.locshade_primitives ?? [];
    for (const entry of listed) {
      const prim = mesh.primitives[entry.primitive];
      delete prim.extras;
      if (strip) for (const name of Object.keys(prim.attributes)) if (name.startsWith('_LOCSHADE_OFFSET_')) delete prim.attributes[name];
    }
  }
  writeGlb(out, json, bin);
}

// A copy of `path` with every offset attribute's values 0 (and the listed
// checksums to match): the same file without its edit.
async function zeroed(path, out) {
  const { offsetChecksum } = await import('../../web/common/metadata.js');
  const { json, bin } = readGlb(path);
  for (const mesh of json.meshes) {
    for (const entry of mesh.extras?.locshade_primitives ?? []) {
      const values = new Map();
      for (const [name, index] of Object.entries(mesh.primitives[entry.primitive].attributes)) {
        if (!name.startsWith('_LOCSHADE_OFFSET_')) continue;
        const accessor = json.accessors[index];
        const view = json.bufferViews[accessor.bufferView];
        const at = (view.byteOffset ?? 0) + (accessor.byteOffset ?? 0);
        const stride = view.byteStride ?? 4;
        for (let v = 0; v < accessor.count; ++v) bin.writeFloatLE(0, at + v * stride);
        accessor.min = [0];
        accessor.max = [0];
        values.set(Number(name.slice('_LOCSHADE_OFFSET_'.length)), new Float32Array(accessor.count));
      }
      entry.checksum = offsetChecksum(values);
    }
  }
  writeGlb(out, json, bin);
}

async function classesOf(page, server, name, frame) {
  if (page.shown !== name) {
    const result = await open(page, server, name);
    if (result !== 'loaded') throw new Error(`${name}: ${result}`);
    page.shown = name;
  }
  const base64 = await page.evaluate(([f, v, w, h]) => window.locshadePlayer.capture(f, v, w, h), [frame, VIEW_CLASSES, WIDTH, HEIGHT]);
  return new Uint8Array(Buffer.from(base64, 'base64'));
}

// Pixels whose class differs between two classes images.
function changed(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2] || a[i + 3] !== b[i + 3]) ++n;
  return n;
}

async function open(page, server, name) {
  page.shown = undefined;
  await page.goto(`${server.url}/web/player/index.html?src=/files/${name}`);
  return page.evaluate(() => window.locshadePlayer.loaded.then(() => 'loaded', (e) => e.message));
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const dir = args.dir ?? args.out;
  if (!args.dir) {
    rmSync(dir, { recursive: true, force: true });
    mkdirSync(dir, { recursive: true });
    const run = spawnSync(args.replay, [join(ROOT, LOG), join(ROOT, SCENE), '-o', dir, '--frames', '0-48:12', '--size', `${WIDTH}x${HEIGHT}`, '--view', 'classes', '--background', 'transparent', '--export', join(dir, 'export.glb'), '-q'], { encoding: 'utf8' });
    if (run.status !== 0) throw new Error(`locshade-replay failed (${run.status}): ${run.stderr}`);
  }
  edited(join(dir, 'export.glb'), join(dir, 'no-primitive-extras.glb'), false);
  edited(join(dir, 'export.glb'), join(dir, 'no-attributes.glb'), true);
  const cases = [
    { file: 'no-primitive-extras.glb', plays: true, what: "the primitive's extras dropped" },
    { file: 'no-attributes.glb', plays: false, what: 'the offset attributes dropped, the extras kept' },
  ];
  if (existsSync(join(dir, 'kept.glb'))) cases.push({ file: 'kept.glb', plays: true, blender: true, what: "Blender's re-export with Custom Properties and Attributes" });
  if (existsSync(join(dir, 'stripped.glb'))) cases.push({ file: 'stripped.glb', plays: false, what: "Blender's re-export with Custom Properties, without Attributes" });
  if (existsSync(join(dir, 'defaults.glb'))) cases.push({ file: 'defaults.glb', plays: false, refusal: /not a locshade export/, what: "Blender's re-export with its defaults" });
  const expectedDeltas = readGlb(join(dir, 'export.glb')).json.meshes.flatMap((m) => (m.extras?.locshade_primitives ?? []).filter((e) => e.deltas).map((e) => e.deltas.map((d) => ({ target: d.target, key: d.key }))));
  const engine = new Map(FRAMES.map((f) => {
    const file = join(dir, `frame.${String(f).padStart(4, '0')}.png`);
    return [f, decodePng(readFileSync(file), file).rgba];
  }));
  const server = await startServer({ '/web/': join(ROOT, 'web'), '/files/': dir });
  const profile = mkdtempSync(join(dir, 'chromium-profile-'));
  const context = await chromium.launchPersistentContext(profile, { executablePath: CHROMIUM_PATH, headless: true, args: CHROMIUM_FLAGS, viewport: { width: 1280, height: 800 } });
  const failures = [];
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    for (const c of cases) {
      const result = await open(page, server, c.file);
      if (!c.plays) {
        const refusal = c.refusal ?? HINT;
        if (result === 'loaded' || !refusal.test(result)) failures.push(`${c.file} (${c.what}): expected a refusal matching ${refusal}, got ${result}`);
        else console.log(`  ${c.file} (${c.what}): refused: ${result}`);
        continue;
      }
      if (result !== 'loaded') {
        failures.push(`${c.file} (${c.what}): expected to play, got ${result}`);
        continue;
      }
      const notes = [];
      for (const frame of FRAMES) {
        const { agree } = classAgreement(await classesOf(page, server, c.file, frame), engine.get(frame));
        const asserted = !c.blender || frame === 0;
        notes.push(`frame ${frame} ${(100 * agree).toFixed(3)} %${asserted ? '' : ' (not asserted)'}`);
        if (asserted && agree < CLASS_AGREEMENT) failures.push(`${c.file} frame ${frame}: classes agree on ${(100 * agree).toFixed(3)} % (< ${100 * CLASS_AGREEMENT} %)`);
      }
      console.log(`  ${c.file} (${c.what}): plays; classes agree with the engine: ${notes.join(', ')}`);
      const { deltas } = await page.evaluate(() => window.locshadePlayer.info());
      if (JSON.stringify(deltas) !== JSON.stringify(expectedDeltas)) failures.push(`${c.file}: the player blends the delta tables ${JSON.stringify(deltas)}, the export has ${JSON.stringify(expectedDeltas)}`);
      if (!c.blender) continue;
      await zeroed(join(dir, 'export.glb'), join(dir, 'export-zeroed.glb'));
      await zeroed(join(dir, c.file), join(dir, `${c.file}-zeroed.glb`));
      const edits = [];
      for (const frame of FRAMES) {
        const ours = changed(await classesOf(page, server, 'export.glb', frame), await classesOf(page, server, 'export-zeroed.glb', frame));
        const theirs = changed(await classesOf(page, server, c.file, frame), await classesOf(page, server, `${c.file}-zeroed.glb`, frame));
        edits.push(`frame ${frame}: ${theirs} pixels (locshade's export ${ours})`);
        if (WEIGHT.get(frame) === 0 && theirs !== 0) failures.push(`${c.file} frame ${frame}: the expression is off, yet the offsets change ${theirs} pixels`);
        if (WEIGHT.get(frame) > 0 && !(ours > 0 && theirs > 0)) failures.push(`${c.file} frame ${frame}: the expression is on, and the edit changes ${theirs} pixels (locshade's export ${ours})`);
      }
      console.log(`  ${c.file}: the edit (offsets against zeroed offsets) changes ${edits.join('; ')}`);
    }
  } finally {
    await context.close();
    await server.close();
    rmSync(profile, { recursive: true, force: true });
  }
  console.log(`roundtrip-test: ${cases.length} file(s): ${failures.length ? 'FAILED' : 'passed'}`);
  for (const f of failures) console.error(`roundtrip-test: ${f}`);
  process.exit(failures.length ? 1 : 0);
}

main().catch((error) => {
  console.error(`roundtrip-test: ${error.stack ?? error}`);
  process.exit(1);
});
