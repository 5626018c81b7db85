#!/usr/bin/env bash
# docs/ci.md's CI job, run on a bundled sample (CTest runs it as ci_example,
# so the test command runs it): goldens of the sample walk cycle made by
# this build, then the job's steps twice,
#   1. on the same log: compare must pass (exit 0), with no diff image;
#   2. on a changed log (the first stroke's radius 0.045 -> 0.06): compare
#      must fail with exit 3, name the changed frames, write a diff image
#      for each, and a JUnit file that validates against the Jenkins schema.
# Usage: scripts/ci-example.sh [WORK]   (default build/ci-example; emptied)
# LOCSHADE_REPLAY names the binary (default build/cli/locshade-replay).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
export LOCSHADE_REPLAY="${LOCSHADE_REPLAY:-$root/build/cli/locshade-replay}"
work="$(mkdir -p "${1:-$root/build/ci-example}" && cd "${1:-$root/build/ci-example}" && pwd)"
schema="$root/tests/compare/junit-10.xsd"
fail() { echo "ci-example: FAILED: $*" >&2; exit 1; }

# Emptied only when it is this script's own folder (or empty).
if [ -n "$(ls -A "$work")" ] && [ ! -f "$work/.ci-example" ]; then
  fail "$work is not empty and not an earlier ci-example folder"
fi
rm -rf "${work:?}"/*
touch "$work/.ci-example"
mkdir -p "$work/shots"
cd "$work"
# The studio's repository, in small: a log, the rig, a shot list, goldens.
cp "$root/strokes/cesiumman-animated.json" shots/
cat >shots.txt <<SHOTS
# NAME       LOG                               SCENE                                      OPTIONS
cesiumman    shots/cesiumman-animated.json     $root/assets/CesiumMan/CesiumMan.gltf  --frames 0-48:6 --size 640x360
SHOTS
echo "== ci-example: goldens, made by this build"
bash "$root/scripts/replay-shots.sh" shots.txt goldens

# The job's steps (docs/ci.md): replay every shot, compare with the goldens.
ci_job() {
  rm -rf run compare
  bash "$root/scripts/replay-shots.sh" shots.txt run
  set +e
  "$LOCSHADE_REPLAY" compare goldens run -o compare --attachment-base "$work" >compare.out
  code=$?
  set -e
  cat compare.out
}

echo "== ci-example: the job on the same log (must pass)"
ci_job
[ "$code" -eq 0 ] || fail "compare exited $code on an unchanged log (expected 0)"
! ls compare/cesiumman/diff.*.png >/dev/null 2>&1 || fail "diff images written for a passing run"
xmllint --noout --schema "$schema" compare/junit.xml || fail "junit.xml does not validate"

echo "== ci-example: the job on a changed log (one stroke's radius 0.045 -> 0.06; must fail)"
sed -i 's/{"frame":0,"brush":"light","radius":0.045,/{"frame":0,"brush":"light","radius":0.06,/' \
  shots/cesiumman-animated.json
! cmp -s shots/cesiumman-animated.json "$root/strokes/cesiumman-animated.json" ||
  fail "the sample log changed shape: the radius edit matched nothing"
ci_job
[ "$code" -eq 3 ] || fail "compare exited $code on a changed log (expected 3: frames differ)"
grep -q "^note: cesiumman: the stroke log changed since the goldens" compare.out ||
  fail "compare did not say that the log changed"
failed=$(grep -c "^FAIL cesiumman frame " compare.out || true)
[ "$failed" -gt 0 ] || fail "no failing frame named"
for frame in $(sed -n 's/^FAIL cesiumman frame \([0-9]*\):.*/\1/p' compare.out); do
  diff_image=$(printf "compare/cesiumman/diff.%04d.png" "$frame")
  [ -s "$diff_image" ] || fail "frame $frame failed without its diff image $diff_image"
  grep -q "\[\[ATTACHMENT|compare/cesiumman/diff.$(printf %04d "$frame").png\]\]" compare/junit.xml ||
    fail "junit.xml has no attachment for frame $frame"
done
grep -q "failures=\"$failed\"" compare/junit.xml || fail "junit.xml does not count $failed failures"
xmllint --noout --schema "$schema" compare/junit.xml || fail "junit.xml does not validate"
echo "ci-example: passed ($failed changed frame(s) named, each with its diff image; unchanged log passed)"
