#!/usr/bin/env python3
"""Output error against inverse dynamics on closed-loop logs: one cause at a time
(docs/identify.md, "Closed-loop logs: the cause of output error's bias").

For each noise seed, the shipped rotary-axis excitation run (configs/identify/
rotary_axis_excitation.yaml: a PD loop, 4096-count encoder, 1 kHz) is simulated between 20
set points drawn from the seed, and logged the way a lab logs it: the quantised encoder
reading, the input with Gaussian measurement noise (sd 5 mN m) and a one-sample delay (the
logged u_k is the force acting from sample k + 1 on). Each variant changes one thing (the log
or one output-error setting) and identifies the log with configs/identify/rotary_axis_friction.yaml
(input_delay 0.001 s stated, unless the variant says otherwise) by both methods. Printed, per
variant, method and parameter: the mean over the seeds of (estimate - truth) / std dev (the
bias in units of the reported standard deviation; about +-1/sqrt(seeds) from scatter alone),
the spread of that ratio over the seeds (about 1 when the standard deviations are honest), and
the mean relative error. --json writes the raw estimates.
Usage: scripts/identify_oe_bias_experiment.py [--pbtune build/pbtune] [--seeds 6]
       [--variants base,no_noise,...] [--json FILE]
"""
import argparse
import csv
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TRUTH = {"axis.inertia": 0.02, "axis.viscous": 0.05, "axis.coulomb": 0.03, "axis.offset": 0.005}
NOISE = 0.005  # N m, sd of the input's measurement noise

# name: (log: quantised, input noise, delay in samples), config edits (identify), methods
VARIANTS = {
    "base": ((True, True, 1), {}, ("inverse_dynamics", "output_error")),
    "no_quantisation": ((False, True, 1), {}, ("inverse_dynamics", "output_error")),
    "no_input_noise": ((True, False, 1), {}, ("inverse_dynamics", "output_error")),
    "no_delay": ((True, True, 0), {"input_delay": None}, ("inverse_dynamics", "output_error")),
    "delay_not_stated": ((True, True, 1), {"input_delay": None}, ("inverse_dynamics", "output_error")),
    "smoothing_0.0001": ((True, True, 1), {"smoothing_velocity": 1e-4}, ("output_error",)),
    "smoothing_0.01": ((True, True, 1), {"smoothing_velocity": 1e-2}, ("output_error",)),
    "segments_0.25s": ((True, True, 1), {"segment_duration": 0.25}, ("output_error",)),
    "segments_4s": ((True, True, 1), {"segment_duration": 4.0}, ("output_error",)),
    "substeps_12": ((True, True, 1), {"substeps": 12}, ("output_error",)),
    "states_fixed": ((True, True, 1), {"free_segment_states": False}, ("output_error",)),
    "input_noise_not_modelled": ((True, True, 1), {"input_noise": 0.0}, ("output_error",)),
}


def excitation_config(seed, path):
    """The shipped excitation config with 20 set points drawn from `seed`."""
    text = open(os.path.join(ROOT, "configs", "identify", "rotary_axis_excitation.yaml")).read()
    text = text.replace("plant: ../", "plant: " + os.path.join(ROOT, "configs") + "/")
    head, rest = text.split("  excite:\n", 1)
    tail = rest.split("\n  check:", 1)[1]
    rng = random.Random(seed)
    points = "\n".join("      - {time: %.2f, target: [%.3f]}" % (1.25 * i, rng.uniform(-1.5, 1.5))
                       for i in range(20))
    with open(path, "w") as f:
        f.write(head + "  excite:\n    type: set_points\n    duration: 25.0\n    set_points:\n" + points +
                "\n  check:" + tail)


def write_log(raw, path, quantised, noisy, delay, seed):
    rows = list(csv.reader(open(raw)))
    head, data = rows[0], rows[1:]
    iu, iq, iy = head.index("u_axis[N m]"), head.index("q_axis[rad]"), head.index("y_axis[rad]")
    u = [float(r[iu]) for r in data]
    rng = random.Random(1000 + seed)
    for k, r in enumerate(data):
        r[iu] = repr(u[min(k + delay, len(u) - 1)] + (rng.gauss(0.0, NOISE) if noisy else 0.0))
        if not quantised:
            r[iy] = r[iq]
    with open(path, "w", newline="") as f:
        csv.writer(f).writerows([head] + data)


def identify_config(log, edits, delay, path):
    text = open(os.path.join(ROOT, "configs", "identify", "rotary_axis_friction.yaml")).read()
    text = text.replace("plant: ../", "plant: " + os.path.join(ROOT, "configs") + "/")
    text = text.replace("../../out/rotary_axis_excite.csv", log)
    text = re.sub(r"\nvalidation:\n(  .*\n|    .*\n)*", "\n", text)
    oe = {k: v for k, v in edits.items() if k not in ("input_delay",)}
    if edits.get("input_delay", 0.001 * delay) is not None and delay:
        text += "input_delay: %g  # s\n" % (0.001 * delay)
    if oe:
        text += "output_error:\n" + "".join("  %s: %s\n" % (k, str(v).lower() if isinstance(v, bool) else v)
                                            for k, v in oe.items())
    with open(path, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pbtune", default=os.path.join(ROOT, "build", "pbtune"))
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--methods", default="inverse_dynamics,output_error")
    ap.add_argument("--json")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="pbtune_oe_bias_")
    results = {}
    try:
        for seed in range(1, a.seeds + 1):
            sim = os.path.join(tmp, "excite%d.yaml" % seed)
            excitation_config(seed, sim)
            raw = os.path.join(tmp, "raw%d.csv" % seed)
            subprocess.run([a.pbtune, "simulate", sim, "--scenario", "excite", "-o", raw], check=True,
                           stdout=subprocess.DEVNULL)
            for name in a.variants.split(","):
                (quantised, noisy, delay), edits, methods = VARIANTS[name]
                log = os.path.join(tmp, "log.csv")
                write_log(raw, log, quantised, noisy, delay, seed)
                cfg = os.path.join(tmp, "identify.yaml")
                identify_config(log, edits, delay, cfg)
                for method in [m for m in methods if m in a.methods.split(",")]:
                    report = os.path.join(tmp, "report.json")
                    r = subprocess.run([a.pbtune, "identify", cfg, "--method", method, "--report-json", report],
                                       capture_output=True, text=True)
                    if r.returncode != 0:
                        print("%s seed %d %s: exit %d: %s" % (name, seed, method, r.returncode, r.stderr.strip()),
                              file=sys.stderr)
                        continue
                    j = json.load(open(report))
                    for p in j["parameters"]:
                        results.setdefault(name, {}).setdefault(method, {}).setdefault(p["name"], []).append(
                            (seed, p["estimate"], p["std_dev"]))
            print("seed %d done" % seed, file=sys.stderr)
    finally:
        shutil.rmtree(tmp)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    print("%-26s %-17s %-13s %8s %8s %9s" % ("variant", "method", "parameter", "bias/sd", "spread", "rel[%]"))
    for name, by_method in results.items():
        for method, by_param in by_method.items():
            for pname, runs in by_param.items():
                t = TRUTH[pname]
                z = [(e - t) / s for _, e, s in runs]
                mz = sum(z) / len(z)
                sz = math.sqrt(sum((x - mz) ** 2 for x in z) / max(len(z) - 1, 1))
                rel = 100 * sum((e - t) / t for _, e, _ in runs) / len(runs)
                print("%-26s %-17s %-13s %8.2f %8.2f %9.3f" % (name, method, pname, mz, sz, rel))


if __name__ == "__main__":
    main()
