#!/usr/bin/env bash
# Blender's glTF importer against locshade's exports: replays three
# logs with --export (a static head, a skinned animated figure, and the
# 20-keyframe log's 80 offset attributes) and checks in Blender 5.0.1's Python
# module that every _LOCSHADE_OFFSET_<n> arrives under its name, on the POINT
# domain, bit for bit and in glTF vertex order, and that the scene carries the
# `locshade` metadata (tests/blender/check_import.py says how). Then the round
# trip: an expression-keyed export (tests/web/logs/morph-sphere-expression.json
# on AnimatedMorphSphere: Blender keeps its geometry, unlike RobotExpressive's
# skins, which it merges and re-poses) imported and re-exported by
# Blender (tests/blender/round_trip.py), with Include -> Custom Properties and
# Attributes, with Custom Properties only, and with every default; the importer
# reads the first bit for bit and refuses the second (replay_export_test's
# BlenderRoundTrip), and the web player plays the first and refuses the others (tests/web/roundtrip-test.mjs, when Node.js,
# Chromium and playwright-core are there).
# bpy comes from PyPI (pinned 5.0.1, ~375 MB download, ~1 GB installed) into
# ./build/bpy-venv, made once with Debian's Python 3.11. Where it cannot be had
# (no network, another Python) the stage is skipped with the reason, not failed:
# the check is meant for machines where bpy can be installed.
# Output in ./build/blender-test.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/cli/locshade-replay ] ||
  { echo "blender-test: build/cli/locshade-replay is missing (run scripts/build.sh)" >&2; exit 1; }
skip() {
  echo "blender-test: skipped: $*" >&2
  exit 0
}
venv=build/bpy-venv
python=/usr/bin/python3
if ! "$venv/bin/python" -c "import bpy" >/dev/null 2>&1; then
  [ -x "$python" ] || skip "$python is missing"
  "$python" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' ||
    skip "bpy 5.0.1 is built for Python 3.11; $python is $("$python" --version 2>&1)"
  rm -rf "$venv"
  "$python" -m venv "$venv" >/dev/null || skip "could not make a virtual environment (python3-venv)"
  timeout 900 "$venv/bin/pip" install --quiet --disable-pip-version-check bpy==5.0.1 ||
    skip "pip could not install bpy 5.0.1 from PyPI"
  "$venv/bin/python" -c "import bpy" >/dev/null 2>&1 || skip "bpy 5.0.1 installed but does not import"
fi
out=build/blender-test
rm -rf "$out"
mkdir -p "$out"
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-$PWD/build/mesa-cache}"
replay() {  # NAME LOG SCENE
  build/cli/locshade-replay "$2" "$3" -o "$out/$1" -q --frames 0 --size 64x36 --export "$out/$1.glb"
}
replay lee strokes/lee-remove-dark.json assets/LeePerrySmith/LeePerrySmith.glb
replay cesiumman strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf
replay keyframes20 tests/web/logs/cesiumman-20-keyframes.json assets/CesiumMan/CesiumMan.gltf
if ! "$venv/bin/python" tests/blender/check_import.py "$out/lee.glb" "$out/cesiumman.glb" \
    "$out/keyframes20.glb" >"$out/log.txt" 2>&1; then
  grep '^blender-test:' "$out/log.txt"

# The round trip.
trip="$out/round-trip"
build/cli/locshade-replay tests/web/logs/morph-sphere-expression.json assets/AnimatedMorphSphere/AnimatedMorphSphere.gltf \
  -o "$trip" -q --frames 0-48:12 --size 1280x720 --view classes --background transparent \
  --export "$trip/export.glb"
if ! "$venv/bin/python" tests/blender/round_trip.py "$trip/export.glb" "$trip/kept.glb" \
    "$trip/stripped.glb" "$trip/defaults.glb" >"$trip/log.txt" 2>&1; then
  cat "$trip/log.txt"
  echo "blender-test: FAILED: Blender's round trip (its log: $trip/log.txt)" >&2
  exit 1
fi
grep '^blender-test:' "$trip/log.txt"
[ -x build/tests/replay_export_test ] ||
  { echo "blender-test: build/tests/replay_export_test is missing (run scripts/build.sh)" >&2; exit 1; }
LOCSHADE_BLENDER_ROUND_TRIP="$trip" LOCSHADE_VALIDATION=off build/tests/replay_export_test \
  --gtest_filter='BlenderRoundTrip.*' --gtest_brief=1 ||
  { echo "blender-test: FAILED: the importer on Blender's round trip" >&2; exit 1; }
echo "blender-test: the importer reads Blender's re-export (Include -> Attributes) bit for bit and refuses its default export"
if command -v node >/dev/null 2>&1 && [ -x /usr/bin/chromium ] && [ -d tests/web/node_modules/playwright-core ]; then
  node tests/web/roundtrip-test.mjs --dir "$trip"
else
  echo "blender-test: the web player's part skipped: needs Node.js, /usr/bin/chromium and tests/web/node_modules (scripts/browser-test.sh installs it)" >&2
fi || cat "$out/log.txt"
  echo "blender-test: FAILED (Blender's log: $out/log.txt)" >&2
  exit 1
fi
grep '^blender-test:' "$out/log.txt"

# The round trip.
trip="$out/round-trip"
build/cli/locshade-replay tests/web/logs/morph-sphere-expression.json assets/AnimatedMorphSphere/AnimatedMorphSphere.gltf \
  -o "$trip" -q --frames 0-48:12 --size 1280x720 --view classes --background transparent \
  --export "$trip/export.glb"
if ! "$venv/bin/python" tests/blender/round_trip.py "$trip/export.glb" "$trip/kept.glb" \
    "$trip/stripped.glb" "$trip/defaults.glb" >"$trip/log.txt" 2>&1; then
  cat "$trip/log.txt"
  echo "blender-test: FAILED: Blender's round trip (its log: $trip/log.txt)" >&2
  exit 1
fi
grep '^blender-test:' "$trip/log.txt"
[ -x build/tests/replay_export_test ] ||
  { echo "blender-test: build/tests/replay_export_test is missing (run scripts/build.sh)" >&2; exit 1; }
LOCSHADE_BLENDER_ROUND_TRIP="$trip" LOCSHADE_VALIDATION=off build/tests/replay_export_test \
  --gtest_filter='BlenderRoundTrip.*' --gtest_brief=1 ||
  { echo "blender-test: FAILED: the importer on Blender's round trip" >&2; exit 1; }
echo "blender-test: the importer reads Blender's re-export (Include -> Attributes) bit for bit and refuses its default export"
if command -v node >/dev/null 2>&1 && [ -x /usr/bin/chromium ] && [ -d tests/web/node_modules/playwright-core ]; then
  node tests/web/roundtrip-test.mjs --dir "$trip"
else
  echo "blender-test: the web player's part skipped: needs Node.js, /usr/bin/chromium and tests/web/node_modules (scripts/browser-test.sh installs it)" >&2
fi
