#!/usr/bin/env bash
# One array task of farm/slurm/submit.sh: renders chunk SLURM_ARRAY_TASK_ID of
# the shot, frames FIRST + i*CHUNK onward, CHUNK of them (fewer in the last).
# Usage (sbatch does it): render-chunk.sh REPLAY LOG SCENE OUT FIRST LAST CHUNK SIZE
set -euo pipefail
[ $# -eq 8 ] || { echo "render-chunk.sh: expected 8 arguments, got $#" >&2; exit 2; }
replay=$1 log=$2 scene=$3 out=$4 first=$5 last=$6 chunk=$7 size=$8
i=${SLURM_ARRAY_TASK_ID:?render-chunk.sh: not a task of a Slurm job array}
a=$((first + i * chunk))
b=$((a + chunk - 1))
[ "$b" -le "$last" ] || b=$last
[ "$a" -le "$last" ] || { echo "render-chunk.sh: task $i starts past frame $last" >&2; exit 2; }
echo "chunk $i of job ${SLURM_ARRAY_JOB_ID:-?}: frames $a-$b on $(hostname)"
# exec: the signal of a scancel or a time limit reaches locshade-replay itself;
# whatever it has not finished stays a temporary, never a partial frame.
exec "$replay" "$log" "$scene" --frames "$a-$b" --chunk --size "$size" -o "$out"
