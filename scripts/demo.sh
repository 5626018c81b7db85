#!/usr/bin/env bash
# The main job on a bundled sample: installs what is missing, builds, and
# replays an animated stroke log over the bundled CesiumMan walk cycle into
# ./locshade-out (frames, report.json, edited scene), with the stroke profile.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/cli/locshade-replay strokes/cesiumman-animated.json assets/CesiumMan/CesiumMan.gltf \
  -o locshade-out --size 1280x720 --profile --export locshade-out/edited.glb
