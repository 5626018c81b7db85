#!/usr/bin/env bash
# What locshade-replay compare costs against the replays it checks, as
# medians of interleaved rounds (docs/ci.md, "Cost"): the sample walk cycle
# (49 frames) and the Lee light orbit (97 frames, 62k vertices) at
# 1280x720, toon and classes. Per round: the replays (report.json
# totals.total_ms), then compare (summary.json ms) on an identical run, on a
# run whose every frame differs (thresholds raised: measured, no diff
# image), and the same with the default thresholds (a diff image per frame).
# The figures are the commands' own. Usage: scripts/bench-compare.sh [ROUNDS]
# (default 5) into build/bench-compare (emptied). Not part of the suite.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
export LOCSHADE_REPLAY="${LOCSHADE_REPLAY:-$root/build/cli/locshade-replay}"
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-$root/build/mesa-cache}"
rounds="${1:-5}"
work="$root/build/bench-compare"
rm -rf "$work" && mkdir -p "$work/edited" && cd "$work"

# summary.json's top-level "ms" (the comparison's own figure).
ms() { sed -n 's/^  "ms": \([0-9.e+-]*\),$/\1/p' "$1"; }
div() { awk -v a="$1" -v b="$2" 'BEGIN {print a / b}'; }

# shot name, log, scene, the log's first stroke radius as written, a larger one
bench() {
  local name=$1 log=$2 scene=$3 from=$4 to=$5
  sed "0,/\"radius\":$from/s//\"radius\":$to/" "$root/strokes/$log" >"edited/$log"
  ! cmp -s "edited/$log" "$root/strokes/$log" || { echo "bench-compare: $log: no radius $from" >&2; exit 1; }
  echo "$name $root/strokes/$log $root/assets/$scene" >"$name.txt"
  echo "$name edited/$log $root/assets/$scene" >"$name-edited.txt"
  bash "$root/scripts/replay-shots.sh" "$name.txt" goldens >/dev/null
  bash "$root/scripts/replay-shots.sh" "$name-edited.txt" edited-run >/dev/null
  local r=() s=() n=() d=()
  for _ in $(seq "$rounds"); do
    bash "$root/scripts/replay-shots.sh" "$name.txt" run >/dev/null
    r+=("$(cat "run/$name/report.json" "run/$name/classes/report.json" |
      sed -n 's/^ *"total_ms": \([0-9.e+-]*\).*/\1/p' | awk '{t += $1} END {print t}')")
    "$LOCSHADE_REPLAY" compare goldens run -o c -q 2>/dev/null
    s+=("$(ms c/summary.json)")
    "$LOCSHADE_REPLAY" compare goldens edited-run -o c -q --max-changed 100 --max-class-changed 100 2>/dev/null
    n+=("$(ms c/summary.json)")
    "$LOCSHADE_REPLAY" compare goldens edited-run -o c -q 2>/dev/null || true
    d+=("$(ms c/summary.json)")
  done
  local frames
  frames=$(sed -n 's/^  "frames": \([0-9]*\),$/\1/p' c/summary.json)
  median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
  local mr
  mr=$(median "${r[@]}")
  echo "$name ($frames frames, $rounds rounds, medians):"
  printf '  %-44s %9.1f ms (%5.2f ms a frame)\n' "replays, toon + classes" "$mr" "$(div "$mr" "$frames")"
  for label in "compare, identical:s" "compare, every frame differs, no diff image:n" "compare, every frame fails, diff images:d"; do
    local text=${label%%:*} key=${label##*:} m
    case $key in s) m=$(median "${s[@]}") ;; n) m=$(median "${n[@]}") ;; d) m=$(median "${d[@]}") ;; esac
    printf '  %-44s %9.1f ms (%5.2f ms a frame, %5.1fx under the replays)\n' "$text" "$m" \
      "$(div "$m" "$frames")" "$(div "$mr" "$m")"
  done
  rm -rf goldens run edited-run c
}
bench walk cesiumman-animated.json CesiumMan/CesiumMan.gltf 0.045 0.06
bench orbit lee-light-orbit.json LeePerrySmith/LeePerrySmith.glb 0.015 0.02
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
