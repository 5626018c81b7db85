#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UBSan: installs what is
# missing, configures the `asan` preset (CMakePresets.json: -O1 -g, asserts
# on, warnings as errors) into ./build-asan, builds, and runs every CTest test
# (GPU suites under the validation layer in core, sync and gpuav modes).
# Any ASan report, UB or leak in project code fails its test.
# Usage: scripts/sanitize.sh [extra ctest args...], e.g. -R 'render|replay'
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset asan >/dev/null
cmake --build --preset asan

# Mesa (lavapipe, llvmpipe's LLVM JIT), the Vulkan loader and the validation
# layer are not instrumented. They run fine under ASan (no special options
# needed), but the validation layer keeps allocations it never frees. Leak
# detection stays on with only those libraries suppressed
# (tests/sanitizers/lsan.supp); for a suppression to match, the loader must
# not unload them before LeakSanitizer runs at exit, so a preloaded shim makes
# dlclose() a no-op (tests/sanitizers/keep_loaded.c; verify_asan_link_order=0
# lets it sit before libasan, which the test binaries load as a dependency).
cc -O2 -shared -fPIC -o build-asan/keep_loaded.so tests/sanitizers/keep_loaded.c
export LD_PRELOAD="$PWD/build-asan/keep_loaded.so"
export VK_LOADER_DISABLE_DYNAMIC_LIBRARY_UNLOADING=1 # the same, in loaders >= 1.3.261
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:verify_asan_link_order=0:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export MESA_SHADER_CACHE_DIR="$PWD/build-asan/mesa-cache"
ctest --preset asan "$@"
