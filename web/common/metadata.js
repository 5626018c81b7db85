// extras.locshade of an export (docs/export-metadata.md): read, checked,
// and sampled per frame. Plain data in, plain data out; no three.js.

const CHANNELS = ['diffuse', 'specular'];
const LIGHT_TYPES = ['directional', 'point', 'spot'];

// Thrown for a file that is not a playable export; the message names the
// file, the field and the value.
export class MetadataError extends Error {}

function fail(where, message) {
  throw new MetadataError(`${where}: ${message}`);
}

function show(value) {
  const text = JSON.stringify(value);
  return text === undefined ? String(value) : text.length > 60 ? `${text.slice(0, 57)}...` : text;
}

function number(value, where, { min = -Infinity, above = -Infinity } = {}) {
  if (typeof value !== 'number' || !Number.isFinite(value)) fail(where, `expected a finite number, got ${show(value)}`);
  if (value < min) fail(where, `must be >= ${min}, got ${value}`);
  if (!(value > above)) fail(where, `must be > ${above}, got ${value}`);
  return value;
}

function integer(value, where, min = 0) {
  if (!Number.isInteger(value) || value < min) fail(where, `expected an integer >= ${min}, got ${show(value)}`);
  return value;
}

function vec3(value, where) {
  if (!Array.isArray(value) || value.length !== 3) fail(where, `expected 3 numbers, got ${show(value)}`);
  return value.map((v, i) => number(v, `${where}[${i}]`));
}

function array(value, where, minLength = 0) {
  if (!Array.isArray(value)) fail(where, `expected an array, got ${show(value)}`);
  if (value.length < minLength) fail(where, `expected at least ${minLength} entries, got ${value.length}`);
  return value;
}

function oneOf(value, allowed, where) {
  if (!allowed.includes(value)) fail(where, `expected one of ${allowed.join(', ')}, got ${show(value)}`);
  return value;
}

// Keys of per-frame values: frames strictly increasing from 0.
function keys(value, where, read) {
  let last = -1;
  return array(value, where, 1).map((key, i) => {
    const at = `${where}[${i}]`;
    const frame = integer(key?.frame, `${at}.frame`);
    if (frame <= last) fail(`${at}.frame`, `frames must increase, got ${frame} after ${last}`);
    last = frame;
    return { frame, ...read(key, at) };
  });
}

function readCamera(camera, where) {
  if (typeof camera !== 'object' || camera === null) fail(where, `expected an object, got ${show(camera)}`);
  return {
    source: camera.source,
    aspect: number(camera.aspect, `${where}.aspect`, { above: 0 }),
    keys: keys(camera.keys, `${where}.keys`, (key, at) => {
      const znear = number(key.znear, `${at}.znear`, { above: 0 });
      return {
        eye: vec3(key.eye, `${at}.eye`),
        target: vec3(key.target, `${at}.target`),
        up: vec3(key.up, `${at}.up`),
        yfov: number(key.yfov, `${at}.yfov`, { above: 0 }),
        znear,
        zfar: number(key.zfar, `${at}.zfar`, { above: znear }),
      };
    }),
  };
}

function readLight(light, where) {
  const type = oneOf(light?.type, LIGHT_TYPES, `${where}.type`);
  const spot = type === 'spot';
  return {
    type,
    cosOuter: spot ? number(light.cos_outer, `${where}.cos_outer`) : 0,
    cosInner: spot ? number(light.cos_inner, `${where}.cos_inner`) : 1,
    keys: keys(light.keys, `${where}.keys`, (key, at) => ({
      color: vec3(key.color, `${at}.color`),
      direction: type !== 'point' ? vec3(key.direction, `${at}.direction`) : [0, 0, -1],
      position: type !== 'directional' ? vec3(key.position, `${at}.position`) : [0, 0, 0],
    })),
  };
}

function readShading(s, where) {
  if (typeof s !== 'object' || s === null) fail(where, `expected an object, got ${show(s)}`);
  return {
    threshold: number(s.threshold, `${where}.threshold`),
    specularThreshold: number(s.specular_threshold, `${where}.specular_threshold`),
    shininess: number(s.shininess, `${where}.shininess`, { min: 0 }),
    continuous: oneOf(s.tone, ['toon', 'continuous'], `${where}.tone`) === 'continuous',
    shadeLevel: number(s.shade_level, `${where}.shade_level`, { min: 0 }),
    highlightColor: vec3(s.highlight_color, `${where}.highlight_color`),
  };
}

