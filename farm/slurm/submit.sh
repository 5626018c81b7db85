#!/usr/bin/env bash
# Submits a locshade-replay shot to Slurm (docs/farm.md): its chunks as one
# job array, one array task per chunk (farm/slurm/render-chunk.sh), and the
# assemble step as a job that runs once every chunk has succeeded
# (--dependency=afterok; farm/slurm/assemble.sh). Prints both job ids.
# The inputs are the OpenJD template's (farm/openjd/locshade-replay.yaml).
#
# Usage: farm/slurm/submit.sh --log LOG --scene SCENE --out DIR --frames A-B
#          [--chunk-size N] [--size WxH] [--export FILE] [--tasks LIST]
#          [--logs DIR] [--replay PATH] [-- SBATCH_OPTIONS...]
#   --log, --scene   the stroke log and the glTF scene, on storage every node sees
#   --out            the shot's folder on shared storage (frames, report.A-B.json, report.json)
#   --frames A-B     the shot's frames (or one frame A)
#   --chunk-size N   frames per chunk (default 60: docs/farm.md, "Chunk size")
#   --size WxH       image size (default 1280x720)
#   --export FILE    the edited scene, written once by the assemble job
#   --tasks LIST     only these array tasks (chunk indices, e.g. 3 or 0,5-6): retry
#                    failed chunks; a new assemble job follows them
#   --logs DIR       per-task logs (default OUT/logs: render-JOB_TASK.out, assemble-JOB.out)
#   --replay PATH    the locshade-replay the nodes run (default: the one on PATH)
#   after --         passed to both sbatch calls (--partition, --account, --time, ...)
# Output: "render_job=ID chunks=N" and "assemble_job=ID", one per line.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
usage() { sed -n '8,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0; }
fail() { echo "submit.sh: $*" >&2; exit 2; }

log="" scene="" out="" frames="" chunk=60 size=1280x720 export_file="" tasks="" logs="" replay=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --log) log=${2:?}; shift 2 ;;
    --scene) scene=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --frames) frames=${2:?}; shift 2 ;;
    --chunk-size) chunk=${2:?}; shift 2 ;;
    --size) size=${2:?}; shift 2 ;;
    --export) export_file=${2?}; shift 2 ;;
    --tasks) tasks=${2:?}; shift 2 ;;
    --logs) logs=${2:?}; shift 2 ;;
    --replay) replay=${2:?}; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage ;;
    *) fail "unknown argument '$1' (see --help)" ;;
  esac
done
[ -n "$log" ] && [ -n "$scene" ] && [ -n "$out" ] && [ -n "$frames" ] ||
  fail "--log, --scene, --out and --frames are required (see --help)"
# Missing inputs fail here, before anything is queued (each chunk checks again on its node).
[ -f "$log" ] || fail "--log: $log: no such file"
[ -f "$scene" ] || fail "--scene: $scene: no such file"
if [[ "$frames" =~ ^([0-9]+)-([0-9]+)$ ]]; then
  first=$((10#${BASH_REMATCH[1]})) last=$((10#${BASH_REMATCH[2]}))
elif [[ "$frames" =~ ^([0-9]+)$ ]]; then
  first=$((10#$frames)) last=$first
else
  fail "--frames: expected A-B or A, got '$frames'"
fi
[ "$last" -ge "$first" ] || fail "--frames: the range ends before it starts, got '$frames'"
[[ "$chunk" =~ ^[1-9][0-9]*$ ]] || fail "--chunk-size: expected a whole number >= 1, got '$chunk'"
[[ "$size" =~ ^[0-9]+[xX][0-9]+$ ]] || fail "--size: expected WIDTHxHEIGHT, got '$size'"
if [ -z "$replay" ]; then
  replay=$(command -v locshade-replay) || fail "locshade-replay is not on PATH; pass --replay PATH"
fi
[ -x "$replay" ] || fail "--replay: $replay is not an executable"
command -v sbatch >/dev/null || fail "sbatch is not on PATH (Slurm's client, Debian package slurm-client)"

# Absolute paths: a job may start in another folder on another node.
abs() { realpath -m -- "$1"; }
log=$(abs "$log") scene=$(abs "$scene") out=$(abs "$out") replay=$(abs "$replay")
[ -n "$export_file" ] && export_file=$(abs "$export_file")
logs=$(abs "${logs:-$out/logs}")
mkdir -p "$out" "$logs"

count=$(( (last - first) / chunk + 1 ))
array=${tasks:-0-$((count - 1))}
render=$(sbatch --parsable --job-name=locshade-render --array="$array" \
  --output="$logs/render-%A_%a.out" "${extra[@]}" \
  "$here/render-chunk.sh" "$replay" "$log" "$scene" "$out" "$first" "$last" "$chunk" "$size")
render=${render%%;*}
echo "render_job=$render chunks=$count"
# afterok: only when every array task succeeded; a failed chunk cancels this
# job (--kill-on-invalid-dep) instead of leaving it pending for ever.
assemble=$(sbatch --parsable --job-name=locshade-assemble --dependency="afterok:$render" \
  --kill-on-invalid-dep=yes --output="$logs/assemble-%j.out" "${extra[@]}" \
  "$here/assemble.sh" "$replay" "$log" "$scene" "$out" "$first" "$last" "$export_file")
echo "assemble_job=${assemble%%;*}"
