"""An export through Blender and back (docs/export-metadata.md, readers).

Run with the Python that has `bpy` (scripts/blender-test.sh makes one):
    python round_trip.py EXPORT.glb KEPT.glb STRIPPED.glb DEFAULTS.glb
Imports EXPORT.glb with Blender's glTF importer into an empty scene, then
exports it three times with Blender's glTF exporter: KEPT.glb with Include
-> Custom Properties and Include -> Attributes checked (export_extras=True,
export_attributes=True), which keeps the extras and the _LOCSHADE_OFFSET_<n>
attributes; STRIPPED.glb with Custom Properties only (Attributes at its
default, off), which keeps the scene's and meshes' extras and drops the
attributes; DEFAULTS.glb with every default, which drops both. What Blender
kept is checked by the importer and the web player (scripts/blender-test.sh).
Exit status 0 when the files were written.
"""

import sys

import bpy


def main(source, kept, stripped, defaults):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=source)
    # export_extras: custom properties, where the importer put the extras
    bpy.ops.export_scene.gltf(filepath=kept, export_format="GLB", export_extras=True,
                              export_attributes=True)
    bpy.ops.export_scene.gltf(filepath=stripped, export_format="GLB", export_extras=True)
    bpy.ops.export_scene.gltf(filepath=defaults, export_format="GLB")
    print(f"blender-test: {source} re-exported by Blender {bpy.app.version_string}: "
          f"{kept} (Custom Properties, Attributes), {stripped} (Custom Properties), "
          f"{defaults} (defaults)")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:5]))