// The metadata of a loaded export: the root's extras.locshade (three.js:
// gltf.parser.json.extras), else the default scene's (gltf.scene.userData).
// `name` is the file's name for messages. Throws MetadataError.
export function readMetadata(json, sceneUserData, name) {
  let raw = json?.extras?.locshade;
  let where = `${name}: extras.locshade`;
  if (raw === undefined) {
    raw = sceneUserData?.locshade;
    where = `${name}: scenes[${json?.scene ?? 0}].extras.locshade`;
  }
  if (raw === undefined) fail(name, "not a locshade export (no extras.locshade in the root or the default scene; a tool may have dropped the extras: Blender's glTF exporter keeps them only with Include -> Custom Properties checked, export_extras=True)");
  if (raw.version !== 1) fail(`${where}.version`, `only version 1 is supported, got ${show(raw.version)}`);
  const prefix = raw.attribute_prefix;
  if (typeof prefix !== 'string' || prefix === '') fail(`${where}.attribute_prefix`, `expected a string, got ${show(prefix)}`);
  let lastKeyframe = -1;
  const keyframes = array(raw.keyframes, `${where}.keyframes`).map((k, i) => {
    const frame = integer(k?.frame, `${where}.keyframes[${i}].frame`);
    if (frame <= lastKeyframe) fail(`${where}.keyframes[${i}].frame`, `frames must increase, got ${frame} after ${lastKeyframe}`);
    lastKeyframe = frame;
    return frame;
  });
  const columns = array(raw.columns, `${where}.columns`).map((c, i) => ({
    light: integer(c?.light, `${where}.columns[${i}].light`),
    channel: CHANNELS.indexOf(oneOf(c?.channel, CHANNELS, `${where}.columns[${i}].channel`)),
  }));
  const lights = array(raw.lights, `${where}.lights`, 1).map((l, i) => readLight(l, `${where}.lights[${i}]`));
  columns.forEach((c, i) => {
    if (c.light >= lights.length) fail(`${where}.columns[${i}].light`, `${c.light} names no light (${lights.length} given)`);
  });
  const animation = raw.animation === null ? null : integer(raw.animation, `${where}.animation`);
  // Keys beyond time (optional): light keys and the log's morph weight tracks.
  const lightKeys = raw.light_keys === undefined ? [] : array(raw.light_keys, `${where}.light_keys`).map((k, i) => {
    const at = `${where}.light_keys[${i}]`;
    const light = integer(k?.light, `${at}.light`);
    if (light >= lights.length) fail(`${at}.light`, `${light} names no light (${lights.length} given)`);
    return { light, direction: vec3(k.direction, `${at}.direction`) };
  });
  const lightKeyPower = lightKeys.length === 0 ? null : readLightKeyPower(raw.light_key_power, `${where}.light_key_power`);
  const expressions = raw.expressions === undefined ? [] : array(raw.expressions, `${where}.expressions`).map((e, i) => {
    const at = `${where}.expressions[${i}]`;
    const ref = e?.expression;
    if (!(typeof ref === 'string' && ref !== '') && !Number.isInteger(ref)) fail(`${at}.expression`, `expected a morph target name or index, got ${show(ref)}`);
    return { expression: ref, keys: keys(e.keys, `${at}.keys`, (key, kat) => ({ weight: number(key.weight, `${kat}.weight`) })) };
  });
  // What the file says it carries (optional: exports before the field have none).
  const listing = raw.offset_attributes;
  if (listing !== undefined && (typeof listing !== 'object' || listing === null)) fail(`${where}.offset_attributes`, `expected an object, got ${show(listing)}`);
  const offsetAttributes = listing === undefined ? null : integer(listing.attributes, `${where}.offset_attributes.attributes`);
  return {
    where,
    prefix,
    offsetAttributes,
    fps: number(raw.fps, `${where}.fps`, { above: 0 }),
    animation,
    frameCount: integer(raw.frame_count, `${where}.frame_count`, 1),
    keyframes,
    columns,
    camera: readCamera(raw.camera, `${where}.camera`),
    lights,
    shading: readShading(raw.shading, `${where}.shading`),
    lightKeys,
    lightKeyPower,
    expressions,
  };
}

// The exponent p of the light keys' blend, as a number (export_metadata.cpp
// writes edit::kLightKeyPower; docs/export-metadata.md). Required with light
// keys: a player that assumed one would blend unlike the engine without a sign.
// Exports written before the field existed state no exponent: version 1 always blended with 4.
const VERSION_1_LIGHT_KEY_POWER = 4;
function readLightKeyPower(value, where) {
  if (value === undefined) return VERSION_1_LIGHT_KEY_POWER;
  return number(value, where, { above: 0 });
}

