// A locshade export loaded for playing: three.js's GLTFLoader reads the
// file and animates its nodes; every triangle primitive of the default scene
// is drawn with the engine's toon model (toon-shader.js) from the export's
// metadata (metadata.js). The player page and the browser test both use it.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { baseColorTexture, decodeImage, vertexBaseColors } from './base-color.js';
import { floatTexture } from './data-texture.js';
import { blendKey, frameView, lightKeyWeights, offsetChecksum, readMetadata, trackWeight } from './metadata.js';
import { createToonMaterial, MAX_LIGHTS, VIEW_TOON } from './toon-shader.js';
import { multiply, viewProjection } from './view.js';

const TRIANGLES = 4;
const LIGHT_CODES = { directional: 0, point: 1, spot: 2 };

// engine/scene/load_mesh.cpp normalizeOrFallback: unit length, or (0, 0, 1).
function normalizedNormals(normals, count) {
  const out = new Float32Array(count * 3);
  for (let i = 0; i < count; ++i) {
    const x = Math.fround(normals[i * 3]), y = Math.fround(normals[i * 3 + 1]), z = Math.fround(normals[i * 3 + 2]);
    const len = Math.fround(Math.hypot(x, y, z));
    if (len > 0 && Number.isFinite(len)) out.set([x / len, y / len, z / len], i * 3);
    else out.set([0, 0, 1], i * 3);
  }
  return out;
}

function attributeArray(attribute, components) {
  const out = new Float64Array(attribute.count * components);
  for (let i = 0; i < attribute.count; ++i) {
    for (let c = 0; c < components; ++c) out[i * components + c] = attribute.getComponent(i, c);
  }
  return out;
}

// load_mesh.cpp computeNormals: area-weighted, in double.
function computeNormals(position, index) {
  const n = position.count;
  const sums = new Float64Array(n * 3);
  const p = attributeArray(position, 3);
  const triangles = index ? index.count : n;
  const at = (k) => (index ? index.getX(k) : k);
  for (let t = 0; t + 2 < triangles; t += 3) {
    const [a, b, c] = [at(t), at(t + 1), at(t + 2)];
    const e1 = [p[b * 3] - p[a * 3], p[b * 3 + 1] - p[a * 3 + 1], p[b * 3 + 2] - p[a * 3 + 2]];
    const e2 = [p[c * 3] - p[a * 3], p[c * 3 + 1] - p[a * 3 + 1], p[c * 3 + 2] - p[a * 3 + 2]];
    const face = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    for (const v of [a, b, c]) for (let k = 0; k < 3; ++k) sums[v * 3 + k] += face[k];
  }
  return normalizedNormals(sums, n);
}

// load_mesh.cpp renormalizeWeights: weights summing to 1 (in double), or
// (1, 0, 0, 0) where they sum to 0.
function skinWeights(attribute) {
  const out = new Float32Array(attribute.count * 4);
  for (let i = 0; i < attribute.count; ++i) {
    const w = [0, 1, 2, 3].map((c) => Math.fround(attribute.getComponent(i, c)));
    const sum = w[0] + w[1] + w[2] + w[3];
    out.set(sum > 0 ? w.map((x) => x / sum) : [1, 0, 0, 0], i * 4);
  }
  return out;
}

// What every "missing attribute" message ends with (replay/offset_checksum.h).
const KEEP_ATTRIBUTES_HINT = "Blender's glTF exporter keeps them only with Include -> Attributes checked (export_attributes=True)";

// A mesh's extras.locshade_primitives entry for primitive `p` (what the file
// says it carries), or undefined; `where` names the mesh.
function listedPrimitive(meshDef, p, where) {
  const listed = meshDef?.extras?.locshade_primitives;
  if (listed === undefined) return undefined;
  if (!Array.isArray(listed)) throw new Error(`${where}.extras.locshade_primitives: expected an array, got ${JSON.stringify(listed)}`);
  const entry = listed.find((e) => e?.primitive === p);
  if (entry !== undefined && !(Number.isInteger(entry.attributes) && entry.attributes >= 0)) {
    throw new Error(`${where}.extras.locshade_primitives: primitive ${p}: attributes must be an integer >= 0, got ${JSON.stringify(entry.attributes)}`);
  }
  return entry;
}

