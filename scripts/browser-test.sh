#!/usr/bin/env bash
# The web player against the engine, in headless Chromium: every sample log
# and the 20-keyframe one are replayed by ./build/cli/locshade-replay and
# played by web/player; frames must agree (tests/web/browser-test.mjs says
# how). Then the painter: ./build/cli/locshade-paint driven through its page
# (tests/web/paint-test.mjs), the MToon bake in three-vrm (tests/web/mtoon-test.mjs)
# and the face map in the reference face-map shader (tests/web/facemap-test.mjs). Needs ./build (scripts/build.sh), Debian's chromium and Node.js with
# npm (scripts/install-deps.sh); installs the pinned playwright-core
# (tests/web/package-lock.json) with npm ci when it is missing or stale.
# Output in ./build/browser-test (side-by-side images, summary.json).
# Usage: scripts/browser-test.sh [--images]   (--images: rewrite docs/images/player-*.png,
#        paint-page.png, mtoon-*.png and face-map-*.png)
set -euo pipefail
cd "$(dirname "$0")/.."
images=()
for arg in "$@"; do
  case "$arg" in
    --images) images=(--images docs/images) ;;
    *) echo "usage: scripts/browser-test.sh [--images]" >&2; exit 2 ;;
  esac
done
for tool in node npm; do
  command -v "$tool" >/dev/null 2>&1 ||
    { echo "browser-test: $tool is missing (run scripts/install-deps.sh as root)" >&2; exit 1; }
done
[ -x /usr/bin/chromium ] ||
  { echo "browser-test: /usr/bin/chromium is missing (run scripts/install-deps.sh as root)" >&2; exit 1; }
for bin in locshade-replay locshade-paint; do
  [ -x build/cli/$bin ] ||
    { echo "browser-test: build/cli/$bin is missing (run scripts/build.sh)" >&2; exit 1; }
done
# npm ci only when the installed tree is not the locked one (npm writes
# node_modules/.package-lock.json on install).
if ! cmp -s <(sed -n '/"node_modules\//,$p' tests/web/package-lock.json) \
            <(sed -n '/"node_modules\//,$p' tests/web/node_modules/.package-lock.json 2>/dev/null); then
  (cd tests/web && npm ci --no-audit --no-fund --loglevel=error)
fi
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-$PWD/build/mesa-cache}"
node tests/web/browser-test.mjs --replay build/cli/locshade-replay --out build/browser-test "${images[@]}"
# The painter: locshade-paint's page and protocol (tests/web/paint-test.mjs).
node tests/web/paint-test.mjs --paint build/cli/locshade-paint --replay build/cli/locshade-replay \
  --out build/paint-test "${images[@]}"
node tests/web/mtoon-test.mjs --replay build/cli/locshade-replay --out build/mtoon-test "${images[@]}"
node tests/web/facemap-test.mjs --replay build/cli/locshade-replay --out build/facemap-test "${images[@]}"
# Exports as other tools leave them: the player reads the mesh's delta table and refuses stripped offsets.
node tests/web/roundtrip-test.mjs --replay build/cli/locshade-replay --out build/roundtrip-test
