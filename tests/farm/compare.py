#!/usr/bin/env python3
"""Compares a shot rendered in chunks and assembled (SHOT) with one run of the
whole shot (REFERENCE), as the farm stages need (scripts/openjd-test.sh,
scripts/slurm-test.sh): every frame byte for byte, the assembled report's
stroke records equal to the single run's (timings aside), one frame record per
frame, the chunk count, one export equal to the single run's, nothing left.

--partial instead checks what a killed chunk left: every frame present equals
the reference's, and nothing else but temporaries (.tmp-*) is there.

Usage: compare.py REFERENCE SHOT --frames A-B [--chunks N] [--export NAME] [--partial]
Exits 1 naming the first difference found in each check.
"""
import argparse
import json
import os
import sys


def frames_in(folder, first, last):
    return {n for n in os.listdir(folder)
            if n.startswith("frame.") and n.endswith(".png") and first <= int(n[6:-4]) <= last}


def read(path):
    with open(path, "rb") as f:
        return f.read()


def without_timings(strokes):
    return [{k: v for k, v in s.items() if k != "ms"} for s in strokes]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("reference")
    p.add_argument("shot")
    p.add_argument("--frames", required=True)
    p.add_argument("--chunks", type=int)
    p.add_argument("--export")
    p.add_argument("--partial", action="store_true")
    a = p.parse_args()
    first, last = (int(x) for x in a.frames.split("-"))
    errors = []
    ref = frames_in(a.reference, first, last)
    if len(ref) != last - first + 1:
        errors.append(f"{a.reference}: {len(ref)} frames, expected {last - first + 1}")
    shot = frames_in(a.shot, first, last)
    for name in sorted(shot):
        if name not in ref:
            errors.append(f"{a.shot}/{name}: no such frame in the reference")
        elif read(os.path.join(a.shot, name)) != read(os.path.join(a.reference, name)):
            errors.append(f"{a.shot}/{name}: differs from {a.reference}/{name}")
    left = sorted(n for n in os.listdir(a.shot) if n.startswith(".tmp-"))
    if a.partial:
        others = sorted(n for n in os.listdir(a.shot) if os.path.isfile(os.path.join(a.shot, n))
                        and not n.startswith(".tmp-") and n not in shot)
        if others:
            errors.append(f"{a.shot}: files other than frames and temporaries: {others}")
        print(f"compare: {len(shot)} complete frame(s), all equal to the reference's; "
              f"{len(left)} temporar{'y' if len(left) == 1 else 'ies'}; nothing partial")
    else:
        if shot != ref:
            errors.append(f"{a.shot}: missing frames {sorted(ref - shot)}")
        if left:
            errors.append(f"{a.shot}: temporaries left: {left}")
        single = json.loads(read(os.path.join(a.reference, "report.json")))
        merged = json.loads(read(os.path.join(a.shot, "report.json")))
        if without_timings(merged["strokes"]) != without_timings(single["strokes"]):
            errors.append("report.json: the stroke records differ from the single run's")
        if [f["frame"] for f in merged["frames"]] != list(range(first, last + 1)):
            errors.append("report.json: frames[] is not one record per frame of the range")
        for key in ("identity", "keyframes", "frame_count", "views"):
            if merged[key] != single[key]:
                errors.append(f"report.json: {key} differs from the single run's")
        if a.chunks is not None and len(merged.get("chunks", [])) != a.chunks:
            errors.append(f"report.json: {len(merged.get('chunks', []))} chunks, expected {a.chunks}")
        reports = sorted(n for n in os.listdir(a.shot) if n.startswith("report.") and n != "report.json")
        if a.export:
            ref_export = os.path.join(a.reference, a.export)
            shot_export = os.path.join(a.shot, a.export)
            if not os.path.exists(shot_export):
                errors.append(f"{shot_export}: missing")
            elif read(shot_export) != read(ref_export):
                errors.append(f"{shot_export}: differs from {ref_export}")
        exports = sorted(n for n in os.listdir(a.shot) if n.endswith((".glb", ".gltf")))
        if len(exports) != (1 if a.export else 0):
            errors.append(f"{a.shot}: exports {exports}, expected {[a.export] if a.export else []}")
        if not errors:
            print(f"compare: {len(shot)} frames byte-identical, {len(merged['strokes'])} stroke "
                  f"records equal, {len(merged['chunks'])} chunks ({', '.join(reports)}), "
                  f"{'one export equal' if a.export else 'no export'}")
    for e in errors:
        print("compare: " + e, file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