// Light keys and expression deltas one primitive may blend (offsetTexture).
const MAX_EXTRA_KEYS = 64;

// The offset attributes of a primitive moved into one texture:
// [keyframe][vertex][group] texels, group g holding columns 4g .. 4g+3.
// three.js lowercases custom attribute names; both spellings are accepted.
// `listed`: what the file says this primitive carries (its mesh's
// extras.locshade_primitives entry), or undefined.
function offsetTexture(source, meta, vertexCount, maxTextureSize, where, listed) {
  const lower = meta.prefix.toLowerCase();
  const names = Object.keys(source.attributes).filter((n) => n.startsWith(lower) || n.startsWith(meta.prefix));
  if (listed && names.length < listed.attributes) {
    throw new Error(`${where}: ${names.length} of the ${listed.attributes} offset attributes its mesh's extras.locshade_primitives lists are in the file: a tool stripped them and the edit would play as unedited; ${KEEP_ATTRIBUTES_HINT}`);
  }
  if (names.length === 0) return null; // unedited: its offsets are zero
  const columns = meta.columns.length;
  // keys: the keyframes, then the light keys, then this primitive's
  // expression deltas (extras.locshade_deltas, three.js: geometry.userData;
  // else its mesh's extras.locshade_primitives entry, which Blender keeps)
  const deltas = source.userData?.locshade_deltas !== undefined
    ? readDeltas(source.userData.locshade_deltas, meta, `${where}.extras.locshade_deltas`)
    : readDeltas(listed?.deltas, meta, `${where} (its mesh's extras.locshade_primitives).deltas`);
  const keyframes = meta.keyframes.length + meta.lightKeys.length + deltas.length;
  const expected = keyframes * columns;
  // Each light key and delta takes three of the vertex stage's uniform vectors (a key index
  // and two weight vectors); WebGL 2 promises 256 in all.
  if (meta.lightKeys.length + deltas.length > MAX_EXTRA_KEYS) {
    throw new Error(`${where}: ${meta.lightKeys.length} light keys and ${deltas.length} expression deltas; the player blends at most ${MAX_EXTRA_KEYS} per primitive (WebGL 2's vertex uniforms)`);
  }
  if (names.length !== expected) {
    throw new Error(`${where}: ${names.length} offset attributes, expected ${keyframes} keys (${meta.keyframes.length} keyframes, ${meta.lightKeys.length} light keys, ${deltas.length} expression deltas) x ${columns} columns = ${expected}`);
  }
  const groups = Math.ceil(columns / 4);
  const data = new Float32Array(keyframes * vertexCount * groups * 4);
  const values = new Map(); // n -> the attribute's values, for the checksum
  for (let k = 0; k < keyframes; ++k) {
    for (let c = 0; c < columns; ++c) {
      const n = k * columns + c;
      const attribute = source.getAttribute(`${lower}${n}`) ?? source.getAttribute(`${meta.prefix}${n}`);
      if (!attribute) throw new Error(`${where}.attributes.${meta.prefix}${n}: missing (three.js calls it ${lower}${n})`);
      if (attribute.count !== vertexCount || attribute.itemSize !== 1) {
        throw new Error(`${where}.attributes.${meta.prefix}${n}: ${attribute.count} x ${attribute.itemSize} values for ${vertexCount} vertices, expected SCALAR`);
      }
      const column = new Float32Array(vertexCount);
      for (let v = 0; v < vertexCount; ++v) {
        const value = attribute.getX(v);
        if (!Number.isFinite(value)) throw new Error(`${where}.attributes.${meta.prefix}${n}: vertex ${v} is ${value}`);
        data[(k * vertexCount + v) * groups * 4 + c] = value;
        column[v] = value;
      }
      values.set(n, column);
    }
  }
  if (listed?.checksum !== undefined && offsetChecksum(values) !== listed.checksum) {
    throw new Error(`${where}: its offset attributes hash to ${offsetChecksum(values)}, its mesh's extras.locshade_primitives lists ${listed.checksum}: their values were changed after locshade wrote them`);
  }
  for (const n of names) source.deleteAttribute(n);
  return { groups, deltas, attributes: names.length, firstName: names.sort()[0], ...floatTexture(data, keyframes * vertexCount * groups, maxTextureSize, `${where} offsets`) };
}

