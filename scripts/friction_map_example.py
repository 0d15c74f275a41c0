#!/usr/bin/env python3
"""Writes configs/identify/rotary_axis_friction_map.csv: the example friction map of the shipped
rotary axis (configs/plants/rotary_axis.yaml). Synthetic, not measured: at 14 speeds in each
direction, two runs each, the plant's steady force
    f(v) = offset + sgn(v) (F_c + (F_s - F_c) exp(-(v / v_s)^2)) + D v
plus Gaussian noise of sd 0.5 mN m (a torque sensor's or a current measurement's scatter),
random.Random(14) so the file is reproducible.

    python3 scripts/friction_map_example.py            # rewrite the file
    python3 scripts/friction_map_example.py --check    # exit 1 when the file differs
Standard library only.
"""
import math
import os
import random
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLANT = os.path.join(ROOT, "configs", "plants", "rotary_axis.yaml")
OUT = os.path.join(ROOT, "configs", "identify", "rotary_axis_friction_map.csv")
SPEEDS = [0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 0.8, 1.2, 2.0, 3.0]  # rad/s
NOISE = 5e-4  # N m


def number(text, key):
    return float(re.search(r"%s: \[?([0-9.e+-]+)" % key, text).group(1))


def table():
    text = open(PLANT).read()
    fc, fs = number(text, "coulomb"), number(text, "breakaway")
    vs, off, d = number(text, "stribeck_velocity"), number(text, "offset"), number(text, "damping")
    rng = random.Random(14)
    lines = ["# Example friction map of the rotary axis (configs/plants/rotary_axis.yaml): steady",
             "# speed and the torque that holds it, two constant-velocity runs per speed and",
             "# direction. Synthetic, not measured: the plant's law plus Gaussian noise of sd 0.5 mN m,",
             "# written by scripts/friction_map_example.py.",
             "# Units: speed rad/s, torque N m.",
             "run,speed[rad/s],torque[N m]"]
    run = 0
    for sign in (1.0, -1.0):
        for repeat in range(2):
            for v in SPEEDS:
                run += 1
                f = off + sign * (fc + (fs - fc) * math.exp(-(v / vs) ** 2)) + d * sign * v
                lines.append("%d,%.6g,%.6f" % (run, sign * v, f + rng.gauss(0.0, NOISE)))
    return "\n".join(lines) + "\n"


def main():
    text = table()
    if "--check" in sys.argv:
        if not os.path.exists(OUT) or open(OUT).read() != text:
            sys.exit("friction_map_example.py: %s is out of date (run the script)" % os.path.relpath(OUT, ROOT))
        return
    with open(OUT, "w") as f:
        f.write(text)
    print("wrote", os.path.relpath(OUT, ROOT))


if __name__ == "__main__":
    main()
