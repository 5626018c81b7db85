#!/usr/bin/env python3
"""What a chunk of a render-farm split costs (docs/farm.md, "Scale on paper"),
measured with the product's own command, `locshade-replay ... --chunk`, and
its own report figures. Prints medians.

1. Start-up per chunk: a one-frame chunk, run REPS times; start-up = the
   process's wall time less its frames_ms (load, device, session and shader
   pipelines, strokes: report totals load_ms, strokes_ms), with Mesa's shader
   cache disabled (MESA_SHADER_CACHE_DISABLE=true: a fresh worker) and warm
   (a cache folder filled by a first run).
2. Per frame: frames_ms / frames of a chunk of --frames frames (warm).
3. Throughput: the same frames as 1 chunk, and as 2 chunks run at once, each
   REPS times; frames per second of wall time.

Usage: bench/farm-bench.py [--replay build/cli/locshade-replay] [--size 1280x720]
         [--frames 24] [--reps 5] [--sample cesiumman|lee]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLES = {
    "cesiumman": ("strokes/cesiumman-animated.json", "assets/CesiumMan/CesiumMan.gltf"),
    "lee": ("strokes/lee-remove-dark.json", "assets/LeePerrySmith/LeePerrySmith.glb"),
}


def start(args, sample, frames, size, out, env):
    log, scene = (os.path.join(ROOT, p) for p in SAMPLES[sample])
    cmd = [args.replay, log, scene, "--frames", frames, "--size", size, "--chunk", "-q", "-o", out]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def finish(proc):
    _, err = proc.communicate()
    if proc.returncode != 0:
        sys.exit(f"farm-bench: locshade-replay failed ({proc.returncode}): {err.decode()}")


def report_of(out, frames):
    first, _, last = frames.partition("-")
    name = f"report.{int(first):04d}.json" if not last else \
        f"report.{int(first):04d}-{int(last):04d}.json"
    with open(os.path.join(out, name)) as f:
        return json.load(f)["totals"]


def one_chunk(args, sample, frames, env, work):
    out = tempfile.mkdtemp(dir=work)
    t0 = time.perf_counter()
    proc = start(args, sample, frames, args.size, out, env)
    finish(proc)
    wall = (time.perf_counter() - t0) * 1000.0
    totals = report_of(out, frames)
    shutil.rmtree(out)
    return wall, totals


def concurrent(args, sample, ranges, env, work):
    outs = [tempfile.mkdtemp(dir=work) for _ in ranges]
    t0 = time.perf_counter()
    procs = [start(args, sample, r, args.size, o, env) for r, o in zip(ranges, outs)]
    for p in procs:
        finish(p)
    wall = time.perf_counter() - t0
    for o in outs:
        shutil.rmtree(o)
    return wall


def med(values):
    return statistics.median(values)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--replay", default=os.path.join(ROOT, "build/cli/locshade-replay"))
    p.add_argument("--size", default="1280x720")
    p.add_argument("--frames", type=int, default=24)
    p.add_argument("--reps", type=int, default=5)
    p.add_argument("--sample", choices=sorted(SAMPLES), default="cesiumman")
    args = p.parse_args()
    work = tempfile.mkdtemp(prefix="farm-bench-")
    try:
        base = dict(os.environ)
        cold = dict(base, MESA_SHADER_CACHE_DISABLE="true")
        warm = dict(base, MESA_SHADER_CACHE_DIR=os.path.join(work, "mesa-cache"))
        warm.pop("MESA_SHADER_CACHE_DISABLE", None)
        one_chunk(args, args.sample, "0", warm, work)  # fills the warm cache
        print(f"farm-bench: {args.sample}, {args.size}, {args.reps} reps, medians "
              f"({os.cpu_count()} CPUs)")
        print(f"{'start-up of a chunk':34} {'wall-frames':>11} {'load':>8} {'strokes':>8} "
              f"{'wall':>8}  (ms)")
        startup = {}
        for name, env in (("shader cache disabled", cold), ("shader cache warm", warm)):
            runs = [one_chunk(args, args.sample, "0", env, work) for _ in range(args.reps)]
            s = med([w - t["frames_ms"] for w, t in runs])
            startup[name] = s
            print(f"  {name:32} {s:11.1f} {med([t['load_ms'] for _, t in runs]):8.1f} "
                  f"{med([t['strokes_ms'] for _, t in runs]):8.1f} {med([w for w, _ in runs]):8.1f}")
        n = args.frames
        runs = [one_chunk(args, args.sample, f"0-{n - 1}", warm, work) for _ in range(args.reps)]
        per_frame = med([t["frames_ms"] / n for _, t in runs])
        print(f"per frame (a chunk of {n}, warm): {per_frame:.1f} ms")
        for name, s in startup.items():
            # start-up at most a tenth of the chunk: s <= 0.1 (s + c f)  <=>  c >= 9 s / f
            print(f"  chunk size for start-up <= 10% ({name}): >= {9 * s / per_frame:.1f} frames")
        half = n // 2
        one = [concurrent(args, args.sample, [f"0-{n - 1}"], warm, work) for _ in range(args.reps)]
        two = [concurrent(args, args.sample, [f"0-{half - 1}", f"{half}-{n - 1}"], warm, work)
               for _ in range(args.reps)]
        print(f"throughput, {n} frames (warm): 1 chunk {n / med(one):.2f} frames/s "
              f"({med(one):.2f} s); 2 concurrent chunks of {half} {n / med(two):.2f} frames/s "
              f"({med(two):.2f} s); ratio {med(one) / med(two):.2f}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
