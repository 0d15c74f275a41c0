#!/usr/bin/env python3
"""A simulated log made the way a lab logs one (docs/identify.md, "Worked example: a lab's log").

Reads a CSV of `pbtune simulate` (closed loop; its y_<coordinate> columns are the quantised encoder
readings) and writes it with every input column u_*[...] given Gaussian measurement noise (sd
--noise, N m or N, from --seed) and a delay of --delay samples between the logged input and the
force that acts (the logged u_k is the force acting from sample k + delay on; the last rows repeat
the last input). Deterministic: the same files and options give the same log.
Usage: scripts/lab_log.py SIMULATED.csv LAB.csv [--noise 0.005] [--delay 1] [--seed 1]
"""
import argparse
import csv
import random


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("source")
    ap.add_argument("target")
    ap.add_argument("--noise", type=float, default=0.005, help="N m (N), sd of the input noise")
    ap.add_argument("--delay", type=int, default=1, help="samples between logged input and force")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    if a.source == a.target:
        raise SystemExit("lab_log.py: the output must not overwrite the input")
    rows = list(csv.reader(open(a.source)))
    head, data = rows[0], rows[1:]
    inputs = [i for i, name in enumerate(head) if name.startswith("u_")]
    rng = random.Random(a.seed)
    values = {i: [float(r[i]) for r in data] for i in inputs}
    for k, r in enumerate(data):
        for i in inputs:
            r[i] = "%.9g" % (values[i][min(k + a.delay, len(data) - 1)] + rng.gauss(0.0, a.noise))
    with open(a.target, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows([head] + data)


if __name__ == "__main__":
    main()