// The light-key weights at unit direction d (engine/edit/light_keys.h,
// lightKeyWeights, in the same double arithmetic): w_k = (c_min / c_k)^p
// normalised, c_k = |d - k_k|, p the export's exponent (lightKeyPower); one-hot
// at a key d equals.
export function lightKeyWeights(keys, d, power) {
  const w = new Array(keys.length).fill(0);
  if (keys.length === 0) return w;
  const chord = keys.map((k) => {
    const x = d[0] - k[0], y = d[1] - k[1], z = d[2] - k[2];
    return Math.sqrt(x * x + y * y + z * z);
  });
  const hit = chord.indexOf(0);
  if (hit >= 0) {
    w[hit] = 1;
    return w;
  }
  const nearest = Math.min(...chord);
  let sum = 0;
  chord.forEach((c, k) => {
    w[k] = Math.pow(nearest / c, power);
    sum += w[k];
  });
  return w.map((x) => x / sum);
}

// The weight of an expression track at `frame` (edit::weightAt).
export function trackWeight(track, frame) {
  return sampleKeys(track.keys, frame).weight;
}

// The keys' value at `frame` (may be fractional): linear between keys, held
// before the first and after the last. Exact at every integer frame, since
// the export keeps a key wherever a value changes.
export function sampleKeys(list, frame) {
  if (frame <= list[0].frame) return list[0];
  const last = list[list.length - 1];
  if (frame >= last.frame) return last;
  let b = 1;
  while (list[b].frame <= frame) ++b;
  const a = list[b - 1];
  const t = (frame - a.frame) / (list[b].frame - a.frame);
  const out = {};
  for (const [field, va] of Object.entries(a)) {
    const vb = list[b][field];
    out[field] = Array.isArray(va) ? va.map((x, i) => x + t * (vb[i] - x)) : typeof va === 'number' ? va + t * (vb - va) : va;
  }
  return out;
}

// The keyframes around `frame` and the weight of the second (Editor::blendKey:
// held before the first and after the last).
export function blendKey(keyframes, frame) {
  const n = keyframes.length;
  if (n === 0 || frame <= keyframes[0]) return { a: 0, b: 0, t: 0 };
  if (frame >= keyframes[n - 1]) return { a: n - 1, b: n - 1, t: 0 };
  let b = 1;
  while (keyframes[b] <= frame) ++b;
  return { a: b - 1, b, t: (frame - keyframes[b - 1]) / (keyframes[b] - keyframes[b - 1]) };
}

function normalize(v) {
  const len = Math.hypot(v[0], v[1], v[2]);
  return len > 0 ? v.map((x) => x / len) : v;
}

// Camera and lights of `frame`. Between integer frames the values are
// interpolated linearly (directions renormalised), as the stroke log does
// between its own keys; at integer frames they are the engine's.
export function frameView(meta, frame) {
  const camera = sampleKeys(meta.camera.keys, frame);
  const lights = meta.lights.map((light) => {
    const key = sampleKeys(light.keys, frame);
    return { type: light.type, cosOuter: light.cosOuter, cosInner: light.cosInner, color: key.color, direction: Number.isInteger(frame) ? key.direction : normalize(key.direction), position: key.position };
  });
  return { camera, lights };
}

// The checksum of a primitive's offset attributes (engine/replay/
// offset_checksum.cpp, offsetChecksum): FNV-1a (32-bit) over, for each
// attribute n ascending, n and the number of its distinct values, then its
// distinct float32 bit patterns ascending, each as 4 little-endian bytes.
// `attributes`: Map n -> Float32Array.
export function offsetChecksum(attributes) {
  let h = 0x811c9dc5;
  const add = (word) => {
    for (let b = 0; b < 4; ++b) {
      h ^= (word >>> (8 * b)) & 0xff;
      h = Math.imul(h, 16777619) >>> 0;
    }
  };
  for (const n of [...attributes.keys()].sort((a, b) => a - b)) {
    const values = attributes.get(n);
    const bits = new Uint32Array(values.buffer, values.byteOffset, values.length);
    const distinct = [...new Set(bits)].sort((a, b) => a - b);
    add(n);
    add(distinct.length);
    for (const b of distinct) add(b);
  }
  return `fnv1a32:${h.toString(16).padStart(8, '0')}`;
}
