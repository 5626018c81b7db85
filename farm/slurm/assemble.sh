#!/usr/bin/env bash
# The assemble job of farm/slurm/submit.sh (after every chunk succeeded):
# checks and merges the chunks into OUT/report.json and writes EXPORT once.
# Usage (sbatch does it): assemble.sh REPLAY LOG SCENE OUT FIRST LAST EXPORT
set -euo pipefail
[ $# -eq 7 ] || { echo "assemble.sh: expected 7 arguments, got $#" >&2; exit 2; }
replay=$1 log=$2 scene=$3 out=$4 first=$5 last=$6 export_file=$7
echo "assemble of job ${SLURM_JOB_ID:-?}: frames $first-$last on $(hostname)"
exec "$replay" assemble "$out" --frames "$first-$last" --strokes "$log" --scene "$scene" \
  --export "$export_file"
