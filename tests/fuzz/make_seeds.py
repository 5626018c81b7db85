#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/*).

Small hand-made glTF and GLB files covering what scene::load reads (indexed
and non-indexed triangles, every index and attribute component type, sparse
accessors, textures from data: URIs, bufferViews and the fuzz target's
external files, samplers, skins, morph targets, LINEAR/STEP/CUBICSPLINE
animations, cameras, KHR_lights_punctual), plus the small bundled assets and
the sample stroke logs. Run from anywhere; rewrites the seeds it owns.
"""
import base64
import json
import shutil
import struct
import zlib
from pathlib import Path

FUZZ = Path(__file__).resolve().parent
ROOT = FUZZ.parent.parent
GLTF = FUZZ / "corpus" / "gltf"
STROKES = FUZZ / "corpus" / "stroke_log"

FLOAT, U8, U16, U32, I8, I16 = 5126, 5121, 5123, 5125, 5120, 5122
FMT = {FLOAT: "f", U8: "B", U16: "H", U32: "I", I8: "b", I16: "h"}


def png(width, height):
    def chunk(kind, data):
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    rows = b"".join(
        b"\0" + bytes((x * 80, y * 80, 200, 255)[c] for x in range(width) for c in range(4))
        for y in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows, 9)) +
            chunk(b"IEND", b""))


class Builder:
    def __init__(self):
        self.data = bytearray()
        self.doc = {"asset": {"version": "2.0"}, "bufferViews": [], "accessors": []}

    def view(self, raw, **extra):
        while len(self.data) % 4:
            self.data.append(0)
        self.doc["bufferViews"].append(
            {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw), **extra})
        self.data += raw
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, values, ctype, kind, count, **extra):
        raw = struct.pack("<%d%s" % (len(values), FMT[ctype]), *values)
        acc = {"bufferView": self.view(raw), "componentType": ctype, "count": count, "type": kind}
        acc.update(extra)
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def triangle(self, index_type=U16, **attributes):
        pos = self.accessor([0, 0, 0, 1, 0, 0, 0, 1, 0], FLOAT, "VEC3", 3, min=[0, 0, 0],
                            max=[1, 1, 0])
        prim = {"attributes": {"POSITION": pos, **attributes}}
        if index_type is not None:
            prim["indices"] = self.accessor([0, 1, 2], index_type, "SCALAR", 3)
        self.doc["meshes"] = [{"primitives": [prim]}]
        self.doc["nodes"] = [{"mesh": 0}]
        self.doc["scenes"] = [{"nodes": [0]}]
        self.doc["scene"] = 0
        return prim

    def gltf(self, uri=None):
        doc = dict(self.doc)
        doc["buffers"] = [{
            "byteLength": len(self.data),
            "uri": uri or "data:application/octet-stream;base64," +
                   base64.b64encode(bytes(self.data)).decode()
        }]
        return json.dumps(doc, separators=(",", ":")).encode()

    def glb(self):
        doc = dict(self.doc)
        doc["buffers"] = [{"byteLength": len(self.data)}]
        text = json.dumps(doc, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        binary = bytes(self.data) + b"\0" * (-len(self.data) % 4)
        body = (struct.pack("<I4s", len(text), b"JSON") + text +
                struct.pack("<I4s", len(binary), b"BIN\0") + binary)
        return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def seeds():
    out = {}
    b = Builder()
    b.triangle()
    out["triangle.gltf"] = b.gltf()
    out["triangle.glb"] = b.glb()

    b = Builder()
    b.triangle()
    assert len(b.data) == 42
    out["triangle-external.gltf"] = b.gltf("buffer.bin")  # fuzz_gltf.cpp writes these 42 bytes

    b = Builder()
    b.triangle(index_type=U8)
    out["triangle-u8.gltf"] = b.gltf()

    b = Builder()
    b.triangle(index_type=None)
    b.doc["meshes"][0]["primitives"].append({"attributes": {"POSITION": 0}, "mode": 1})
    out["nonindexed-lines.gltf"] = b.gltf()

    b = Builder()
    normal = b.accessor([0, 0, 1] * 3, FLOAT, "VEC3", 3)
    uv = b.accessor([0, 0, 65535, 0, 0, 65535], U16, "VEC2", 3, normalized=True)
    b.triangle(index_type=U32, NORMAL=normal, TEXCOORD_0=uv)
    image = b.view(png(2, 2))
    b.doc["images"] = [{"bufferView": image, "mimeType": "image/png"}]
    b.doc["samplers"] = [{"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}]
    b.doc["textures"] = [{"source": 0, "sampler": 0}]
    b.doc["materials"] = [{
        "pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.5, 1],
                                 "baseColorTexture": {"index": 0, "texCoord": 0}}
    }]
    b.doc["meshes"][0]["primitives"][0]["material"] = 0
    out["textured-bufferview.glb"] = b.glb()
    b.doc["images"] = [{"uri": "image.png"}, {"uri": "image.bmp"}]
    b.doc["textures"] = [{"source": 0}, {"source": 1, "sampler": 0}]
    out["textured-external.gltf"] = b.gltf()
    b.doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png(3, 1)).decode()}]
    b.doc["textures"] = [{"source": 0, "sampler": 0}]
    out["textured-datauri.gltf"] = b.gltf()

    b = Builder()
    b.triangle()
    idx = b.view(struct.pack("<2H", 0, 2))
    val = b.view(struct.pack("<6f", 0, 0, 1, 0, 1, 1))
    b.doc["accessors"][0]["sparse"] = {
        "count": 2,
        "indices": {"bufferView": idx, "componentType": U16},
        "values": {"bufferView": val}
    }
    out["sparse.gltf"] = b.gltf()

    b = Builder()
    b.triangle()
    b.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    b.doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "directional", "color": [1, 1, 1], "intensity": 2},
        {"type": "point", "range": 10},
        {"type": "spot", "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.7}}]}}
    b.doc["cameras"] = [{"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1,
                                                               "zfar": 10}},
                        {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1,
                                                                "aspectRatio": 1.5}}]
    b.doc["nodes"] += [
        {"camera": 1, "translation": [0, 0, 3], "children": [2]},
        {"extensions": {"KHR_lights_punctual": {"light": 0}}, "rotation": [0, 0.7071, 0, 0.7071]},
        {"camera": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]},
        {"extensions": {"KHR_lights_punctual": {"light": 2}}, "scale": [1, 2, 1]},
    ]
    b.doc["scenes"] = [{"nodes": [0, 1, 3, 4]}]
    out["lights-cameras.gltf"] = b.gltf()

    b = Builder()
    joints = b.accessor([0, 1, 0, 0] * 3, U8, "VEC4", 3)
    weights = b.accessor([0.5, 0.5, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0], FLOAT, "VEC4", 3)
    b.triangle(JOINTS_0=joints, WEIGHTS_0=weights)
    ibm = b.accessor([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] * 2, FLOAT, "MAT4", 2)
    times = b.accessor([0, 0.5, 1], FLOAT, "SCALAR", 3, min=[0], max=[1])
    rot = b.accessor([0, 0, 0, 1] * 9, FLOAT, "VEC4", 9)
    trans = b.accessor([0, 0, 0, 0, 1, 0, 1, 1, 0], FLOAT, "VEC3", 3)
    scl = b.accessor([1, 1, 1, 2, 2, 2, 1, 1, 1], FLOAT, "VEC3", 3)
    b.doc["nodes"] = [{"mesh": 0, "skin": 0}, {"children": [2]}, {"translation": [0, 1, 0]}]
    b.doc["scenes"] = [{"nodes": [0, 1]}]
    b.doc["skins"] = [{"joints": [1, 2], "inverseBindMatrices": ibm, "skeleton": 1}]
    b.doc["animations"] = [{"name": "walk", "samplers": [
        {"input": times, "output": rot, "interpolation": "CUBICSPLINE"},
        {"input": times, "output": trans, "interpolation": "STEP"},
        {"input": times, "output": scl}],
        "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}},
                     {"sampler": 1, "target": {"node": 1, "path": "translation"}},
                     {"sampler": 2, "target": {"node": 2, "path": "scale"}}]}]
    out["skin-animation.gltf"] = b.gltf()
    out["skin-animation.glb"] = b.glb()

    b = Builder()
    delta = b.accessor([0, 0, 1] * 3, FLOAT, "VEC3", 3)
    ndelta = b.accessor([0, 0, 0] * 3, FLOAT, "VEC3", 3)
    prim = b.triangle()
    prim["targets"] = [{"POSITION": delta, "NORMAL": ndelta}, {"POSITION": delta}]
    b.doc["meshes"][0]["weights"] = [0.5, 0]
    times = b.accessor([0, 1], FLOAT, "SCALAR", 2)
    w = b.accessor([0, 1, 1, 0], FLOAT, "SCALAR", 4)
    b.doc["animations"] = [{"samplers": [{"input": times, "output": w}],
                            "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}]
    out["morph.gltf"] = b.gltf()

    # The bundled SimpleMorph with its two external buffers embedded.
    morph = json.loads((ROOT / "assets/SimpleMorph/SimpleMorph.gltf").read_text())
    for buffer in morph["buffers"]:
        raw = (ROOT / "assets/SimpleMorph" / buffer["uri"]).read_bytes()
        buffer["uri"] = "data:application/octet-stream;base64," + base64.b64encode(raw).decode()
    out["SimpleMorph-embedded.gltf"] = json.dumps(morph, separators=(",", ":")).encode()
    return out


# Stroke logs using the fields the sample logs do not.
STROKE_LOGS = {
    "spec-example.json": """{"locshade":1,"fps":24,"animation":0,"units":"diagonal",
 "shading":{"threshold":0.5},
 "strokes":[
  {"frame":0,"brush":"dark","radius":0.02,"band":0.03,
   "samples":[{"screen":[0.46,0.38]},{"screen":[0.50,0.39]}]},
  {"frame":24,"brush":"intensity","magnitude":-0.3,"radius":0.03,"samples":[[0.10,1.62,0.08]]},
  {"frame":24,"brush":"smooth","radius":0.05,"iterations":3,
   "samples":[{"vertex":1203},{"vertex":1250}]}]}""",
    "every-field.json": """{"locshade":1,"fps":30.5,"animation":"walk","units":"world",
 "shading":{"threshold":0.4,"specular_threshold":0.95,"shininess":16,"tone":"continuous"},
 "refine":false,
 "lights":[{"type":"point","position":[1,2,3],"color":[1,0.9,0.8],"intensity":2,
   "keys":[{"frame":0,"position":[1,2,3]},{"frame":10,"position":[-1,2,3]}]},
  {"type":"directional","keys":[{"frame":0,"direction":[0,-1,0]},{"frame":5,"direction":[1,0,0]}]}],
 "camera":{"up":[0,1,0],"yfov_deg":40,
  "keys":[{"frame":0,"eye":[0,0,5],"target":[0,0,0]},{"frame":12,"eye":[5,0,0],"up":[0,1,0],
   "yfov_deg":20}]},
 "strokes":[
  {"frame":0,"brush":"light","channel":"specular","light":1,"target":"body","radius":0.1,"band":0,
   "refine":true,"samples":[{"triangle":3,"barycentric":[0.2,0.3,0.5]},{"vertex":7}]},
  {"frame":12,"brush":"smooth","radius":0.2,"strength":1,"iterations":10000,
   "samples":[[0,0,0],[1e-3,2.5e2,-7]]},
  {"frame":12,"brush":"intensity","radius":1e-3,"magnitude":0,"samples":[{"screen":[0,1]}]}]}""",
    "empty.json": """{"locshade":1,"strokes":[]}""",
}


def main():
    GLTF.mkdir(parents=True, exist_ok=True)
    STROKES.mkdir(parents=True, exist_ok=True)
    for name, data in seeds().items():
        (GLTF / name).write_bytes(data)
    for asset in ["SimpleSkin/SimpleSkin.gltf", "BoxAnimated/BoxAnimated.glb",
                  "RiggedSimple/RiggedSimple.glb"]:
        shutil.copy(ROOT / "assets" / asset, GLTF / Path(asset).name)
    for log in sorted((ROOT / "strokes").glob("*.json")):
        shutil.copy(log, STROKES / log.name)
    for name, text in STROKE_LOGS.items():
        (STROKES / name).write_text(text + "\n")


if __name__ == "__main__":
    main()
