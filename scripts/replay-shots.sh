#!/usr/bin/env bash
# Replays every shot of a shot list into OUT/NAME (frames and report.json)
# and OUT/NAME/classes (the same frames in --view classes: lit / shade /
# highlight), the layout `locshade-replay compare GOLDENS RUN` pairs. One
# command makes both the goldens and the run to check, so the two always
# share their settings (docs/ci.md).
#
# Usage: scripts/replay-shots.sh SHOTS OUT [--overwrite]
#   SHOTS  one shot a line: NAME LOG SCENE [locshade-replay options...];
#          blank lines and lines starting with # are skipped; paths are
#          relative to the current folder and hold no spaces.
#   OUT    where the shots go (created): OUT/NAME, OUT/NAME/classes.
#   --overwrite  replace frames of another run there (updating goldens).
# LOCSHADE_REPLAY names the binary (default: build/cli/locshade-replay of
# this checkout).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
replay="${LOCSHADE_REPLAY:-$root/build/cli/locshade-replay}"
if [ $# -lt 2 ] || [ $# -gt 3 ] || { [ $# -eq 3 ] && [ "$3" != --overwrite ]; }; then
  echo "usage: scripts/replay-shots.sh SHOTS OUT [--overwrite]" >&2
  exit 2
fi
shots="$1" out="$2"
overwrite=()
[ $# -eq 3 ] && overwrite=(--overwrite)
[ -f "$shots" ] || { echo "replay-shots: $shots: no such shot list" >&2; exit 2; }
[ -x "$replay" ] || { echo "replay-shots: $replay: not built (bash scripts/build.sh)" >&2; exit 2; }
count=0
while read -r name log scene options; do
  case "$name" in '' | '#'*) continue ;; esac
  if [ -z "$scene" ]; then
    echo "replay-shots: $shots: shot '$name': expected NAME LOG SCENE [options]" >&2
    exit 2
  fi
  # shellcheck disable=SC2086  # the options are words by design
  "$replay" "$log" "$scene" $options -o "$out/$name" -q "${overwrite[@]}"
  # shellcheck disable=SC2086
  "$replay" "$log" "$scene" $options --view classes -o "$out/$name/classes" -q "${overwrite[@]}"
  echo "replay-shots: $name -> $out/$name (+ classes)"
  count=$((count + 1))
done <"$shots"
[ "$count" -gt 0 ] || { echo "replay-shots: $shots: no shots" >&2; exit 2; }
