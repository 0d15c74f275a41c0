#!/usr/bin/env python3
"""Long excitation logs for the output-error scaling benchmark (docs/identify.md, "Scaling").

Writes, into DIR (default build/long_logs, where bench/identify_bench.cpp looks), copies of the shipped excitation configs
whose `excite` set-point schedule is repeated to DURATION seconds (rotary axis 1000 s, 2DSFJ
300 s by default), runs `pbtune simulate` on each and leaves the CSV logs there:
  DIR/rotary_axis_long.csv, DIR/quanser_2dsfj_long.csv
The logs are large (1 000 001 and 300 001 rows) and are not committed.
Usage: scripts/identify_long_logs.py [--pbtune build/pbtune] [--dir DIR]
       [--rotary-seconds 1000] [--quanser-seconds 300]
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def repeated(src, duration, period):
    """The config text of `src` with scenario `excite` repeated every `period` s up to `duration` s
    and the `check` scenario removed."""
    text = open(src).read()
    head, rest = text.split("scenarios:\n", 1)
    excite = rest.split("\n  check:", 1)[0]
    points = re.findall(r"- \{time: ([0-9.]+), target: (\[[^\]]*\])\}", excite)
    lines = []
    k = 0
    while k * period < duration:
        for t, target in points:
            time = k * period + float(t)
            if time < duration:
                lines.append(f"      - {{time: {time:.2f}, target: {target}}}")
        k += 1
    head = head.replace("plant: ../", "plant: " + os.path.join(ROOT, "configs") + "/")
    head = head.replace("controller: ../", "controller: " + os.path.join(ROOT, "configs") + "/")
    return (head + "scenarios:\n  excite:\n    type: set_points\n"
            f"    duration: {duration}  # s\n    set_points:  # s, target in rad\n" + "\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pbtune", default=os.path.join(ROOT, "build", "pbtune"))
    ap.add_argument("--dir", default=os.path.join(ROOT, "build", "long_logs"))
    ap.add_argument("--rotary-seconds", type=float, default=1000.0)
    ap.add_argument("--quanser-seconds", type=float, default=300.0)
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    cases = [("rotary_axis", a.rotary_seconds, 25.0), ("quanser_2dsfj", a.quanser_seconds, 24.0)]
    for name, duration, period in cases:
        src = os.path.join(ROOT, "configs", "identify", f"{name}_excitation.yaml")
        cfg = os.path.join(a.dir, f"{name}_long.yaml")
        with open(cfg, "w") as f:
            f.write(f"# {name} excitation repeated to {duration} s (scripts/identify_long_logs.py)\n")
            f.write(repeated(src, duration, period))
        out = os.path.join(a.dir, f"{name}_long.csv")
        subprocess.run([a.pbtune, "simulate", cfg, "-o", out, "--max-samples", "2e6"], check=True,
                       stdout=subprocess.DEVNULL)
        print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
