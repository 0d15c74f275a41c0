#!/usr/bin/env python3
"""The OE-vs-ID experiment of docs/identify.md ("Closed-loop logs: what a delay does").

Simulates the shipped rotary-axis excitation run (closed loop under PD, 4096-count encoder),
adds Gaussian noise (sd 0.005 N m, seed 1) to the logged input and shifts it so that the logged
u_k is the force acting from sample k + DELAY on (DELAY = 0 and 1 samples), then identifies each
log by inverse dynamics and by output error with configs/identify/rotary_axis_friction.yaml and
prints the four estimates with their standard deviations; the one-sample log is identified once
more with `input_delay: 0.001` (s, one sample) in the config. Work files go to DIR.
Usage: scripts/identify_delay_experiment.py [--pbtune build/pbtune] [--dir /tmp/pbtune_delay]
"""
import argparse
import csv
import os
import random
import shutil
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pbtune", default=os.path.join(ROOT, "build", "pbtune"))
    ap.add_argument("--dir", default="/tmp/pbtune_delay")
    a = ap.parse_args()
    cfgdir = os.path.join(a.dir, "configs")
    if os.path.exists(cfgdir):
        shutil.rmtree(cfgdir)
    shutil.copytree(os.path.join(ROOT, "configs"), cfgdir)
    os.makedirs(os.path.join(a.dir, "out"), exist_ok=True)
    subprocess.run([a.pbtune, "simulate", os.path.join(cfgdir, "identify", "rotary_axis_excitation.yaml"),
                    "--scenario", "excite", "-o", os.path.join(a.dir, "out", "excite.csv")],
                   check=True, stdout=subprocess.DEVNULL)
    for delay in (0, 1):
        random.seed(1)
        rows = list(csv.reader(open(os.path.join(a.dir, "out", "excite.csv"))))
        head, data = rows[0], rows[1:]
        iu = head.index("u_axis[N m]")
        u = [float(r[iu]) for r in data]
        for k, r in enumerate(data):
            r[iu] = repr(u[min(k + delay, len(u) - 1)] + random.gauss(0.0, 0.005))
        log = os.path.join(a.dir, "out", f"delay{delay}.csv")
        with open(log, "w", newline="") as f:
            csv.writer(f).writerows([head] + data)
        text = open(os.path.join(cfgdir, "identify", "rotary_axis_friction.yaml")).read()
        text = text.replace("../../out/rotary_axis_excite.csv", log)
        text = text.replace("../../out/rotary_axis_check.csv", log)
        runs = [(f"delay{delay}", text, "")]
        if delay:
            runs.append((f"delay{delay}_modelled", text + "input_delay: 0.001  # s\n", ", input_delay 0.001 s"))
        for name, body, label in runs:
            cfg = os.path.join(cfgdir, "identify", f"{name}.yaml")
            open(cfg, "w").write(body)
            run(a.pbtune, cfg, delay, label)


def run(pbtune, cfg, delay, label):
        for method in ("inverse_dynamics", "output_error"):
            out = subprocess.run([pbtune, "identify", cfg, "--method", method], check=True,
                                 capture_output=True, text=True).stdout
            print(f"delay {delay} sample(s){label}, {method}:")
            for line in out.splitlines():
                if line.startswith("axis."):
                    f = line.split()
                    unit = " ".join(f[1:-6])
                    print(f"  {f[0]} = {f[-5]} +- {f[-4]} {unit}")


if __name__ == "__main__":
    main()