// A delta table [{target, key}] (named `where`), keys after the light keys.
function readDeltas(raw, meta, where) {
  if (raw === undefined) return [];
  if (!Array.isArray(raw)) throw new Error(`${where}: expected an array, got ${JSON.stringify(raw)}`);
  const first = meta.keyframes.length + meta.lightKeys.length;
  return raw.map((d, m) => {
    if (!Number.isInteger(d?.target) || d.target < 0 || d.key !== first + m) {
      throw new Error(`${where}[${m}]: expected {"target": index, "key": ${first + m}}, got ${JSON.stringify(d)}`);
    }
    return { target: d.target, key: d.key };
  });
}

// Morph targets' position and normal deltas: [target][vertex][2] texels.
function morphTexture(source, vertexCount, maxTextureSize, where) {
  const positions = source.morphAttributes.position ?? [];
  const normals = source.morphAttributes.normal ?? [];
  if (positions.length === 0) return null;
  if (!source.morphTargetsRelative) throw new Error(`${where}: morph targets must be relative (GLTFLoader makes them so)`);
  const data = new Float32Array(positions.length * vertexCount * 8);
  positions.forEach((delta, t) => {
    for (let v = 0; v < vertexCount; ++v) {
      const at = (t * vertexCount + v) * 8;
      data.set([delta.getX(v), delta.getY(v), delta.getZ(v)], at);
      if (normals[t]) data.set([normals[t].getX(v), normals[t].getY(v), normals[t].getZ(v)], at + 4);
    }
  });
  return { targets: positions.length, normals: normals.length > 0, ...floatTexture(data, positions.length * vertexCount * 2, maxTextureSize, `${where} morph targets`) };
}

// What the player draws for one glTF primitive (shared by the nodes that
// draw the same three.js geometry).
async function preparePrimitive(source, primDef, json, meta, images, maxTextureSize, where, listed) {
  const position = source.getAttribute('position');
  const vertexCount = position.count;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', position);
  const normal = source.getAttribute('normal');
  const normals = normal ? normalizedNormals(attributeArray(normal, 3), vertexCount) : computeNormals(position, source.index);
  geometry.setAttribute('normal', new THREE.BufferAttribute(normals, 3));
  const materialDef = primDef.material !== undefined ? json.materials?.[primDef.material] : undefined;
  const texture = await baseColorTexture(json, materialDef, images);
  const uvName = texture ? (texture.texCoord === 0 ? 'uv' : `uv${texture.texCoord}`) : null;
  const uv = uvName ? source.getAttribute(uvName) ?? null : null;
  const factor = materialDef?.pbrMetallicRoughness?.baseColorFactor;
  geometry.setAttribute('locshadeBaseColor', new THREE.BufferAttribute(vertexBaseColors(vertexCount, factor, texture, uv), 4));
  if (source.getAttribute('skinIndex') && source.getAttribute('skinWeight')) {
    geometry.setAttribute('skinIndex', source.getAttribute('skinIndex'));
    geometry.setAttribute('skinWeight', new THREE.BufferAttribute(skinWeights(source.getAttribute('skinWeight')), 4));
  }
  if (source.index) geometry.setIndex(source.index);
  return {
    geometry,
    vertexCount,
    offsets: offsetTexture(source, meta, vertexCount, maxTextureSize, where, listed),
    morphs: morphTexture(source, vertexCount, maxTextureSize, where),
  };
}

// Decoded base colour images by index, each decoded once.
function imageCache(parser, name) {
  const cache = new Map();
  return (index) => {
    if (!cache.has(index)) {
      const def = parser.json.images?.[index];
      if (def?.bufferView === undefined) {
        throw new Error(`${name}: images[${index}]: only images in bufferViews can be played (locshade's exports embed every image)`);
      }
      cache.set(index, parser.getDependency('bufferView', def.bufferView).then((buffer) => decodeImage(new Uint8Array(buffer), def.mimeType)));
    }
    return cache.get(index);
  };
}

