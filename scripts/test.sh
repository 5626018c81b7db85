#!/usr/bin/env bash
# The whole test suite, in three stages (each fails the script on any error):
#  1. install what is missing, build with warnings as errors into ./build, and
#     run every CTest test (GPU suites under the Khronos validation layer in
#     core, synchronization and GPU-assisted modes), then the browser test:
#     the web player's frames against the engine's in headless Chromium
#     (scripts/browser-test.sh), and Blender's glTF importer against the
#     exports (scripts/blender-test.sh; bpy from PyPI, skipped without it),
#     and the render farm: the OpenJD job template under openjd-cli
#     (scripts/openjd-test.sh) and farm/slurm/submit.sh on a one-node Slurm
#     cluster started for it (scripts/slurm-test.sh), each against one run;
#  2. the same suite built with AddressSanitizer + UBSan (scripts/sanitize.sh,
#     CMake preset `asan`, into ./build-asan);
#  3. fuzzing, time-boxed: replays the saved corpus and every past crash, then
#     fuzzes each target for 60 s (scripts/fuzz.sh, into ./build-fuzz).
# Usage: scripts/test.sh [--quick]   (--quick: stage 1 only)
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
  esac
done
bash scripts/install-deps.sh
bash scripts/build.sh
# Keep Mesa's shader cache inside the build folder (tests must not write
# elsewhere), and give glibc's allocator the trim threshold the CLI sets.
export MESA_SHADER_CACHE_DIR="$PWD/build/mesa-cache"
export GLIBC_TUNABLES=glibc.malloc.trim_threshold=268435456
ctest --test-dir build --output-on-failure -j2 --timeout 600
echo "== test.sh: the web player against the engine in headless Chromium"
bash scripts/browser-test.sh
echo "== test.sh: Blender's glTF importer against the exports (skipped where bpy cannot be installed)"
bash scripts/blender-test.sh
echo "== test.sh: the OpenJD job template: openjd check, openjd run in chunks (skipped where openjd-cli cannot be installed)"
bash scripts/openjd-test.sh
echo "== test.sh: Slurm: a job array of chunks and the assemble job on a local cluster (skipped where Slurm cannot run)"
bash scripts/slurm-test.sh
if [ "$quick" = 1 ]; then exit 0; fi
unset GLIBC_TUNABLES
echo "== test.sh: the suite under AddressSanitizer + UBSan"
bash scripts/sanitize.sh
echo "== test.sh: fuzzing (60 s per target)"
bash scripts/fuzz.sh 60
