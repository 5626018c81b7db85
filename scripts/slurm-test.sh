#!/usr/bin/env bash
# farm/slurm/submit.sh on a one-node Slurm cluster started here: munged,
# slurmctld and slurmd (Debian's slurm-wlm 22.05 and munge, installed by
# scripts/install-deps.sh; no systemd: the daemons are started here, on the
# loopback address, and stopped by their PIDs when the script ends). Then:
#  1. a bundled sample in 4 chunks (one job array) and the dependent assemble
#     job equal one run of the whole shot: frames byte for byte, the stroke
#     records, one export (tests/farm/compare.py);
#  2. a chunk whose input is missing on its node fails at once, before any
#     frame, with the message in its log;
#  3. a chunk cancelled mid-frame (scancel) leaves no partial file, its
#     assemble job is cancelled, assemble by hand refuses naming the frames,
#     and the retried chunk (submit.sh --tasks) completes and assembles to
#     the reference's bytes.
# Skipped, saying so, only where Slurm cannot be installed or run (not root).
# Needs ./build (scripts/build.sh). About a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
say() { echo "slurm-test: $*"; }
die() { echo "slurm-test: FAILED: $*" >&2; exit 1; }
skip() { say "SKIPPED: $*"; exit 0; }
replay="$PWD/build/cli/locshade-replay"
[ -x "$replay" ] || die "$replay is missing (run scripts/build.sh)"

tools=(/usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd /usr/bin/sbatch /usr/bin/squeue
       /usr/bin/scancel /usr/bin/sinfo /usr/bin/scontrol)
missing() { for t in "${tools[@]}"; do [ -x "$t" ] || return 0; done; return 1; }
if missing; then
  [ "$(id -u)" -eq 0 ] || skip "Slurm is not installed and this is not root (apt-get install slurm-wlm munge)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge \
    >/dev/null 2>&1 || skip "slurm-wlm and munge could not be installed with apt-get"
  missing && skip "slurm-wlm installed but its tools are not where Debian puts them"
fi
[ "$(id -u)" -eq 0 ] || skip "the daemons run as root here (slurmd starts jobs as their user)"
id munge >/dev/null 2>&1 || skip "the munge user is missing (Debian's munge package creates it)"

# Everything the daemons write lives in one folder, removed at the end.
run=$(mktemp -d /tmp/locshade-slurm.XXXXXX)
chmod 755 "$run"  # munged wants every folder above its socket searchable
pids=()
cleanup() {
  local status=$?
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
  if [ "$status" -ne 0 ]; then
    for f in "$run"/log/*.log "$run"/munge/*.log; do echo "== $f"; tail -20 "$f"; done >&2 2>/dev/null || true
  fi
  rm -rf "$run"
}
trap cleanup EXIT

mkdir -p "$run/munge" "$run/state" "$run/spool" "$run/log"
key=/etc/munge/munge.key
if [ ! -r "$key" ]; then  # the package makes one; make our own where it did not
  key="$run/munge/munge.key"
  dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
  chmod 400 "$key"
fi
chown -R munge: "$run/munge"
runuser -u munge -- /usr/sbin/munged --socket="$run/munge/munge.socket" \
  --pid-file="$run/munge/munged.pid" --log-file="$run/munge/munged.log" \
  --seed-file="$run/munge/munged.seed" --key-file="$key"
for _ in $(seq 50); do [ -s "$run/munge/munged.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$run/munge/munged.pid")")

host=$(hostname -s)
export SLURM_CONF="$run/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=locshade-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$run/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$run/state
SlurmdSpoolDir=$run/spool
SlurmctldPidFile=$run/slurmctld.pid
SlurmdPidFile=$run/slurmd.pid
SlurmctldLogFile=$run/log/slurmctld.log
SlurmdLogFile=$run/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
KillWait=5
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
/usr/sbin/slurmctld -D -f "$SLURM_CONF" >"$run/log/slurmctld.out.log" 2>&1 &
pids+=($!)
/usr/sbin/slurmd -D -f "$SLURM_CONF" -N "$host" >"$run/log/slurmd.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 60); do
  [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -o %t 2>/dev/null)" = idle ] || die "the node did not come up idle: $(sinfo 2>&1)"
say "slurmctld, slurmd and munged up ($(sinfo -h -o '%P %D node(s) %c CPUs %t'))"

state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | cut -d= -f2 | tr '\n' ' '; }
# Waits until none of the jobs is pending or running (5 min at most).
wait_jobs() {
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  die "jobs $* still queued after 5 minutes: $(squeue 2>&1)"
}
job_of() { sed -n "s/^$1=\([0-9]*\).*/\1/p"; }

export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-$PWD/build/mesa-cache}"
work="$PWD/build/slurm-test"
rm -rf "$work"
mkdir -p "$work"
log="$PWD/strokes/cesiumman-animated.json"
scene="$PWD/assets/CesiumMan/CesiumMan.gltf"
size=320x180 frames=0-47