// The animation's tracks, each with an interpolant writing doubles (three.js's
// own buffers are float32) and the binding it drives.
function trackSamplers(gltf, meta, name) {
  if (meta.animation === null) return [];
  const clip = gltf.animations[meta.animation];
  if (!clip) throw new Error(`${meta.where}.animation: ${meta.animation}, but ${name} has ${gltf.animations.length} animation(s)`);
  return clip.tracks.map((track) => ({
    interpolant: track.createInterpolant(new Float64Array(track.getValueSize())),
    binding: new THREE.PropertyBinding(gltf.scene, track.name),
  }));
}

export class LocshadeShot {
  // Use loadShot().
  constructor(gltf, meta, draws, tracks) {
    this.gltf = gltf;
    this.meta = meta;
    this.draws = draws;
    this.tracks = tracks;
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(); // unused by the shaders; three.js wants one
    this.aspect = meta.camera.aspect;
    draws.forEach((draw) => this.scene.add(draw.mesh));
  }

  get fps() {
    return this.meta.fps;
  }

  get frameCount() {
    return this.meta.frameCount;
  }

  // Poses the scene, camera, lights and keyframe blend at `frame` (the
  // export's frames; fractional between them). `aspect`: of the image.
  setFrame(frame, aspect = this.aspect) {
    const time = frame / this.meta.fps;
    for (const { interpolant, binding } of this.tracks) binding.setValue(interpolant.evaluate(time), 0);
    this.gltf.scene.updateMatrixWorld(true);
    // the log's expression tracks over the animation's morph weights
    for (const track of this.meta.expressions) {
      const weight = trackWeight(track, frame);
      for (const draw of this.draws) {
        const { object } = draw;
        if (!object.morphTargetInfluences) continue;
        const t = typeof track.expression === 'number' ? track.expression : object.morphTargetDictionary?.[track.expression];
        if (t !== undefined && t < object.morphTargetInfluences.length) object.morphTargetInfluences[t] = weight;
      }
    }
    const view = frameView(this.meta, frame);
    const viewProj = viewProjection(view.camera, aspect);
    const key = blendKey(this.meta.keyframes, frame);
    const lightWeights = this.lightKeyWeights(view);
    for (const draw of this.draws) this.updateDraw(draw, view, viewProj, key, lightWeights);
  }

  // Per light key, its weight at the frame's direction of its light (0 when
  // that light is not directional): FrameComposer::lightWeights.
  lightKeyWeights(view) {
    const weights = new Array(this.meta.lightKeys.length).fill(0);
    view.lights.forEach((light, l) => {
      if (light.type !== 'directional') return;
      const which = [];
      this.meta.lightKeys.forEach((k, j) => {
        if (k.light === l) which.push(j);
      });
      const w = lightKeyWeights(which.map((j) => this.meta.lightKeys[j].direction), light.direction, this.meta.lightKeyPower);
      which.forEach((j, i) => (weights[j] = w[i]));
    });
    return weights;
  }

