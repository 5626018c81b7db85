"""Blender's glTF importer against a locshade export (docs/export-metadata.md, readers).

Run with the Python that has `bpy` (scripts/blender-test.sh makes one):
    python check_import.py EXPORT.glb [EXPORT.glb ...]
For each export it imports the file with bpy.ops.import_scene.gltf into an
empty scene and checks, per mesh, against the file's own accessors (read
here from the GLB, not through Blender):
  - every `_LOCSHADE_OFFSET_<n>` attribute exists under that exact name, on
    the POINT domain, as FLOAT;
  - its values equal the accessor's, bit for bit (float32 bytes);
  - vertex order: Blender's vertex i is glTF vertex i (positions equal after
    Blender's Y-up -> Z-up axis change, (x, y, z) -> (x, -z, y), to 1e-6 of
    the mesh's extent);
  - the scene's custom property `locshade` is the file's extras.locshade
    (version and attribute_prefix).
Exit status 0 when every check passes, 1 otherwise (each failure printed).
"""

import json
import struct
import sys

import bpy
import numpy as np

PREFIX = "_LOCSHADE_OFFSET_"


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2 or length != len(data):
        raise ValueError(f"{path}: not a glTF 2.0 binary")
    offset, doc, binary = 12, None, b""
    while offset < length:
        chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
        chunk = data[offset + 8 : offset + 8 + chunk_length]
        if chunk_type == 0x4E4F534A:  # JSON
            doc = json.loads(chunk)
        elif chunk_type == 0x004E4942:  # BIN
            binary = chunk
        offset += 8 + chunk_length
    return doc, binary


def accessor_array(doc, binary, index):
    """The accessor's values as float32 (count, components); FLOAT only."""
    a = doc["accessors"][index]
    if a["componentType"] != 5126:
        raise ValueError(f"accessor {index}: componentType {a['componentType']}, expected FLOAT")
    components = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[a["type"]]
    view = doc["bufferViews"][a["bufferView"]]
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    stride = view.get("byteStride", 4 * components)
    count = a["count"]
    raw = np.frombuffer(binary, dtype=np.uint8, count=stride * (count - 1) + 4 * components,
                        offset=start)
    rows = np.lib.stride_tricks.as_strided(raw, shape=(count, 4 * components),
                                           strides=(stride, 1))
    return np.ascontiguousarray(rows).view("<f4").reshape(count, components)


def check(path):
    failures = []
    doc, binary = read_glb(path)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)

    # the scene's custom property
    expected = doc.get("extras", {}).get("locshade")
    scene = bpy.context.scene
    if "locshade" not in scene.keys():
        failures.append("the scene has no custom property 'locshade'")
    else:
        got = scene["locshade"].to_dict() if hasattr(scene["locshade"], "to_dict") else scene["locshade"]
        for key in ("version", "attribute_prefix"):
            if got.get(key) != expected.get(key):
                failures.append(f"scene['locshade'][{key!r}] is {got.get(key)!r}, "
                                f"the file has {expected.get(key)!r}")

    # Blender mesh data by the glTF mesh's name (one Blender mesh per glTF
    # mesh; locshade's exports give each edited mesh one primitive)
    meshes_by_name = {}
    for obj in bpy.data.objects:
        if obj.type == "MESH":
            meshes_by_name.setdefault(obj.data.name, obj.data)
    checked = 0
    for m_index, mesh in enumerate(doc.get("meshes", [])):
        offsets = sorted(
            {name for p in mesh["primitives"] for name in p["attributes"] if name.startswith(PREFIX)})
        if not offsets:
            continue
        if len(mesh["primitives"]) != 1:
            failures.append(f"mesh {m_index}: {len(mesh['primitives'])} primitives; this check "
                            "handles one per edited mesh")
            continue
        prim = mesh["primitives"][0]
        name = mesh.get("name", f"Mesh_{m_index}")
        data = meshes_by_name.get(name)
        if data is None:
            failures.append(f"mesh {m_index} ({name!r}): no Blender mesh of that name "
                            f"(have {sorted(meshes_by_name)})")
            continue
        positions = accessor_array(doc, binary, prim["attributes"]["POSITION"]).astype(np.float64)
        if len(data.vertices) != len(positions):
            failures.append(f"{name}: Blender has {len(data.vertices)} vertices, the file "
                            f"{len(positions)} (vertices merged or split)")
            continue
        co = np.empty(len(data.vertices) * 3, dtype=np.float32)
        data.vertices.foreach_get("co", co)
        co = co.reshape(-1, 3).astype(np.float64)
        yup = np.stack([co[:, 0], co[:, 2], -co[:, 1]], axis=1)  # Blender Z-up -> glTF Y-up
        extent = float(np.max(np.ptp(positions, axis=0))) or 1.0
        worst = float(np.max(np.abs(yup - positions)))
        if worst > 1e-6 * extent:
            failures.append(f"{name}: vertex positions differ by up to {worst:g} "
                            f"(extent {extent:g}): vertex order is not glTF's")
        for attribute in offsets:
            values = accessor_array(doc, binary, prim["attributes"][attribute])[:, 0]
            a = data.attributes.get(attribute)
            if a is None:
                failures.append(f"{name}: no attribute {attribute!r} "
                                f"(have {sorted(x.name for x in data.attributes)})")
                continue
            if a.domain != "POINT" or a.data_type != "FLOAT":
                failures.append(f"{name}.{attribute}: domain {a.domain}, type {a.data_type}; "
                                "expected POINT, FLOAT")
                continue
            got = np.empty(len(a.data), dtype=np.float32)
            a.data.foreach_get("value", got)
            if got.tobytes() != values.astype("<f4").tobytes():
                differing = int(np.count_nonzero(got.view(np.uint32) != values.view(np.uint32)))
                failures.append(f"{name}.{attribute}: {differing} of {len(got)} values differ "
                                "from the file's bits")
            checked += 1
    if checked == 0 and not failures:
        failures.append("no _LOCSHADE_OFFSET_ attribute in the file")
    return checked, failures


def main(paths):
    ok = True
    for path in paths:
        checked, failures = check(path)
        if failures:
            ok = False
            for f in failures:
                print(f"blender-test: {path}: {f}")
        else:
            print(f"blender-test: {path}: {checked} offset attribute(s) bit for bit, POINT/FLOAT, "
                  f"glTF vertex order, scene['locshade'] present (Blender {bpy.app.version_string})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