say "the reference: one run of frames $frames at $size"
"$replay" "$log" "$scene" --frames "$frames" --size "$size" -q -o "$work/single" \
  --export "$work/single/edited.glb"

say "1. submit.sh: 4 chunks of 12 as a job array, then the assemble job"
submit() { bash farm/slurm/submit.sh --log "$log" --scene "$scene" --frames "$frames" --size "$size" \
  --chunk-size 12 --replay "$replay" "$@"; }
out=$(submit --out "$work/shot" --export "$work/shot/edited.glb")
echo "$out"
render=$(echo "$out" | job_of render_job) assemble=$(echo "$out" | job_of assemble_job)
wait_jobs "$render" "$assemble"
[ "$(state "$render")" = "COMPLETED " ] || die "render array $render: $(state "$render")"
[ "$(state "$assemble")" = "COMPLETED " ] || die "assemble job $assemble: $(state "$assemble")"
ls "$work/shot/logs/render-${render}_"{0,1,2,3}.out "$work/shot/logs/assemble-$assemble.out" >/dev/null
python3 tests/farm/compare.py "$work/single" "$work/shot" --frames "$frames" --chunks 4 \
  --export edited.glb

say "2. a chunk whose stroke log is missing on its node fails at once"
mkdir -p "$work/missing"
bad=$(sbatch --parsable --array=0 --output="$work/missing/render-%A_%a.out" farm/slurm/render-chunk.sh \
  "$replay" "$work/no-such-log.json" "$scene" "$work/missing" 0 47 12 "$size")
wait_jobs "$bad"
[ "$(state "$bad")" = "FAILED " ] || die "the chunk with a missing log: $(state "$bad"), expected FAILED"
grep -q "no-such-log.json" "$work/missing/render-${bad}_0.out" ||
  die "its log does not name the missing file: $(cat "$work/missing/render-${bad}_0.out")"
[ -z "$(ls "$work/missing" | grep -v '^render-')" ] || die "it wrote: $(ls "$work/missing")"
say "   it failed at once: $(grep error "$work/missing/render-${bad}_0.out")"

say "3. scancel a chunk mid-frame: no partial file, assemble refuses, the retry completes"
out=$(submit --out "$work/killed" --export "$work/killed/edited.glb" --chunk-size 48)
echo "$out"
render=$(echo "$out" | job_of render_job) assemble=$(echo "$out" | job_of assemble_job)
for _ in $(seq 1200); do
  ls "$work/killed" 2>/dev/null | grep -q '^frame\.' && break
  sleep 0.05
done
scancel "$render"
wait_jobs "$render" "$assemble"
[ "$(state "$render")" = "CANCELLED " ] || die "the cancelled chunk: $(state "$render")"
[ "$(state "$assemble")" = "CANCELLED " ] || die "its assemble job: $(state "$assemble"), expected CANCELLED"
python3 tests/farm/compare.py "$work/single" "$work/killed" --frames "$frames" --partial
if "$replay" assemble "$work/killed" --frames "$frames" >"$work/refused.log" 2>&1; then
  die "assemble after the cancelled chunk succeeded"
fi
grep -q "in no chunk report" "$work/refused.log" || die "assemble's refusal: $(cat "$work/refused.log")"
say "   assemble refused: $(head -c 300 "$work/refused.log")"
[ ! -e "$work/killed/report.json" ] && [ ! -e "$work/killed/edited.glb" ] ||
  die "the refused assemble wrote something"
out=$(submit --out "$work/killed" --export "$work/killed/edited.glb" --chunk-size 48 --tasks 0)
echo "$out"
render=$(echo "$out" | job_of render_job) assemble=$(echo "$out" | job_of assemble_job)
wait_jobs "$render" "$assemble"
[ "$(state "$assemble")" = "COMPLETED " ] || die "the retry's assemble job: $(state "$assemble")"
python3 tests/farm/compare.py "$work/single" "$work/killed" --frames "$frames" --chunks 1 \
  --export edited.glb
say "passed"
