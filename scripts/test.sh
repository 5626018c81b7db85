#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds with warnings as
# errors, runs every CTest test (GPU suites under the Khronos validation
# layer in core, synchronization and GPU-assisted modes).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
# Keep Mesa's shader cache inside the build folder (tests must not write
# elsewhere), and give glibc's allocator the trim threshold the CLI sets.
export MESA_SHADER_CACHE_DIR="$PWD/build/mesa-cache"
export GLIBC_TUNABLES=glibc.malloc.trim_threshold=268435456
ctest --test-dir build --output-on-failure -j2 --timeout 600