  updateDraw(draw, view, viewProj, key, lightWeights) {
    const u = draw.mesh.material.uniforms;
    const object = draw.object;
    u.uViewProj.value.fromArray(viewProj);
    u.uModel.value.copy(object.matrixWorld);
    u.uViewProjModel.value.fromArray(multiply(viewProj, object.matrixWorld.elements));
    // The engine's winding rule (render/toon_pipeline.h, ToonDraw): a node
    // transform that mirrors a primitive it places (rigid or morph-only, not
    // skinned) turns its front faces clockwise. The mesh drawn here has an
    // identity matrix (the shader applies uModel), so three.js cannot see it.
    if (draw.mesh.material.side !== THREE.DoubleSide) {
      const side = !draw.skinned && object.matrixWorld.determinant() < 0 ? THREE.BackSide : THREE.FrontSide;
      if (draw.mesh.material.side !== side) {
        draw.mesh.material.side = side;
        draw.mesh.material.needsUpdate = true;
      }
    }
    u.uEye.value.fromArray(view.camera.eye);
    view.lights.slice(0, MAX_LIGHTS).forEach((light, l) => {
      u.uLightPosition.value[l].set(...light.position, LIGHT_CODES[light.type]);
      u.uLightDirection.value[l].set(...light.direction, 0);
      u.uLightCone.value[l].set(light.cosOuter, light.cosInner, 0, 0);
      u.uLightColor.value[l].set(...light.color, 1);
    });
    if (draw.joints) {
      // engine/scene/pose.cpp jointMatrices: joint world x inverse bind.
      const { bones, boneInverses } = object.skeleton;
      const m = new THREE.Matrix4();
      bones.forEach((bone, j) => draw.joints.image.data.set(m.multiplyMatrices(bone.matrixWorld, boneInverses[j]).elements, j * 16));
      draw.joints.needsUpdate = true;
    }
    if (draw.morphs) {
      const weights = object.morphTargetInfluences ?? [];
      u.uMorphWeights.value.forEach((v4, i) => v4.set(...[0, 1, 2, 3].map((c) => weights[i * 4 + c] ?? 0)));
    }
    u.uKeyA.value = key.a;
    u.uKeyB.value = key.b;
    u.uBlend.value = Math.fround(key.t);
    if (draw.offsets && draw.extraKeys > 0) {
      // the weights as the engine passes them: fp32 (FrameComposer::lightKeyWeights)
      const columns = this.meta.columns;
      let e = 0;
      const set = (keyIndex, perColumn) => {
        u.uExtraKey.value[e] = keyIndex;
        u.uExtraW0.value[e].set(...[0, 1, 2, 3].map((c) => Math.fround(perColumn(c))));
        u.uExtraW1.value[e].set(...[4, 5, 6, 7].map((c) => Math.fround(perColumn(c))));
        ++e;
      };
      const first = this.meta.keyframes.length;
      this.meta.lightKeys.forEach((k, j) => set(first + j, (c) => (c < columns.length && columns[c].light === k.light ? lightWeights[j] : 0)));
      const weights = draw.object.morphTargetInfluences ?? [];
      for (const d of draw.offsets.deltas) {
        const w = Math.fround(weights[d.target] ?? 0);
        set(d.key, (c) => (c < columns.length ? w : 0));
      }
    }
  }

  // Draws the frame set by setFrame into `target` (a WebGLRenderTarget, or
  // null for the canvas) in `view` (VIEW_TOON or VIEW_CLASSES), on the
  // engine's background: transparent black.
  render(renderer, view = VIEW_TOON, target = null) {
    for (const draw of this.draws) draw.mesh.material.uniforms.uView.value = view;
    renderer.setRenderTarget(target);
    renderer.setClearColor(0x000000, 0);
    renderer.clear(true, true, true);
    renderer.render(this.scene, this.camera);
    renderer.setRenderTarget(null);
  }

  // Per primitive drawn: its vertex attributes (at most 5 of WebGL's 16).
  attributeCounts() {
    return this.draws.map((d) => Object.keys(d.mesh.geometry.attributes).length);
  }

  // The offset attribute names as GLTFLoader gave them (three.js 0.187
  // lowercases custom attributes: "_locshade_offset_0").
  offsetAttributeNames() {
    return [...new Set(this.draws.filter((d) => d.offsets).map((d) => d.offsets.firstName))];
  }

  dispose() {
    for (const draw of this.draws) {
      draw.mesh.geometry.dispose();
      draw.mesh.material.dispose();
      for (const t of [draw.offsets?.texture, draw.morphs?.texture, draw.joints]) t?.dispose();
    }
  }
}

// The uniforms that stay fixed for the shot.
function fixedUniforms(material, meta, prepared, object) {
  const u = material.uniforms;
  const s = meta.shading;
  u.uShading.value.set(s.threshold, s.specularThreshold, s.shininess, s.shadeLevel);
  u.uHighlight.value.fromArray(s.highlightColor);
  u.uVertexCount.value = prepared.vertexCount;
  if (prepared.offsets) {
    u.uOffsets.value = prepared.offsets.texture;
    u.uOffsetWidth.value = prepared.offsets.width;
    const diffuse = [-1, -1, -1, -1];
    const specular = [-1, -1, -1, -1];
    meta.columns.forEach((c, i) => {
      if (c.light < MAX_LIGHTS) (c.channel === 0 ? diffuse : specular)[c.light] = i;
    });
    u.uDiffuseColumn.value = diffuse;
    u.uSpecularColumn.value = specular;
  }
  if (prepared.morphs) {
    u.uMorphs.value = prepared.morphs.texture;
    u.uMorphWidth.value = prepared.morphs.width;
  }
  if (object.isSkinnedMesh && prepared.geometry.getAttribute('skinIndex')) {
    const joints = object.skeleton.bones.length;
    const texture = new THREE.DataTexture(new Float32Array(joints * 16), 4, joints, THREE.RGBAFormat, THREE.FloatType);
    texture.minFilter = texture.magFilter = THREE.NearestFilter;
    u.uJoints.value = texture;
    return texture;
  }
  return null;
}

