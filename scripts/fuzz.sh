#!/usr/bin/env bash
# Fuzzes the stroke-log parser, the glTF loader and the painter's protocol
# with libFuzzer (clang-14, ASan + UBSan + LSan; float-cast-overflow and
# signed-integer-overflow fatal): installs what is missing, builds ./build-fuzz, replays
# the saved corpus and every past crash (tests/fuzz/corpus, tests/fuzz/crashes),
# then fuzzes each target for SECONDS (default 60). Exits non-zero on any crash,
# sanitizer report, leak, timeout or out-of-memory; the input that caused it is
# kept in build-fuzz/fuzz/<target>/ (add it to tests/fuzz/crashes/<target>/
# once fixed, with a unit test).
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2; }

bash scripts/install-deps.sh
fuzz_packages=(clang-14 libclang-rt-14-dev)
missing=()
for p in "${fuzz_packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -ne 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "fuzz: need root to install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build=build-fuzz
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DLOCSHADE_FUZZ=ON -DLOCSHADE_TESTS=OFF -DLOCSHADE_BENCH=OFF >/dev/null
cmake --build "$build" --target fuzz_stroke_log fuzz_gltf fuzz_paint_protocol

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:verify_asan_link_order=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# fuzz_paint_protocol runs the Vulkan loader and lavapipe, which are not
# instrumented and keep allocations they never free: their known leaks are
# suppressed as in scripts/sanitize.sh (the suppressions match only while
# the libraries stay loaded, so dlclose is made a no-op).
cc -O2 -shared -fPIC -o "$build/keep_loaded.so" tests/sanitizers/keep_loaded.c
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0}
export VK_LOADER_DISABLE_DYNAMIC_LIBRARY_UNLOADING=1
export MESA_SHADER_CACHE_DIR="$PWD/$build/mesa-cache"

# target, -max_len (seeds are below 1 KB and 16 KB), -timeout s, -rss_limit_mb, dictionary.
# fuzz_gltf's limits leave room for one accessor at kMaxAccessorValues, which a
# 200-byte file may ask for (about 3.5 GB and 40 s per run under ASan).
# fuzz_paint_protocol: messages up to 16 KB (the seeds are under 1 KB; a
# message of 100,000 samples is the server's to refuse, at 4 MiB), 60 s for
# one input (a stroke over the whole grid under ASan), and the session's GPU
# buffers and lavapipe's in 4 GB.
targets=("stroke_log 8192 10 2048 tests/fuzz/stroke_log.dict"
         "gltf 32768 60 4096 tests/fuzz/gltf.dict"
         "paint_protocol 16384 60 4096 tests/fuzz/paint_protocol.dict")
status=0
summary=()
for entry in "${targets[@]}"; do
  read -r target max_len timeout rss dict <<<"$entry"
  binary="$build/tests/fuzz/fuzz_$target"
  work="$build/fuzz/$target"  # new corpus entries and crash artifacts; the repo is only read
  mkdir -p "$work/corpus"
  common=(-dict="$dict" -max_len="$max_len" -timeout="$timeout" -rss_limit_mb="$rss"
          -artifact_prefix="$work/" -print_final_stats=1)

  preload=()
  # fuzz_paint_protocol: the loader kept loaded (see above), and lavapipe's
  # pools, which a leak check with the device alive cannot see through
  # (tests/sanitizers/lsan-fuzz-lavapipe.supp says why); LSan reads one
  # suppressions file, so the two are joined.
  if [ "$target" = paint_protocol ]; then
    cat tests/sanitizers/lsan.supp tests/sanitizers/lsan-fuzz-lavapipe.supp >"$build/lsan-paint.supp"
    preload=(env "LD_PRELOAD=$PWD/$build/keep_loaded.so"
             "LSAN_OPTIONS=suppressions=$PWD/$build/lsan-paint.supp:print_suppressions=0")
  fi
  echo "== fuzz_$target: replaying the corpus and past crashes"
  if ! "${preload[@]}" "$binary" "${common[@]}" -runs=0 "$work/corpus" "tests/fuzz/corpus/$target" \
       "tests/fuzz/crashes/$target" >"$work/replay.log" 2>&1; then
    tail -n 60 "$work/replay.log"
    echo "fuzz_$target: the saved corpus or a past crash fails (log: $work/replay.log)" >&2
    status=1
    continue
  fi
  echo "== fuzz_$target: fuzzing for ${seconds} s"
  rc=0
  "${preload[@]}" "$binary" "${common[@]}" -max_total_time="$seconds" "$work/corpus" \
    "tests/fuzz/corpus/$target" >"$work/fuzz.log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -n 1)
  cov=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$work/fuzz.log" | tail -n 1)
  if [ "$rc" -ne 0 ]; then
    tail -n 80 "$work/fuzz.log"
    echo "fuzz_$target: FAILED (exit $rc); input saved as $work/{crash,leak,timeout,oom}-*" >&2
    status=1
  fi
  summary+=("fuzz_$target: ${execs:-?} executions in ${seconds} s, ${cov:-?}, exit $rc")
done

echo "== summary"
printf '%s\n' "${summary[@]}"
exit "$status"
