#!/usr/bin/env bash
# The OpenJD job template (farm/openjd/locshade-replay.yaml) as a farm runs it:
# `openjd check`, then `openjd run` of its Assemble step with its dependencies
# (the Render step's chunks) through openjd-sessions, the runtime Deadline
# Cloud's workers use, on a bundled sample in 3 chunks; the result must equal
# one run of the whole shot (tests/farm/compare.py): frames byte for byte,
# stroke records, one export. Then the same without ExportFile (its empty
# default: no export). openjd-cli comes from PyPI into build/openjd-venv
# (farm/openjd/requirements.txt); skipped, saying so, only where it cannot be
# installed. Needs ./build (scripts/build.sh). About 30 s.
set -euo pipefail
cd "$(dirname "$0")/.."
replay="$PWD/build/cli/locshade-replay"
[ -x "$replay" ] || { echo "openjd-test: $replay is missing (run scripts/build.sh)" >&2; exit 1; }
venv="$PWD/build/openjd-venv"
if ! "$venv/bin/openjd" --version >/dev/null 2>&1 ||
   ! "$venv/bin/pip" freeze 2>/dev/null | grep -qx 'openjd-cli==0.8.0'; then
  rm -rf "$venv"
  if ! python3 -m venv "$venv" ||
     ! "$venv/bin/pip" install --quiet --disable-pip-version-check -r farm/openjd/requirements.txt; then
    rm -rf "$venv"
    echo "openjd-test: SKIPPED: openjd-cli could not be installed from PyPI (python3 -m venv + pip)"
    exit 0
  fi
fi
openjd="$venv/bin/openjd"
template=farm/openjd/locshade-replay.yaml
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-$PWD/build/mesa-cache}"
work="$PWD/build/openjd-test"
rm -rf "$work"
mkdir -p "$work"
log="$PWD/strokes/cesiumman-animated.json"
scene="$PWD/assets/CesiumMan/CesiumMan.gltf"
frames=0-9 size=160x90

echo "openjd-test: openjd check $template"
"$openjd" check "$template"

echo "openjd-test: the reference, one run of frames $frames"
"$replay" "$log" "$scene" --frames "$frames" --size "$size" -q -o "$work/single" \
  --export "$work/single/edited.glb"

run() {  # run OUT [more -p KEY=VALUE]: the whole job, Assemble and what it depends on
  local out=$1
  shift
  PATH="$PWD/build/cli:$PATH" "$openjd" run "$template" --step Assemble --run-dependencies \
    -p LogFile="$log" -p SceneFile="$scene" -p OutputDir="$out" -p FrameRange="$frames" \
    -p ChunkSize=4 -p Size="$size" "$@" >"$out.log" 2>&1 ||
    { cat "$out.log"; echo "openjd-test: openjd run failed (log above)" >&2; exit 1; }
}

echo "openjd-test: openjd run: Render in chunks of 4, then Assemble with ExportFile"
run "$work/shot" -p ExportFile="$work/shot/edited.glb"
# OpenJD splits 10 frames in chunks of 4 as 0-3, 4-6, 7-9 (balanced, not 4-4-2).
for range in 0000-0003 0004-0006 0007-0009; do
  [ -f "$work/shot/report.$range.json" ] ||
    { cat "$work/shot.log"; echo "openjd-test: no chunk report.$range.json" >&2; exit 1; }
done
python3 tests/farm/compare.py "$work/single" "$work/shot" --frames "$frames" --chunks 3 \
  --export edited.glb

echo "openjd-test: openjd run without ExportFile (the default: no export)"
run "$work/no-export"
python3 tests/farm/compare.py "$work/single" "$work/no-export" --frames "$frames" --chunks 3
echo "openjd-test: passed"