// Loads an export (`buffer`: the .glb's bytes; `name`: for messages).
// `maxTextureSize`: the renderer's (renderer.capabilities.maxTextureSize).
// Throws Error (MetadataError for the metadata) naming the file and field.
export async function loadShot(buffer, name, { maxTextureSize }) {
  let gltf;
  try {
    gltf = await new GLTFLoader().parseAsync(buffer, '');
  } catch (error) {
    throw new Error(`${name}: cannot be read as glTF: ${error.message ?? error}`);
  }
  const { parser } = gltf;
  const json = parser.json;
  const meta = readMetadata(json, gltf.scene.userData, name);
  const images = imageCache(parser, name);
  const prepared = new Map(); // three.js geometry -> preparePrimitive's result
  const objects = [];
  gltf.scene.traverse((object) => {
    if (object.isMesh) objects.push(object);
  });
  const draws = [];
  let found = 0; // offset attributes of the primitives drawn
  for (const object of objects) {
    const ref = parser.associations.get(object);
    if (ref?.meshes === undefined || ref.primitives === undefined) continue;
    const primDef = json.meshes[ref.meshes].primitives[ref.primitives];
    // The engine draws triangle lists only (scene::load skips the rest).
    if ((primDef.mode ?? TRIANGLES) !== TRIANGLES) continue;
    const where = `${name}: meshes[${ref.meshes}].primitives[${ref.primitives}]`;
    if (!prepared.has(object.geometry)) {
      const listed = listedPrimitive(json.meshes[ref.meshes], ref.primitives, `${name}: meshes[${ref.meshes}]`);
      prepared.set(object.geometry, await preparePrimitive(object.geometry, primDef, json, meta, images, maxTextureSize, where, listed));
      found += prepared.get(object.geometry).offsets?.attributes ?? 0;
    }
    const p = prepared.get(object.geometry);
    const skinned = object.isSkinnedMesh === true && p.geometry.getAttribute('skinIndex') !== undefined;
    const material = createToonMaterial({
      lights: Math.min(meta.lights.length, MAX_LIGHTS),
      skinned,
      morphTargets: p.morphs?.targets ?? 0,
      morphNormals: p.morphs?.normals ?? false,
      offsetGroups: p.offsets?.groups ?? 0,
      timeKeys: meta.keyframes.length > 0,
      extraKeys: p.offsets ? meta.lightKeys.length + p.offsets.deltas.length : 0,
      continuous: meta.shading.continuous,
      doubleSided: json.materials?.[primDef.material]?.doubleSided === true,
    });
    const joints = fixedUniforms(material, meta, p, object);
    const mesh = new THREE.Mesh(p.geometry, material);
    mesh.frustumCulled = false; // the engine clips, it does not cull
    mesh.matrixAutoUpdate = false;
    mesh.renderOrder = draws.length; // the engine's instance order decides depth ties
    draws.push({ object, mesh, skinned, joints, offsets: p.offsets, morphs: p.morphs, extraKeys: p.offsets ? meta.lightKeys.length + p.offsets.deltas.length : 0 });
  }
  if (meta.offsetAttributes !== null && found < meta.offsetAttributes) {
    throw new Error(`${meta.where}.offset_attributes: the file should carry ${meta.offsetAttributes} offset attribute(s) and its drawn primitives have ${found}: a tool stripped them and the edit would play as unedited; ${KEEP_ATTRIBUTES_HINT}`);
  }
  return new LocshadeShot(gltf, meta, draws, trackSamplers(gltf, meta, name));
}
