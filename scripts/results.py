#!/usr/bin/env python3
"""Regenerates every result README.md and docs/*.md print, from the shipped configs.

    python3 scripts/results.py               # rewrite the generated blocks
    python3 scripts/results.py --check       # exit 1 if a block differs from what pbtune prints now
    python3 scripts/results.py --with-tune   # also the slow blocks (whole tunes, output-error studies)

A generated block sits between `<!-- results:NAME -->` and `<!-- /results:NAME -->` in README.md
or any page of docs/ (a block may appear in several); nothing outside the markers is touched.
Runs `build/pbtune` (or --pbtune PATH) on configs/paper, configs/gains, configs/tune and
configs/identify; where a run needs a variant of a shipped config (a 40 s horizon, quantisation
off, another identify option) the script writes the variant to a temporary folder and says which
key it changed. Every run also checks the docs themselves: each relative link of README.md and
docs/*.md names an existing file (and heading, for #anchor), each repository file named in
inline code exists, and README.md has at most 250 lines. Standard library only.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PBTUNE = os.path.join(ROOT, "build", "pbtune")
TMP = tempfile.mkdtemp(prefix="pbtune_results_")


def run(*args, ok=(0,)):
    r = subprocess.run([PBTUNE, *args], cwd=ROOT, capture_output=True, text=True)
    if r.returncode not in ok:
        sys.exit("results.py: pbtune %s exited %d: %s" % (" ".join(args), r.returncode, r.stderr.strip()))
    return r.stdout


def edited(config, edits):
    """A shipped config's text with textual edits, its plant paths made absolute."""
    text = open(os.path.join(ROOT, config)).read()
    for old, new in edits:
        if old not in text:
            sys.exit("results.py: %r not found in %s" % (old, config))
        text = text.replace(old, new)
    return text.replace("../plants/", os.path.join(ROOT, "configs", "plants") + "/")


def variant(config, edits, name):
    """A copy of a shipped config with textual edits, in the temporary folder."""
    text = edited(config, edits)
    text = text.replace("../gains/", os.path.join(ROOT, "configs", "gains") + "/")
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def metrics(config, scenario):
    """The metrics of one scenario, with the controller's gains under the key "controller"."""
    out = os.path.join(TMP, "m.json")
    run("simulate", config, "--scenario", scenario, "--metrics-json", out)
    j = json.load(open(out))
    os.remove(out)
    m = j["scenarios"][scenario]
    m["controller"] = j["controller"]
    return m


def plant_number(key, coordinate=None):
    """A number of configs/plants/quanser_2dsfj.yaml: `key: x` on the coordinate's line."""
    text = open(os.path.join(ROOT, "configs", "plants", "quanser_2dsfj.yaml")).read()
    line = next(l for l in text.splitlines() if coordinate is None or l.strip().startswith(coordinate + ":"))
    return float(re.search(r"%s: \[?([0-9.e+-]+)" % key, line if coordinate else text).group(1))


def coord(m, name):
    return next(c for c in m["coordinates"] if c["name"] == name)


def inp(m, name):
    return next(c for c in m["inputs"] if c["name"] == name)


def require(condition, claim):
    """The prose states `claim`; stop when the numbers no longer support it."""
    if not condition:
        sys.exit("results.py: the text claims that %s, which no longer holds: rewrite it" % claim)


def g(x, digits=2):
    """x with `digits` significant digits, as a table prints it."""
    if x == 0:
        return "0"
    return "%.*g" % (digits, x)


def pct(x):
    return "%.1f" % x


# ---- blocks ------------------------------------------------------------------------------------

def link(doc, target):
    """A Markdown link target from the document `doc` (relative to the root) to `target` (relative
    to the root, optionally with #anchor)."""
    path, _, anchor = target.partition("#")
    rel = os.path.relpath(os.path.join(ROOT, path), os.path.dirname(os.path.join(ROOT, doc)))
    if rel == os.path.basename(doc) and anchor:
        rel = ""
    return rel + ("#" + anchor if anchor else "")


EXP1 = "docs/results.md#experiment-1-the-lag-compensator-with-two-gains-blue-red"
EXP2 = "docs/results.md#experiment-2-saturated-lag-against-pid-step-and-clamp"
EXP2_CLAMP = "docs/results.md#experiment-2-in-full-the-clamp-scenario"
CASES = [
    ("Exp. 1 blue, K = (0.2, 0.4)", "visible steady-state error", "exp1_blue", "step", EXP1),
    ("Exp. 1 red, K = (0.4, 0.6)", "steady-state error zero", "exp1_red", "step", EXP1),
    ("Exp. 2 sat. lag, step (Fig. 5)", "no overshoot; error almost zero", "exp2_satlag", "step", EXP2),
    ("Exp. 2 PID, step (Fig. 5)", "overshoot; error almost zero", "exp2_pid", "step", EXP2),
    ("Exp. 2 sat. lag, clamp 2 s (Fig. 6)", "no overshoot after release", "exp2_satlag", "clamp", EXP2_CLAMP),
    ("Exp. 2 PID, clamp 2 s (Fig. 6)", "overshoot after release (windup)", "exp2_pid", "clamp", EXP2_CLAMP),
]


def results_table(doc):
    """The paper's experiments; each case links to its discussion in docs/results.md."""
    rows = ["| case | paper (Figs. 3-6) | rig: e_ss link1, link2 [rad] | overshoot [%] | ideal: e_ss [rad] | overshoot [%] |",
            "| --- | --- | --- | --- | --- | --- |"]
    for label, paper, cfg, scen, detail in CASES:
        rig = metrics("configs/paper/%s.yaml" % cfg, scen)
        ideal = metrics("configs/paper/%s_ideal.yaml" % cfg, scen)
        cells = []
        for m in (rig, ideal):
            l1, l2 = coord(m, "link1"), coord(m, "link2")
            cells.append("%s, %s" % (g(l1["steady_state_error_rad"]), g(l2["steady_state_error_rad"])))
            cells.append("%s, %s" % (pct(l1["overshoot_percent"]), pct(l2["overshoot_percent"])))
        rows.append("| [%s](%s) | %s | %s |" % (label, link(doc, detail), paper, " | ".join(cells)))
    return "\n".join(rows)


def experiment1_text():
    blue = metrics("configs/paper/exp1_blue.yaml", "step")
    red = metrics("configs/paper/exp1_red.yaml", "step")
    long_edit = [("duration: 10.0       # s", "duration: 40.0       # s")]
    blue40 = metrics(variant("configs/paper/exp1_blue.yaml", long_edit, "blue40.yaml"), "step")
    red40 = metrics(variant("configs/paper/exp1_red.yaml", long_edit, "red40.yaml"), "step")
    blue_ideal = metrics("configs/paper/exp1_blue_ideal.yaml", "step")
    e = lambda m: coord(m, "link1")["steady_state_error_rad"]
    count = 2 * 3.141592653589793 / plant_number("counts_per_rev")
    fs = plant_number("breakaway", "motor1")  # N m
    kp = red["controller"]["K_P_Nm_per_rad"][0]
    require(e(red40) < fs / kp, "red's 40 s error lies inside its friction band F_s/K_P")
    require(e(blue) > e(blue40), "blue is still settling after 10 s")
    return "\n".join([
        "- **Experiment 1, red against blue.** After 10 s the rig model's link-1 error is %s rad (blue) "
        "against %s rad (red), %.1fx; but blue is still settling then: its ideal run (no friction) "
        "still has %s rad left. Run for 40 s (the same configs with `duration: 40`), blue settles at "
        "%s rad and red at %s rad: the friction effect the larger K removes is %.1fx."
        % (g(e(blue)), g(e(red)), e(blue) / e(red), g(e(blue_ideal)), g(e(blue40)), g(e(red40)), e(blue40) / e(red40)),
        "- **Red keeps an error** in pbtune, where the paper's red reaches zero: %s rad on link 1, "
        "%.0f encoder counts (%.2f mrad each). A stuck motor holds up to F_s / K_P = %s / %s = %s rad "
        "(at rest, the motor sticks while the controller's static push K_P e stays below its breakaway "
        "level F_s); red's error sits inside that band. The rig's real dry friction is not in "
        "the paper; the model's values (docs/simulate.md, model assumptions) are pbtune's guess."
        % (g(e(red40), 3), e(red40) / count, count * 1e3, g(fs), g(kp), g(fs / kp, 3)),
    ])


def experiment2_text():
    sat = metrics("configs/paper/exp2_satlag.yaml", "step")
    pid = metrics("configs/paper/exp2_pid.yaml", "step")
    satc = metrics("configs/paper/exp2_satlag.yaml", "clamp")
    e = lambda m, c: coord(m, c)["steady_state_error_rad"]
    k = sat["controller"]
    kp_lin = k["K_P_Nm_per_rad"][0] * k["alpha_1"][0] * k["beta_1_per_rad"][0]
    fs = plant_number("breakaway", "motor1")  # N m
    bound = k["input_bound_Nm"]
    count = 2 * 3.141592653589793 / plant_number("counts_per_rev")
    cutoff = pid["controller"]["derivative_cutoff_rad_per_s"][1]
    spec = open(os.path.join(ROOT, "configs", "tune", "quanser_2dsfj_satlag.yaml")).read()
    du = re.search(r"input_variation: *\{weight: ([0-9.e+-]+), scale: ([0-9.e+-]+)\}", spec)
    du_weight, du_scale = float(du.group(1)), float(du.group(2))
    q = "sample_rate: 1000    # Hz, controller rate with zero-order hold"
    pid_exact = metrics(variant("configs/paper/exp2_pid.yaml", [(q, "sample_rate: 1000\n  quantisation: false")],
                                "pid_exact.yaml"), "step")
    du_q, du_x = inp(pid, "motor2")["final_variation_Nm_per_s"], inp(pid_exact, "motor2")["final_variation_Nm_per_s"]
    ev = run("evaluate", "configs/tune/quanser_2dsfj_satlag.yaml", "--gains", "configs/paper/exp2_pid.yaml")
    du_cost, total = 0.0, None
    for line in ev.splitlines():
        cols = line.split()
        if cols and cols[0] in ("step", "clamp") and len(cols) == 10:
            du_cost += du_weight * float(cols[8]) / du_scale
        if line.startswith("total cost"):
            total = float(line.split()[2])
    m1, m2 = inp(satc, "motor1"), inp(satc, "motor2")
    kp_blue = metrics("configs/paper/exp1_blue.yaml", "step")["controller"]["K_P_Nm_per_rad"][0]
    long_edit = [("duration: 10.0       # s", "duration: 40.0       # s")]
    sat40 = metrics(variant("configs/paper/exp2_satlag.yaml", long_edit, "sat40.yaml"), "step")
    pid40 = metrics(variant("configs/paper/exp2_pid.yaml", long_edit, "pid40.yaml"), "step")
    require(m2["saturation_fraction"] == 0 and m1["saturation_fraction"] == 0, "the clamp never acts in the sat. lag clamp run")
    require(e(pid40, "link1") < 0.1 * e(pid, "link1"), "over 40 s the PID's integrator removes most of its error")
    require(e(sat40, "link1") <= 1.01 * fs / kp_lin, "the sat. lag's 40 s error lies inside its friction band")
    require(abs(kp_blue - kp_lin) < 0.1 * kp_lin, "Exp. 1 blue and Exp. 2's sat. lag have about the same band")
    require(du_q > 100 * du_x, "quantisation multiplies the PID's input variation")
    return "\n".join([
        "- **Experiment 2's \"almost zero\" steady-state error is not reproduced.** After 10 s the rig "
        "model holds link 1 at %s rad (saturated lag) and %s rad (PID). The saturated lag's linearised "
        "gain on motor 1 is K_P alpha_1 beta_1 = %s N m/rad, so the assumed breakaway %s N m holds "
        "up to %s rad, the same band as Exp. 1 blue's (K_P = %s N m/rad), whose error the paper shows "
        "clearly: one friction level cannot give both figures, and the paper gives none to compare "
        "with (pbtune's was chosen for Experiment 1). Over 40 s (`duration: 40`) the PID's integrator brings link 1 to %s rad, as the "
        "paper reports, while the saturated lag stays at %s rad, inside its friction band: without "
        "integral action only a larger low-frequency gain shrinks the band."
        % (g(e(sat, "link1")), g(e(pid, "link1")), g(kp_lin, 3), g(fs), g(fs / kp_lin, 3), g(kp_blue),
           g(e(pid40, "link1")), g(e(sat40, "link1"))),
        "- **The paper's Exp. 2 gains break their own bound (32) slightly**: K_P alpha_1 + K_I alpha_2 = "
        "(%s, %s) N m against the limits (%s, %s) N m (`pbtune verify` reports `input_bound` "
        "failing). In the clamp run the law's output peaks at %s N m on motor 1 (%.0f %% of its limit) "
        "and %s N m on motor 2 (%.1f %%): close to the limit, but the clamp never acts (at limit %s %% "
        "of the run)." % (g(bound[0], 3), g(bound[1], 3), g(m1["peak_Nm"] / m1["peak_over_limit"]),
                          g(m2["peak_Nm"] / m2["peak_over_limit"]), g(m1["peak_Nm"], 3), 100 * m1["peak_over_limit"], g(m2["peak_Nm"], 4),
                          100 * m2["peak_over_limit"], g(100 * m2["saturation_fraction"])),
        "- **The PID chatters on quantised encoders.** Its derivative filter (%s rad/s) turns each "
        "%.2f mrad encoder step into an input step of G_D w_c times that: over the last second motor 2's "
        "input varies by %s N m/s, against %s N m/s with exact measurements (the same config with "
        "`quantisation: false`). Under the saturated-lag tune spec this chatter is %s of the PID's "
        "cost %s (the `input_variation` term)." % (g(cutoff, 3), count * 1e3, g(du_q, 3), g(du_x, 2), g(du_cost, 3), g(total, 4)),
    ])


def simulate_example(config, scenario):
    out = run("simulate", config, "--scenario", scenario)
    return "```\n$ ./build/pbtune simulate %s --scenario %s\n%s\n```" % (config, scenario, out.rstrip("\n"))


def clamp_table(config):
    out = run("simulate", config, "--scenario", "clamp")
    body = out[out.index("scenario clamp"):]
    return "```\n%s\n```" % body.rstrip("\n")


def verify_example():
    out = run("verify", "configs/gains/example_violates_corollary1.yaml", ok=(1,))
    lines = [l for l in out.splitlines() if l.startswith("FAIL") or "check(s) fail" in l]
    return "```\n$ ./build/pbtune verify configs/gains/example_violates_corollary1.yaml   # failing lines\n%s\n```" % "\n".join(lines)


DESIGNS = [
    ("paper Exp. 1 red lag", "configs/paper/exp1_red.yaml"),
    ("tuned lag", "configs/gains/tuned_lag.yaml"),
    ("paper Exp. 2 saturated lag", "configs/paper/exp2_satlag.yaml"),
    ("tuned saturated lag", "configs/gains/tuned_satlag.yaml"),
    ("paper Exp. 2 PID", "configs/paper/exp2_pid.yaml"),
    ("tuned PID (paper's structure, no anti-windup)", "configs/gains/tuned_pid.yaml"),
    ("tuned PID, back-calculation anti-windup", "configs/gains/tuned_pid_antiwindup.yaml"),
]


def designs_table(doc):
    """Every design priced by `pbtune evaluate` under the saturated-lag tune spec; each links to
    its gain file."""
    rows = ["| design | cost | step: e_ss [mrad], overshoot [%], settling [s] | clamp: e_ss, overshoot, settling | time at limit (step, clamp) |",
            "| --- | --- | --- | --- | --- |"]
    for label, gains in DESIGNS:
        out = run("evaluate", "configs/tune/quanser_2dsfj_satlag.yaml", "--gains", gains)
        parts, total = {}, None
        for line in out.splitlines():
            cols = line.split()
            if cols and cols[0] in ("step", "clamp") and len(cols) == 10:
                parts[cols[0]] = cols
            if line.startswith("total cost"):
                total = float(line.split()[2])
        cell = lambda c: "%s, %s, %.2f" % (g(1e3 * float(c[3])), pct(float(c[4])), float(c[5]))
        rows.append("| [%s](%s) | %.2f | %s | %s | %.0f %%, %.0f %% |" % (
            label, link(doc, gains), total, cell(parts["step"]), cell(parts["clamp"]),
            100 * float(parts["step"][7]), 100 * float(parts["clamp"][7])))
    return "\n".join(rows)


def tune_example():
    """The README's worked example: the main job's tune, as it prints (times vary run to run)."""
    out_path = os.path.join(TMP, "gains.yaml")
    text = run("tune", "configs/tune/quanser_2dsfj_satlag.yaml", "-o", out_path)
    half_count = 3.141592653589793 / plant_number("counts_per_rev")
    e_ss = [float(l.split()[3]) for l in text.splitlines() if l.split()[:1] in (["step"], ["clamp"])]
    require(e_ss and max(e_ss) < half_count, "the tuned design brings the links within half an encoder count")
    run("verify", out_path)  # the README says it passes every check: exit 0
    text = text.replace(out_path, "out/quanser_2dsfj_satlag_gains.yaml")
    return ("```\n$ ./build/pbtune tune configs/tune/quanser_2dsfj_satlag.yaml -o out/quanser_2dsfj_satlag_gains.yaml\n%s\n```"
            % text.rstrip("\n"))


def positions(config):
    """The recorded positions of a config's step scenario: {t: [q of every coordinate]}."""
    out = os.path.join(TMP, "traj.csv")
    run("simulate", config, "--scenario", "step", "-o", out)
    rows = open(out).read().splitlines()
    os.remove(out)
    header = rows[0].split(",")
    cols = [i for i, h in enumerate(header) if h.startswith("q_")]
    return {r.split(",")[0]: [float(r.split(",")[i]) for i in cols] for r in rows[1:]}


ANALYZED = [
    ("paper Exp. 1 red lag", "configs/gains/paper_exp1_red.yaml"),
    ("tuned lag", "configs/gains/tuned_lag.yaml"),
    ("tuned saturated lag (linearisation (34))", "configs/gains/tuned_satlag.yaml"),
    ("paper Exp. 2 PID", "configs/gains/paper_exp2_pid.yaml"),
    ("tuned PID", "configs/gains/tuned_pid.yaml"),
]


def analyze_table():
    """docs/analyze.md: margins of the loop broken at each motor (continuous, and sampled at the
    file's rate with the zero-order hold) and the slowest mode, per design."""
    rows = ["| design | input | gain crossover (rad/s) | phase margin (deg) | delay margin (s) | "
            "gain margin (dB) | sampled: phase margin (deg) | sampled: delay margin (s / samples) | "
            "sampled: gain margin (dB) | slowest mode (1/s) | least damping ratio, sampled (1) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    deg = 180 / 3.141592653589793
    for label, gains in ANALYZED:
        out = os.path.join(TMP, "a.json")
        run("analyze", gains, "--json", out)
        d = json.load(open(out))["designs"][0]
        os.remove(out)
        slowest = max(m["s_real"] for m in d["modes"]["continuous"])
        damping = min(m["damping_ratio"] for m in d["modes"]["sampled"])
        for i, (l, ls) in enumerate(zip(d["loops"], d["sampled_loops"])):
            gm = "inf" if l["gain_margin_dB"] is None else g(l["gain_margin_dB"], 3)
            wc = "none" if l["gain_crossover"] is None else g(l["gain_crossover"], 3)
            pm = "inf" if l["phase_margin"] is None else g(l["phase_margin"] * deg, 3)
            dm = "inf" if l["delay_margin"] is None else g(l["delay_margin"], 3)
            pms = "inf" if ls["phase_margin"] is None else g(ls["phase_margin"] * deg, 3)
            dms = "inf" if ls["delay_margin"] is None else "%s / %s" % (
                g(ls["delay_margin"], 3), g(ls["delay_margin_samples"], 3))
            gms = "inf" if ls["gain_margin_dB"] is None else g(ls["gain_margin_dB"], 3)
            first = i == 0
            rows.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                label if first else "", l["input"], wc, pm, dm, gm, pms, dms, gms,
                g(slowest, 3) if first else "", g(damping, 3) if first else ""))
    return "\n".join(rows)



IDEAL_CONFIGS = sorted(os.path.join(folder, f) for folder in ("configs/paper", "configs/simulate")
                       for f in os.listdir(os.path.join(ROOT, folder)) if f.endswith("_ideal.yaml"))
STEP_LINE = re.compile(r"^(  step: )([0-9.e-]+)", re.M)  # the continuous mode's RK4 step, s


def config_step(config):
    return float(STEP_LINE.search(open(os.path.join(ROOT, config)).read()).group(2))


def finer(config, factor=10):
    """A copy of a shipped ideal config with its RK4 step divided by `factor` (the reference)."""
    text = open(os.path.join(ROOT, config)).read()
    step = config_step(config)
    text = STEP_LINE.sub(lambda m: m.group(1) + repr(step / factor), text, count=1)
    text = text.replace("file: ../", "file: " + os.path.join(ROOT, "configs") + "/")
    path = os.path.join(TMP, "finer_" + os.path.basename(config))
    with open(path, "w") as f:
        f.write(text)
    return path


def all_metrics(config):
    """The metrics of every scenario of a simulate config: {scenario: metrics}."""
    out = os.path.join(TMP, "all.json")
    run("simulate", config, "--metrics-json", out)
    j = json.load(open(out))
    os.remove(out)
    return j["scenarios"]


def same_printed(a, b, digits):
    """The same number at the digits the simulate table prints (%g), or a rounding tie: equal to
    1e-12 relative (settling times are sample instants whose sums of steps differ in the last bits)."""
    if a is None or b is None:
        return a is None and b is None
    return "%.*g" % (digits, a) == "%.*g" % (digits, b) or abs(a - b) <= 1e-12 * max(abs(a), abs(b))


# (label, key, unit, digits the simulate table prints, scale)
STUDY_METRICS = [("e_ss", "steady_state_error_rad", "rad", 3, 1.0),
                 ("overshoot", "overshoot_percent", "%", 3, 1.0),
                 ("settling", "settling_time_s", "s", 3, 1.0),
                 ("IAE", "iae_rad_s", "rad s", 3, 1.0)]


def ideal_step_rows():
    """Every shipped ideal config and scenario at its step and at a step ten times finer: the largest
    difference of each metric and whether every number the simulate table prints is the same."""
    rows = []
    for config in IDEAL_CONFIGS:
        at, ref = all_metrics(config), all_metrics(finer(config))
        for scenario in sorted(at):
            a, r = at[scenario], ref[scenario]
            worst, same = [], True
            for _, key, _, digits, _ in STUDY_METRICS:
                d = 0.0
                for ca, cr in zip(a["coordinates"], r["coordinates"]):
                    same = same and same_printed(ca.get(key), cr.get(key), digits)
                    if ca.get(key) is not None and cr.get(key) is not None:
                        d = max(d, abs(ca[key] - cr[key]))
                worst.append(d)
            d = 0.0
            for ia, ir in zip(a["inputs"], r["inputs"]):
                same = same and same_printed(100 * ia["saturation_fraction"], 100 * ir["saturation_fraction"], 3)
                same = same and same_printed(ia["peak_Nm"], ir["peak_Nm"], 4)
                d = max(d, 100 * abs(ia["saturation_fraction"] - ir["saturation_fraction"]))
            worst.append(d)
            for key in ("H_d_initial_J", "H_d_final_J"):
                if a.get("energy"):
                    same = same and same_printed(a["energy"][key], r["energy"][key], 4)
            same = same and same_printed(a["actuator_work_J"], r["actuator_work_J"], 4)
            rows.append((config, scenario, config_step(config), worst, same))
    return rows


def ideal_step_study():
    rows = ideal_step_rows()
    require(all(r[4] for r in rows), "every printed metric is the same at the shipped step and ten times finer")
    out = ["| config | scenario | step [ms] | reference [ms] | e_ss diff. [rad] | overshoot diff. [%] | settling diff. [s] | IAE diff. [rad s] | at limit diff. [%] | printed the same |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for config, scenario, step, worst, same in rows:
        out.append("| `%s` | %s | %s | %s | %s | yes |" % (
            config, scenario, g(1e3 * step, 3), g(1e2 * step, 3), " | ".join(g(w) for w in worst)))
    return "\n".join(out)


def integration_accuracy():
    """The continuous mode's RK4 step against a step ten times smaller, on the ideal configs."""
    cases = [("exp1_red_ideal", "exp1_red_ideal"), ("exp1_blue_ideal", "blue"), ("exp2_satlag_ideal", "Exp. 2 saturated lag")]
    steps = {config_step("configs/paper/%s.yaml" % name) for name, _ in cases}
    require(len(steps) == 1, "the ideal configs share one RK4 step")
    step = steps.pop()
    errors = []
    for name, _ in cases:
        cfg = "configs/paper/%s.yaml" % name
        at = positions(cfg)
        ref = positions(finer(cfg))
        require(at.keys() == ref.keys() and len(at) > 1000, "both runs record the same instants")
        errors.append(max(abs(a - b) for t in at for a, b in zip(at[t], ref[t])))
    duration = re.search(r"duration: ([0-9.]+)", open(os.path.join(ROOT, "configs/paper/exp1_red_ideal.yaml")).read()).group(1)
    # The trajectory CSV prints 9 significant digits: at |q| <= 2 rad a difference of up to 2e-9 rad
    # can be rounding alone.
    resolution = 2e-9
    names = ", ".join(c[1] for c in cases)
    head = ("- **Integration**: fixed-step RK4. The shipped ideal configs use a %s ms step (`step: %s`): over "
            "their %s s step " % (g(1e3 * step, 3), repr(step), g(float(duration))))
    if max(errors) <= resolution:
        return head + ("(%s) the positions differ from a %s ms reference by at most %.1e rad, which is the "
                       "rounding of the trajectory CSV's 9 significant digits: the step's error is below what "
                       "the CSV resolves." % (names, g(1e2 * step, 3), max(errors)))
    return head + ("the positions differ from a %s ms reference by at most %.1e rad (%s), %.1e (%s), %.1e (%s); "
                   "every metric the simulate table prints is the same ([the study](#the-continuous-step))."
                   % (g(1e2 * step, 3), errors[0], cases[0][1], errors[1], cases[1][1], errors[2], cases[2][1]))


# ---- identify ----------------------------------------------------------------------------------

# identify reads its logs from the temporary folder laid out as the repository (TMP/out/ and
# TMP/configs/identify/), and runs there, so that it prints the paths a user's run prints.
TMP_OUT = os.path.join(TMP, "out")


def excitation_logs(name):
    """The logs of configs/identify/<name>_excitation.yaml (pbtune simulate), in TMP/out/;
    returns simulate's output with the folder shown as out/."""
    os.makedirs(TMP_OUT, exist_ok=True)
    out = run("simulate", "configs/identify/%s_excitation.yaml" % name, "-o", os.path.join(TMP_OUT, name + ".csv"))
    return out.replace(TMP_OUT + "/", "out/")


def identify_run(config, *extra, edits=()):
    """pbtune identify on a shipped identify config (with textual edits), run in the temporary
    folder on the logs of TMP/out/; returns (printed text, report JSON)."""
    text = edited(config, edits)
    os.makedirs(os.path.join(TMP, os.path.dirname(config)), exist_ok=True)
    with open(os.path.join(TMP, config), "w") as f:
        f.write(text)
    report = os.path.join(TMP, "report.json")
    r = subprocess.run([PBTUNE, "identify", config, "--report-json", report, *extra], cwd=TMP,
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("results.py: pbtune identify %s exited %d: %s" % (config, r.returncode, r.stderr.strip()))
    j = json.load(open(report))
    os.remove(report)
    printed = "\n".join(l for l in r.stdout.splitlines() if l != "wrote " + report) + "\n"
    return printed, j


def estimate(report, name):
    return next(p for p in report["parameters"] if p["name"] == name)


def fit_rms(report, use):
    return next(f for f in report["fits"] if f["use"] == use)["rms"]


ROTARY = {}


def rotary():
    """The rotary-axis example: logs, the inverse dynamic fit (printed) and the output-error fit."""
    if not ROTARY:
        ROTARY["simulate"] = excitation_logs("rotary_axis")
        ROTARY["text"], ROTARY["id"] = identify_run("configs/identify/rotary_axis_friction.yaml",
                                                    "-o", "out/rotary_axis_identified.yaml")
        _, ROTARY["oe"] = identify_run("configs/identify/rotary_axis_friction.yaml", "--method", "output_error")
    return ROTARY


def identify_example():
    r = rotary()
    wrote = "\n".join(l for l in r["simulate"].splitlines() if l.startswith("wrote"))
    return ("```\n$ ./build/pbtune simulate configs/identify/rotary_axis_excitation.yaml -o out/rotary_axis.csv\n...\n%s\n"
            "$ ./build/pbtune identify configs/identify/rotary_axis_friction.yaml -o out/rotary_axis_identified.yaml\n%s\n```"
            % (wrote, r["text"].rstrip("\n")))


def identify_truth():
    """How far the rotary axis' estimates lie from the plant the log was made with."""
    r = rotary()
    text = open(os.path.join(ROOT, "configs", "plants", "rotary_axis.yaml")).read()
    truth = {
        "axis.inertia": float(re.search(r"inertia: ([0-9.e+-]+)", text).group(1)),
        "axis.viscous": float(re.search(r"damping: \[([0-9.e+-]+)\]", text).group(1)),
        "axis.coulomb": float(re.search(r"coulomb: ([0-9.e+-]+)", text).group(1)),
        "axis.offset": float(re.search(r"offset: ([0-9.e+-]+)", text).group(1)),
    }
    sigmas = {}
    for name, t in truth.items():
        p = estimate(r["id"], name)
        sigmas[name] = abs(p["estimate"] - t) / p["std_dev"]
    require(max(sigmas.values()) < 3, "every truth of the rotary axis lies within three standard deviations")
    c, oe = estimate(r["id"], "axis.coulomb"), estimate(r["oe"], "axis.coulomb")
    return ("Every truth lies within three standard deviations (inertia %.1f, Coulomb %.1f, viscous %.1f, "
            "bias %.1f of them; Coulomb %s +- %s against %s N m); `--method output_error` gives "
            "%s +- %s N m (its time: [performance.md](performance.md#identification))."
            % (sigmas["axis.inertia"], sigmas["axis.coulomb"], sigmas["axis.viscous"], sigmas["axis.offset"],
               g(c["estimate"], 3), g(c["std_dev"], 1), g(truth["axis.coulomb"]), g(oe["estimate"], 6), g(oe["std_dev"], 1)))


PELICAN = {}
PELICAN_CFG = "configs/identify/pelican_friction.yaml"


def pelican():
    """The Pelican example: its log (pbtune simulate of pelican_excitation.yaml) and the inverse
    dynamic fit, the overlay it names (pelican_payload.yaml) and the URDF copied into the
    temporary folder's configs/ so that the printed paths are a user's."""
    if not PELICAN:
        PELICAN["simulate"] = excitation_logs("pelican")
        for rel in ("configs/identify/pelican_payload.yaml", "configs/robots/pelican_2dof.urdf"):
            os.makedirs(os.path.join(TMP, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(ROOT, rel)) as src, open(os.path.join(TMP, rel), "w") as dst:
                dst.write(src.read())
        PELICAN["text"], PELICAN["id"] = identify_run(PELICAN_CFG, "-o", "out/pelican_identified.yaml")
    return PELICAN


def identify_pelican():
    r = pelican()
    wrote = "\n".join(l for l in r["simulate"].splitlines() if l.startswith("wrote"))
    return ("```\n$ ./build/pbtune simulate configs/identify/pelican_excitation.yaml -o out/pelican.csv\n...\n%s\n"
            "$ ./build/pbtune identify %s -o out/pelican_identified.yaml\n%s\n```"
            % (wrote, PELICAN_CFG, r["text"].rstrip("\n")))


def overlay_levels(path, payload=True):
    """joint -> {key: (positive, negative)} of an overlay's levels as the shipped files write them:
    "friction_coulomb" (a `coulomb: {positive, negative}` on the joint's link), "viscous" (the
    link's `viscous:`, in D) and "friction_viscous" (friction's `viscous:` one level deeper); and
    the payload's mass."""
    text = open(os.path.join(ROOT, path)).read()
    levels, joint = {}, None
    pair = r"(?:\{positive: ([0-9.e+-]+), negative: ([0-9.e+-]+)\}|([0-9.e+-]+))"
    value = lambda m: (float(m.group(1)), float(m.group(2))) if m.group(1) else (float(m.group(3)),) * 2
    for line in text.split("\n"):
        m = re.match(r"^  (\w+):\s*(#.*)?$", line)
        if m:
            joint = m.group(1)
            levels[joint] = {}
            continue
        if joint is None:
            continue
        m = re.search(r"coulomb: " + pair, line)
        if m:
            levels[joint]["friction_coulomb"] = value(m)
        m = re.match(r"^( +)viscous: " + pair, line)
        if m:
            indent = len(m.group(1))
            levels[joint]["friction_viscous" if indent > 6 else "viscous"] = value(
                re.search(r"viscous: " + pair, line))
    mass = float(re.search(r"payload: \{mass: ([0-9.e+-]+)", text).group(1)) if payload else 0.0
    return levels, mass


def identify_pelican_truth():
    """How far the Pelican's estimates lie from the overlay the log was made with."""
    r = pelican()
    levels, payload = overlay_levels("configs/identify/pelican_payload.yaml")
    truth = {"elbow.payload_mass": payload}
    for joint in ("shoulder", "elbow"):
        f = levels[joint]
        for k, side in ((0, "positive"), (1, "negative")):
            truth["%s.coulomb.%s" % (joint, side)] = f["friction_coulomb"][k]
            truth["%s.viscous.%s" % (joint, side)] = f["viscous"][k] + f["friction_viscous"][k]
    sigmas, rel = {}, {}
    for name, t in truth.items():
        p = estimate(r["id"], name)
        sigmas[name] = abs(p["estimate"] - t) / p["std_dev"]
        rel[name] = 100.0 * (p["estimate"] - t) / t
    require(max(sigmas.values()) < 3, "every truth of the Pelican example lies within three standard deviations")
    worst = max(sigmas, key=sigmas.get)
    coulomb = [n for n in truth if ".coulomb." in n]
    m = estimate(r["id"], "elbow.payload_mass")
    return ("Every truth of `configs/identify/pelican_payload.yaml` lies within three standard deviations "
            "(the farthest, %s, %.1f of them); the four Coulomb levels within %.1f %% (%s), the payload "
            "%s +- %s kg against %s kg."
            % (worst, sigmas[worst], max(abs(rel[n]) for n in coulomb),
               ", ".join("%s %+.1f %%" % (n, rel[n]) for n in coulomb),
               g(m["estimate"], 4), g(m["std_dev"], 2), g(payload)))


PELICAN_LINKS = {}
PELICAN_LINKS_CFG = "configs/identify/pelican_links_friction.yaml"


def pelican_links():
    """The Pelican's links example: the log and overlay of the Pelican example (pelican())."""
    if not PELICAN_LINKS:
        pelican()
        PELICAN_LINKS["text"], PELICAN_LINKS["id"] = identify_run(
            PELICAN_LINKS_CFG, "-o", "out/pelican_links_identified.yaml")
    return PELICAN_LINKS


def identify_pelican_links():
    r = pelican_links()
    return ("```\n$ ./build/pbtune identify %s -o out/pelican_links_identified.yaml\n%s\n```"
            % (PELICAN_LINKS_CFG, r["text"].rstrip("\n")))


def urdf_link(text, link):
    """(mass, com z, iyy) of a link's <inertial> in a URDF's text."""
    body = re.search(r'<link name="%s">(.*?)</link>' % link, text, re.S).group(1)
    z = float(re.search(r'<origin xyz="[^ ]+ [^ ]+ ([0-9.e+-]+)"', body).group(1))
    mass = float(re.search(r'<mass value="([0-9.e+-]+)"', body).group(1))
    iyy = float(re.search(r'iyy="([0-9.e+-]+)"', body).group(1))
    return mass, z, iyy


def identify_pelican_links_truth():
    """The links' URDF values and the friction the log was made with, against the estimates."""
    r = pelican_links()
    urdf = open(os.path.join(ROOT, "configs", "robots", "pelican_2dof.urdf")).read()
    m2, c2, i2 = urdf_link(urdf, "link2")
    _, _, i1 = urdf_link(urdf, "link1")
    levels, _ = overlay_levels("configs/identify/pelican_payload.yaml")
    truth = {"elbow.link_mass": m2, "elbow.link_com_z": c2, "elbow.link_iyy": i2, "shoulder.link_iyy": i1}
    for joint in ("shoulder", "elbow"):
        f = levels[joint]
        for k, side in ((0, "positive"), (1, "negative")):
            truth["%s.coulomb.%s" % (joint, side)] = f["friction_coulomb"][k]
            truth["%s.viscous.%s" % (joint, side)] = f["viscous"][k] + f["friction_viscous"][k]
    sigmas = {n: abs(estimate(r["id"], n)["estimate"] - t) / estimate(r["id"], n)["std_dev"] for n, t in truth.items()}
    require(max(sigmas.values()) < 3, "every truth of the Pelican links example lies within three standard deviations")
    worst = max(sigmas, key=sigmas.get)
    links = ["elbow.link_mass", "elbow.link_com_z", "elbow.link_iyy", "shoulder.link_iyy"]
    units = {"elbow.link_mass": "kg", "elbow.link_com_z": "m", "elbow.link_iyy": "kg m^2", "shoulder.link_iyy": "kg m^2"}
    return ("Every truth (the URDF's links, the overlay's friction) lies within three standard deviations "
            "(the farthest, %s, %.1f of them). The links: %s."
            % (worst, sigmas[worst],
               "; ".join("%s %s +- %s against %s %s (%.1f standard deviations)"
                         % (n, g(estimate(r["id"], n)["estimate"], 5), g(estimate(r["id"], n)["std_dev"], 2),
                            g(truth[n], 5), units[n], sigmas[n]) for n in links)))


PUMA = {}
PUMA_CFG = "configs/identify/puma560_friction.yaml"


def puma():
    """The PUMA 560 example: its log and the inverse dynamic fit, the overlay and URDF copied into
    the temporary folder's configs/robots/."""
    if not PUMA:
        PUMA["simulate"] = excitation_logs("puma560")
        for rel in ("configs/robots/puma560.yaml", "configs/robots/puma560.urdf"):
            os.makedirs(os.path.join(TMP, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(ROOT, rel)) as src, open(os.path.join(TMP, rel), "w") as dst:
                dst.write(src.read())
        PUMA["text"], PUMA["id"] = identify_run(PUMA_CFG)
    return PUMA


def identify_puma():
    r = puma()
    wrote = "\n".join(l for l in r["simulate"].splitlines() if l.startswith("wrote"))
    return ("```\n$ ./build/pbtune simulate configs/identify/puma560_excitation.yaml -o out/puma560.csv\n...\n%s\n"
            "$ ./build/pbtune identify %s\n%s\n```" % (wrote, PUMA_CFG, r["text"].rstrip("\n")))


def identify_puma_truth():
    r = puma()
    levels, _ = overlay_levels("configs/robots/puma560.yaml", payload=False)
    text = open(os.path.join(ROOT, "configs", "robots", "puma560.yaml")).read()
    spring = float(re.search(r"joint2:\n    flexible: \{[^}]*damping: ([0-9.e+-]+)\}", text).group(1))
    truth = {"joint2_motor.coulomb.positive": levels["joint2"]["friction_coulomb"][0],
             "joint2_motor.coulomb.negative": levels["joint2"]["friction_coulomb"][1],
             "joint2_motor.viscous": levels["joint2"]["viscous"][0] + spring}
    for joint in ("joint4", "joint5", "joint6"):
        f = levels[joint]
        truth["%s.coulomb.positive" % joint] = f["friction_coulomb"][0]
        truth["%s.coulomb.negative" % joint] = f["friction_coulomb"][1]
        truth["%s.viscous" % joint] = f["viscous"][0]
    sigmas = {n: abs(estimate(r["id"], n)["estimate"] - t) / estimate(r["id"], n)["std_dev"] for n, t in truth.items()}
    rel = {n: 100.0 * abs(estimate(r["id"], n)["estimate"] - t) / t for n, t in truth.items()}
    require(max(sigmas.values()) < 3, "every truth of the PUMA example lies within three standard deviations")
    worst = max(sigmas, key=sigmas.get)
    return ("Every truth of `configs/robots/puma560.yaml` lies within three standard deviations (the farthest, "
            "%s, %.1f of them), every level within %.2f %% of it (joint 2's motor from %d sliding residuals)."
            % (worst, sigmas[worst], max(rel.values()),
               next(row["residuals"] for row in r["id"]["log_settings"][0]["rows"] if row["coordinate"] == "joint2_motor")))


FRICTION_MAP = "configs/identify/rotary_axis_friction_map.yaml"


def friction_map_run(config_text=None):
    """pbtune identify on the shipped friction-map config (or a variant's text, its paths made
    absolute), from the repository's root; returns (printed text, report JSON)."""
    check = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "friction_map_example.py"), "--check"],
                           capture_output=True, text=True)
    if check.returncode != 0:
        sys.exit("results.py: " + check.stderr.strip())
    config = FRICTION_MAP
    if config_text is not None:
        config = os.path.join(TMP, "friction_map_variant.yaml")
        with open(config, "w") as f:
            f.write(config_text.replace("file: rotary_axis_friction_map.csv", "file: " + os.path.join(
                ROOT, "configs", "identify", "rotary_axis_friction_map.csv")))
    report = os.path.join(TMP, "friction_map.json")
    printed = run("identify", config, "--report-json", report)
    j = json.load(open(report))
    os.remove(report)
    return printed.replace(report, "out/friction_map.json"), j


def friction_map_example():
    """The friction map's fit as printed, the points table shortened to its first and last rows."""
    text, _ = friction_map_run()
    lines = text.rstrip("\n").splitlines()
    head = next(i for i, l in enumerate(lines) if "velocity[" in l)
    tail = next(i for i, l in enumerate(lines) if l.startswith("settings (resolved)"))
    shown = lines[:head + 4] + ["  ... (%d rows in all)" % (tail - head - 1)] + lines[tail - 2:]
    return "```\n$ ./build/pbtune identify %s --report-json out/friction_map.json\n%s\n```" % (
        FRICTION_MAP, "\n".join(shown))


def friction_map_truth():
    """The map's estimates against the plant its points were made from, symmetric and per direction."""
    _, j = friction_map_run()
    text = open(os.path.join(ROOT, "configs", "plants", "rotary_axis.yaml")).read()
    truth = {"axis.coulomb": float(re.search(r"coulomb: ([0-9.e+-]+)", text).group(1)),
             "axis.breakaway": float(re.search(r"breakaway: ([0-9.e+-]+)", text).group(1)),
             "axis.stribeck_velocity": float(re.search(r"stribeck_velocity: ([0-9.e+-]+)", text).group(1)),
             "axis.offset": float(re.search(r"offset: ([0-9.e+-]+)", text).group(1)),
             "axis.viscous": float(re.search(r"damping: \[([0-9.e+-]+)\]", text).group(1))}
    params = j["coordinates"][0]["parameters"]
    sig = {p["name"]: abs(p["estimate"] - truth[p["name"]]) / p["std_dev"] for p in params}
    require(max(sig.values()) < 3, "every truth of the friction map lies within three standard deviations")
    src = open(os.path.join(ROOT, FRICTION_MAP)).read()
    src = src.replace("per_direction: false", "per_direction: true")
    src = "\n".join(l for l in src.splitlines() if "offset: {initial" not in l) + "\n"
    src = src.replace("../plants/", os.path.join(ROOT, "configs", "plants") + "/")
    _, jd = friction_map_run(src)
    pd = {(p["name"], p["direction"]): p for p in jd["coordinates"][0]["parameters"]}
    sigd = [abs(p["estimate"] - truth[p["name"]]) / p["std_dev"] for p in pd.values()
            if p["name"] in truth]
    require(max(sigd) < 3, "per direction, every truth lies within three standard deviations")
    cp, cn = pd[("axis.coulomb", "positive")], pd[("axis.coulomb", "negative")]
    return ("Every truth lies within three standard deviations (Coulomb %.1f, breakaway %.1f, Stribeck velocity "
            "%.1f, bias %.1f, viscous %.1f of them). With `per_direction: true` (and the bias, no longer "
            "separable, left at the plant's %s N m) the two directions' Coulomb levels are %s +- %s and "
            "%s +- %s N m, every level within %.1f standard deviations of the truth."
            % (sig["axis.coulomb"], sig["axis.breakaway"], sig["axis.stribeck_velocity"], sig["axis.offset"],
               sig["axis.viscous"], g(truth["axis.offset"]), g(cp["estimate"], 4), g(cp["std_dev"], 2),
               g(cn["estimate"], 4), g(cn["std_dev"], 2), max(sigd)))


LAB = {}
LAB_CFG = "configs/identify/rotary_axis_lab_friction.yaml"
ROTARY_TRUTH = {"axis.inertia": 0.02, "axis.viscous": 0.05, "axis.coulomb": 0.03, "axis.offset": 0.005}


def lab():
    """The lab-like logs (scripts/lab_log.py on the rotary-axis excitation runs) and the fits of
    docs/identify.md's lab example: output error (plant written), inverse dynamics, the output-error
    plant validated by inverse dynamics, and output error with the delay free."""
    if not LAB:
        rotary()
        for name, seed in (("excite", 1), ("check", 2)):
            r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "lab_log.py"),
                                os.path.join(TMP_OUT, "rotary_axis_%s.csv" % name),
                                os.path.join(TMP_OUT, "rotary_axis_lab_%s.csv" % name), "--seed", str(seed)],
                               capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit("results.py: lab_log.py failed: " + r.stderr.strip())
        LAB["oe_text"], LAB["oe"] = identify_run(LAB_CFG, "-o", "out/rotary_axis_lab_identified.yaml")
        LAB["id_text"], LAB["id"] = identify_run(LAB_CFG, "--method", "inverse_dynamics")
        LAB["val_text"], _ = identify_run(LAB_CFG, "--method", "inverse_dynamics", "--validate",
                                          "out/rotary_axis_lab_identified.yaml")
        free = [("input_delay: 0.001 ", "input_delay: {initial: 0.0005, bounds: [0.0, 0.005]} ")]
        _, LAB["free"] = identify_run(LAB_CFG, edits=free)
        _, LAB["free_id"] = identify_run(LAB_CFG, "--method", "inverse_dynamics", edits=free)
    return LAB


def identify_lab():
    r = lab()
    return ("```\n$ ./build/pbtune identify %s -o out/rotary_axis_lab_identified.yaml\n%s"
            "$ ./build/pbtune identify %s --method inverse_dynamics\n%s"
            "$ ./build/pbtune identify %s --method inverse_dynamics --validate out/rotary_axis_lab_identified.yaml\n%s```"
            % (LAB_CFG, r["oe_text"], LAB_CFG, r["id_text"], LAB_CFG, r["val_text"]))


def identify_lab_text():
    """How the lab example's two fits compare with each other and with the truth; the free delay."""
    r = lab()
    worst_truth, worst_pair = {}, 0.0
    for method in ("oe", "id"):
        worst_truth[method] = max(abs(estimate(r[method], n)["estimate"] - t) / estimate(r[method], n)["std_dev"]
                                  for n, t in ROTARY_TRUTH.items())
    pairs = {}
    for n in ROTARY_TRUTH:
        a, b = estimate(r["oe"], n), estimate(r["id"], n)
        pairs[n] = abs(a["estimate"] - b["estimate"]) / math.hypot(a["std_dev"], b["std_dev"])
    worst_pair = max(pairs.values())
    require(max(worst_truth.values()) < 3, "both lab fits lie within three standard deviations of the truth")
    d = r["free"]["options"]["input_delay"]
    di = r["free_id"]["options"]["input_delay"]
    require(abs(d["estimate_s"] - 0.001) < 3 * d["std_dev_s"], "the fitted delay is within 3 sd of one sample")
    require(abs(di["estimate_s"] - 0.001) < 3 * di["std_dev_s"], "inverse dynamics' delay is within 3 sd of one sample")
    agree = abs(d["estimate_s"] - di["estimate_s"]) / math.hypot(d["std_dev_s"], di["std_dev_s"])
    c = estimate(r["free"], "axis.coulomb")
    ci = estimate(r["free_id"], "axis.coulomb")
    return ("Both fits recover every truth within %.1f (output error) and %.1f (inverse dynamics) of their "
            "standard deviations, and they agree parameter by parameter within %.2f of their combined "
            "standard deviation (Coulomb %.2f, viscous %.2f, inertia %.2f, bias %.2f). With the delay free "
            "(`input_delay: {initial: 0.0005, bounds: [0.0, 0.005]}`) output error gives "
            "%.4f +- %.4f ms against the 1 ms the log was made with, and Coulomb %s +- %s N m; inverse "
            "dynamics %.4f +- %.4f ms (%.2f +- %.2f samples), and Coulomb %s +- %s N m: the two delays "
            "agree within %.2f of their combined standard deviation."
            % (worst_truth["oe"], worst_truth["id"], worst_pair, pairs["axis.coulomb"], pairs["axis.viscous"],
               pairs["axis.inertia"], pairs["axis.offset"], 1e3 * d["estimate_s"], 1e3 * d["std_dev_s"],
               g(c["estimate"], 5), g(c["std_dev"], 2), 1e3 * di["estimate_s"], 1e3 * di["std_dev_s"],
               di["estimate_samples"], di["std_dev_samples"], g(ci["estimate"], 5), g(ci["std_dev"], 2),
               agree))


QUANSER_ID_RESULT = {}


def identify_2dsfj_verify():
    """What verify says of the tuned lag on the plant identified by output error."""
    if not QUANSER_ID_RESULT:
        identify_2dsfj()
    out, oe = QUANSER_ID_RESULT["verify"], QUANSER_ID_RESULT["oe"]
    failing = [l.split()[1] for l in out.splitlines() if l.startswith("FAIL")]
    offsets = [estimate(oe, "motor%d.offset" % i) for i in (1, 2)]
    sigmas = [abs(o["estimate"]) / o["std_dev"] for o in offsets]
    if not failing:
        return ("`pbtune verify configs/gains/tuned_lag.yaml --plant out/quanser_2dsfj_identified.yaml` "
                "(the output-error plant) passes every check.")
    require(set(failing) <= {"C2", "C3"}, "verify on the identified plant fails only C2 and C3")
    return ("`pbtune verify configs/gains/tuned_lag.yaml --plant out/quanser_2dsfj_identified.yaml` "
            "(the output-error plant) fails %s: the fitted friction offsets (%s and %s N m, %.1f and %.1f "
            "standard deviations from zero; the log was made without any) are constant forces, which "
            "move the loop's equilibrium off `q*` (see [verify.md](verify.md#constant-forces))."
            % (" and ".join("`%s`" % f for f in failing), g(offsets[0]["estimate"]), g(offsets[1]["estimate"]),
               sigmas[0], sigmas[1]))


def identify_2dsfj():
    """The 2DSFJ's motor friction by both methods, against the shipped plant's values."""
    quanser_logs()
    cfg = "configs/identify/quanser_2dsfj_motor_friction.yaml"
    written = os.path.join(TMP_OUT, "quanser_2dsfj_identified.yaml")
    _, oe = identify_run(cfg, "-o", written)
    _, ide = identify_run(cfg, "--method", "inverse_dynamics")
    QUANSER_ID_RESULT["verify"] = run("verify", "configs/gains/tuned_lag.yaml", "--plant", written, ok=(0, 1))
    QUANSER_ID_RESULT["oe"] = oe
    rows = ["| parameter | output error | inverse dynamics |", "| --- | --- | --- |"]
    for name, unit, digits in (("motor1.coulomb", "N m", 5), ("motor2.coulomb", "N m", 5),
                               ("motor1.viscous", "N m s/rad", 5), ("motor2.viscous", "N m s/rad", 5)):
        cells = []
        for rep in (oe, ide):
            p = estimate(rep, name)
            cells.append("%.*f +- %.*f" % (digits, p["estimate"], digits, p["std_dev"]))
        rows.append("| %s, %s | %s |" % (name, unit, " | ".join(cells)))
    rows.append("| fit, estimation / validation log | %.2g / %.2g mrad RMS | %.2g / %.2g mN m RMS |" % (
        1e3 * fit_rms(oe, "estimation"), 1e3 * fit_rms(oe, "validation"),
        1e3 * fit_rms(ide, "estimation"), 1e3 * fit_rms(ide, "validation")))
    return "\n".join(rows)


def search_study():
    """The tuner's search settings compared on the shipped saturated-lag spec: ten whole tunes
    (several minutes), so only with --with-tune."""
    spec = "configs/tune/quanser_2dsfj_satlag.yaml"

    def tune(fraction, evaluations, seed):
        path = variant(spec, [("global_fraction: 0.5", "global_fraction: %s" % fraction)], "search.yaml")
        out = run("tune", path, "--seed", str(seed), "--max-evaluations", str(evaluations), "--quiet",
                  "-o", os.path.join(TMP, "search_gains.yaml"))
        used = int(re.search(r"^(\d+) evaluations in", out, re.M).group(1))
        cost = float(re.search(r"^total cost ([0-9.e+-]+)", out, re.M).group(1))
        return cost, used

    def cell(fraction, evaluations):
        runs = [tune(fraction, evaluations, seed) for seed in (1, 2, 3)]
        text = ", ".join("%.3f" % c for c, _ in runs)
        short = [u for _, u in runs if u < evaluations]
        if short:
            text += " (stops after %s)" % ", ".join(str(u) for u in short)
        return text

    cobyla, used = tune(0, 2000, 1)
    rows = ["| search | 2000 evaluations | 4000 evaluations |", "| --- | --- | --- |",
            "| COBYLA alone from the spec's initial design (`global_fraction: 0`) | %.3f%s | - |"
            % (cobyla, " (stops after %d)" % used if used < 2000 else ""),
            "| ISRES 90 %% + COBYLA restarts | %s | - |" % cell(0.9, 2000),
            "| ISRES 50 %% + COBYLA restarts (default) | %s | %s |" % (cell(0.5, 2000), cell(0.5, 4000))]
    return "\n".join(rows)


def robust_loss_text():
    """The rotary axis' excitation log with ten 50 ms stretches of an unmodelled 0.3 N m (added to
    the logged input, 2.2 s apart from t = 2 s), identified by inverse dynamics without and with
    the Cauchy loss."""
    clean = estimate(rotary()["id"], "axis.offset")["estimate"]
    rows = open(os.path.join(TMP_OUT, "rotary_axis_excite.csv")).read().splitlines()
    header = rows[0].split(",")
    ti, ui = header.index("t[s]"), header.index("u_axis[N m]")
    starts = [2.0 + 2.2 * k for k in range(10)]
    out = [rows[0]]
    for row in rows[1:]:
        f = row.split(",")
        t = float(f[ti])
        if any(s0 <= t < s0 + 0.05 for s0 in starts):
            f[ui] = repr(float(f[ui]) + 0.3)
        out.append(",".join(f))
    with open(os.path.join(TMP_OUT, "rotary_axis_disturbed.csv"), "w") as f:
        f.write("\n".join(out) + "\n")
    cfg = "configs/identify/rotary_axis_friction.yaml"
    log = [("out/rotary_axis_excite.csv", "out/rotary_axis_disturbed.csv")]
    plain = estimate(identify_run(cfg, edits=log)[1], "axis.offset")["estimate"]
    cauchy = estimate(identify_run(cfg, edits=log + [("inverse_dynamics:\n", "inverse_dynamics:\n  loss: cauchy\n")])[1],
                      "axis.offset")["estimate"]
    require(abs(cauchy - clean) < abs(plain - clean), "the Cauchy loss moves the bias less than plain least squares")
    return ("A robust loss helps against stretches of a log that the model does not explain (ten 50 ms "
            "stretches with an unmodelled 0.3 N m moved the rotary axis' bias by %.2g mN m in plain least "
            "squares, by %.2g mN m with `cauchy`); isolated spikes of the input are smeared by the parallel "
            "filter and no loss singles them out." % (1e3 * abs(plain - clean), 1e3 * abs(cauchy - clean)))


QUANSER_ID = "configs/identify/quanser_2dsfj_motor_friction.yaml"
QUANSER_LOGS = []


def quanser_logs():
    if not QUANSER_LOGS:
        QUANSER_LOGS.append(excitation_logs("quanser_2dsfj"))


def coulomb_bias(report, truth=(0.004, 0.002)):
    """The two motors' Coulomb estimates relative to the shipped plant's levels, in percent."""
    return [100 * (estimate(report, "motor%d.coulomb" % (i + 1))["estimate"] / t - 1) for i, t in enumerate(truth)]


def parallel_filter_text():
    """Inverse dynamics at a 5 Hz cut-off on the 2DSFJ log, with and without parallel filtering
    (the identifiability limit on the relative standard deviation raised to 10, or the fit
    without it is refused)."""
    quanser_logs()
    fits = []
    for parallel in ("true", "false"):
        fits.append(identify_run(QUANSER_ID, "--method", "inverse_dynamics", edits=[("output_error:\n",
                    "inverse_dynamics: {cutoff: 5, filter_inputs: %s}\nidentifiability: {max_relative_std: 10}\noutput_error:\n" % parallel)])[1])
    (w1, w2), (n1, n2) = [coulomb_bias(f) for f in fits]
    require(abs(n1) > abs(w1) and abs(n2) > abs(w2), "parallel filtering reduces the Coulomb bias at 5 Hz")

    def level(fit, motor, bias):
        p = estimate(fit, "motor%d.coulomb" % motor)
        at_bound = " (at its bound %s N m)" % g(p["lower"]) if p["estimate"] <= p["lower"] else ""
        return "%.0f %% %s%s" % (abs(bias), "low" if bias < 0 else "high", at_bound)
    return ("* *Parallel filtering.* The inputs pass through the same filter, and so do the friction terms:\n"
            "  `f = offset + F_c filter(sign(qdot)) + (F_s - F_c) filter(sign(qdot) exp(-(qdot/v_s)^2))` with\n"
            "  the nominal Stribeck velocity (when `stribeck_velocity` itself is free the unfiltered law is\n"
            "  used). Without it (`filter_inputs: false`) a 5 Hz fit of the two Coulomb levels was %s and %s\n"
            "  (with it, %s and %s; both fits with `identifiability: {max_relative_std: 10}`, since at the\n"
            "  default limit of 1 the fit without parallel filtering is refused as rank-deficient)." % (level(fits[1], 1, n1), level(fits[1], 2, n2), level(fits[0], 1, w1), level(fits[0], 2, w2)))


def zero_order_hold_text():
    """Inverse dynamics on a log of the 2DSFJ without friction, with and without the hold."""
    plant = open(os.path.join(ROOT, "configs", "plants", "quanser_2dsfj.yaml")).read()
    plant = re.sub(r"\nfriction:[^\n]*(\n  motor[12]: \{coulomb[^\n]*)+", "\nfriction: {}", plant)
    require("coulomb" not in plant, "the friction-free plant has no friction")
    free = os.path.join(TMP, "quanser_2dsfj_frictionless.yaml")
    open(free, "w").write(plant)
    excite = variant("configs/identify/quanser_2dsfj_excitation.yaml", [("../plants/quanser_2dsfj.yaml", free)],
                     "quanser_free_excitation.yaml")
    os.makedirs(TMP_OUT, exist_ok=True)
    run("simulate", excite, "-o", os.path.join(TMP_OUT, "free.csv"))
    fits = []
    for hold in ("true", "false"):
        _, j = identify_run(QUANSER_ID, "--method", "inverse_dynamics", edits=[
            ("../../out/quanser_2dsfj_", "../../out/free_"),
            ("output_error:\n", "inverse_dynamics: {zero_order_hold: %s}\noutput_error:\n" % hold)])
        fits.append([estimate(j, "motor%d.coulomb" % i) for i in (1, 2)])
    held, ignored = fits
    mn = lambda p: "%.2g +- %.2g" % (1e3 * p["estimate"], 1e3 * p["std_dev"])
    significant = [abs(a["estimate"] - b["estimate"]) > a["std_dev"] + b["std_dev"] for a, b in zip(held, ignored)]
    verdict = ("larger than the standard deviations" if all(significant) else
               "within the standard deviations on this log" if not any(significant) else
               "beyond the standard deviations on %s only" % " and ".join("motor %d" % (i + 1) for i, x in enumerate(significant) if x))
    return ("* *The zero-order hold.* A logged `u_k` acts over `[t_k, t_k+1)`, so the central differences at\n"
            "  `t_k` see `(u_k-1 + u_k) / 2`. On a log of the 2DSFJ without friction (the excitation run\n"
            "  with `friction: {}`), ignoring this (`zero_order_hold: false`, meant for logs of continuous\n"
            "  inputs) fitted Coulomb levels of %s and %s mN m to the motors, against %s and %s mN m\n"
            "  with it: a difference %s." % (mn(ignored[0]), mn(ignored[1]), mn(held[0]), mn(held[1]), verdict))


def output_error_studies():
    """Output error on the 2DSFJ log: the smoothing velocity, and a start away from the inverse
    dynamic estimate (three output-error fits, a minute or more: --with-tune only)."""
    quanser_logs()
    eps = "smoothing_velocity: 0.001"
    lines = []
    default = None
    for value in ("0.01", "0.003", "0.001"):
        _, j = identify_run(QUANSER_ID, edits=[(eps, "smoothing_velocity: " + value)])
        b1, b2 = coulomb_bias(j)
        lines.append("%s rad/s: %+.1f %% and %+.1f %%" % (value, b1, b2))
        default = j
    off = [("motor1: {coulomb: [0.0, 0.1], viscous: [0.0, 2.0],", "motor1: {coulomb: {initial: 0.01, bounds: [0.0, 0.1]}, viscous: {initial: 0.75, bounds: [0.0, 2.0]},"),
           ("motor2: {coulomb: [0.0, 0.1], viscous: [0.0, 2.0],", "motor2: {coulomb: {initial: 0.005, bounds: [0.0, 0.1]}, viscous: {initial: 0.35, bounds: [0.0, 2.0]},"),
           (eps, eps + "\n  start_from_inverse_dynamics: false")]
    _, far = identify_run(QUANSER_ID, edits=off)
    rel = max(abs(a["estimate"] - b["estimate"]) / max(abs(b["estimate"]), 1e-300)
              for a, b in zip(far["parameters"], default["parameters"]) if b["estimate"] != 0)
    digits = int(-math.log10(rel)) if rel > 0 else 15
    return ("- Coulomb levels of the two motors against the plant the log was made with, by smoothing "
            "velocity `eps`: %s (the smooth model creeps where the real one sticks).\n"
            "- A start 2.5 times off (Coulomb levels and viscous damping at 2.5 times the plant's values, "
            "`start_from_inverse_dynamics: false`) reaches the estimate of the inverse dynamic start to "
            "%d digits, in %d iterations against %d (over every solve)."
            % ("; ".join(lines), digits, far["iterations"], default["iterations"]))


def robot_verify(gains):
    out = run("verify", gains)
    return "```\n$ ./build/pbtune verify %s\n%s\n```" % (gains, out.rstrip("\n"))


def robot_simulate(config):
    out = run("simulate", config, "--quiet")
    return "```\n$ ./build/pbtune simulate %s --quiet\n%s\n```" % (config, out.rstrip("\n"))


def gravity_bound_table():
    """verify's bound on gravity's stiffness (C2's Hessian line) for each shipped robot."""
    runs = [("configs/robots/pelican_2dof.yaml", ["configs/gains/pelican_satlag.yaml"]),
            ("configs/robots/puma560.yaml", ["configs/gains/puma560_satlag.yaml"]),
            ("configs/robots/quanser_2dsfj.yaml",
             ["configs/gains/tuned_lag.yaml", "--plant", "configs/robots/quanser_2dsfj.yaml"])]
    rows = ["| robot | `k_g_bar` (proven) | largest `\\|Hess V_g\\|_2` of 10 000 sampled poses | bound/sampled | printed by |",
            "| --- | --- | --- | --- | --- |"]
    for robot, args in runs:
        out = run("verify", *args, ok=(0, 1))
        m = re.search(r"k_g_bar = (\S+) N m/rad >= sup_q .*? sampled poses is (\S+) N m/rad"
                      r"(?: \(bound/sampled ([^\s)]+)\))?", out)
        require(m is not None, "verify prints k_g_bar for " + robot)
        rows.append("| `%s` | %s N m/rad | %s N m/rad | %s | `pbtune verify %s` |"
                    % (robot, m.group(1), m.group(2), m.group(3) or "- (both 0)", " ".join(args)))
    return "\n".join(rows)


# The shipped robots' tune specs, their hand-chosen gain files and the tuned ones.
ROBOT_TUNES = [
    ("Pelican", "configs/tune/pelican_satlag.yaml", "configs/gains/pelican_satlag.yaml",
     "configs/gains/pelican_satlag_tuned.yaml"),
    ("PUMA 560", "configs/tune/puma560_satlag.yaml", "configs/gains/puma560_satlag.yaml",
     "configs/gains/puma560_satlag_tuned.yaml"),
]


def robots_tune_table(doc):
    """The hand-chosen and the tuned gains of each shipped robot priced by `pbtune evaluate` under
    the robot's tune spec (the nominal plant's scenarios; the Pelican's spec also has a variant)."""
    rows = ["| robot | design | cost | per scenario, nominal plant: e_ss [mrad], overshoot [%], settling [s] |",
            "| --- | --- | --- | --- |"]
    for robot, spec, hand, tuned in ROBOT_TUNES:
        costs = {}
        for label, gains in (("hand-chosen", hand), ("tuned", tuned)):
            out = run("evaluate", spec, "--gains", gains)
            cells, total = [], None
            for line in out.splitlines():
                cols = line.split()
                if len(cols) == 10 and cols[1] == "nominal":
                    cells.append("%s: %s, %s, %.2f" % (cols[0], g(1e3 * float(cols[3])), pct(float(cols[4])),
                                                       float(cols[5])))
                if line.startswith("total cost"):
                    total = float(line.split()[2])
            costs[label] = total
            rows.append("| %s | [%s](%s) | %.2f | %s |" % (robot, label, link(doc, gains), total, "; ".join(cells)))
        require(costs["tuned"] < costs["hand-chosen"], "the tuned design of the %s costs less than the hand-chosen" % robot)
    return "\n".join(rows)


def robot_verify_summary(config):
    """verify of a simulate config (every scenario's target): the checks the tune constrains, the
    sampled loop's stability and the verdict."""
    out = run("verify", config)
    lines = out.rstrip("\n").splitlines()
    statuses = [l.split()[0] for l in lines[1:-1]]
    keep = [l for l in lines[1:-1] if l.split()[1] in ("input_bound", "C1", "loop_stability")
            or (l.split()[1] == "C2" and "lambda_min" in l)]
    head = "%d checks: %d PASS, %d SKIP, %d FAIL; the tune's constraints and the loop's stability:" % (
        len(statuses), statuses.count("PASS"), statuses.count("SKIP"), statuses.count("FAIL"))
    return "```\n$ ./build/pbtune verify %s\n%s\n%s\n%s\n%s\n```" % (
        config, lines[0], head, "\n".join(keep), lines[-1])


def robot_tunes():
    """Each shipped robot's tune as `pbtune tune --quiet` prints its pace and cost (minutes under
    load); the search is the one that wrote the shipped tuned gain file (same cost)."""
    parts = []
    for robot, spec, hand, tuned in ROBOT_TUNES:
        out_path = os.path.join(TMP, os.path.basename(tuned))
        text = run("tune", spec, "-o", out_path, "--quiet")
        lines = text.splitlines()
        total = [l for l in lines if l.startswith("total cost")][0]
        shipped = [l for l in open(os.path.join(ROOT, tuned)).read().splitlines() if l.strip().startswith("total:")][0]
        require(abs(float(total.split()[2]) - float(shipped.split()[1])) <= 1e-5 * float(shipped.split()[1]),
                "the shipped %s is what the %s tune writes" % (tuned, robot))
        parts.append("$ ./build/pbtune tune %s -o %s --quiet\n%s\n%s\n%s" % (spec, tuned, lines[0], lines[1], total))
    return "```\n%s\n```" % "\n".join(parts)


# Blocks whose text holds wall-clock times or that take minutes: regenerated with --with-tune
# only, never checked.
TIMED = {"tune-example", "search-study", "identify-output-error", "robots-tunes"}

# Every block is a function of the document it is written into (the links it holds are relative to
# that document); a block whose text is the same everywhere ignores the argument.
BLOCKS = {
    "tune-example": lambda doc: tune_example(),
    "designs": designs_table,
    "table": results_table,
    "experiment1": lambda doc: experiment1_text(),
    "experiment2": lambda doc: experiment2_text(),
    "simulate-satlag-clamp": lambda doc: simulate_example("configs/paper/exp2_satlag.yaml", "clamp"),
    "simulate-pid-clamp": lambda doc: clamp_table("configs/paper/exp2_pid.yaml"),
    "verify-example": lambda doc: verify_example(),
    "integration-accuracy": lambda doc: integration_accuracy(),
    "ideal-step-study": lambda doc: ideal_step_study(),
    "search-study": lambda doc: search_study(),
    "identify-example": lambda doc: identify_example(),
    "identify-output-error": lambda doc: output_error_studies(),
    "identify-parallel-filter": lambda doc: parallel_filter_text(),
    "identify-robust-loss": lambda doc: robust_loss_text(),
    "identify-zero-order-hold": lambda doc: zero_order_hold_text(),
    "identify-truth": lambda doc: identify_truth(),
    "identify-friction-map": lambda doc: friction_map_example(),
    "identify-friction-map-truth": lambda doc: friction_map_truth(),
    "identify-lab": lambda doc: identify_lab(),
    "identify-lab-text": lambda doc: identify_lab_text(),
    "identify-2dsfj": lambda doc: identify_2dsfj(),
    "identify-2dsfj-verify": lambda doc: identify_2dsfj_verify(),
    "identify-pelican": lambda doc: identify_pelican(),
    "identify-pelican-truth": lambda doc: identify_pelican_truth(),
    "identify-pelican-links": lambda doc: identify_pelican_links(),
    "identify-pelican-links-truth": lambda doc: identify_pelican_links_truth(),
    "identify-puma560": lambda doc: identify_puma(),
    "identify-puma560-truth": lambda doc: identify_puma_truth(),
    "analyze-margins": lambda doc: analyze_table(),
    "verify-gravity-bound": lambda doc: gravity_bound_table(),
    "robots-pelican-verify": lambda doc: robot_verify("configs/gains/pelican_satlag.yaml"),
    "robots-pelican-simulate": lambda doc: robot_simulate("configs/simulate/pelican_step.yaml"),
    "robots-puma560-verify": lambda doc: robot_verify("configs/gains/puma560_satlag.yaml"),
    "robots-puma560-simulate": lambda doc: robot_simulate("configs/simulate/puma560_step.yaml"),
    "robots-tune-table": robots_tune_table,
    "robots-pelican-tuned-verify": lambda doc: robot_verify_summary("configs/simulate/pelican_tuned.yaml"),
    "robots-puma560-tuned-verify": lambda doc: robot_verify_summary("configs/simulate/puma560_tuned.yaml"),
    "robots-tunes": lambda doc: robot_tunes(),
}

# Wall-clock times inside a checked block: --check compares the block with them masked, and a
# rewrite keeps the old text when only they changed.
MASKS = {"identify-example": re.compile(r"solved in [0-9.e+-]+ s"),
         "identify-pelican": re.compile(r"solved in [0-9.e+-]+ s"),
         "identify-puma560": re.compile(r"solved in [0-9.e+-]+ s"),
         "identify-pelican-links": re.compile(r"solved in [0-9.e+-]+ s"),
         "identify-lab": re.compile(r"solved in [0-9.e+-]+ s")}

# Blocks whose links depend on the document they are in.
LINKED = {"table", "designs", "robots-tune-table"}

# README.md and every page of docs/: each generated block in any of them is rewritten (a block
# may appear in several), and each is checked for its links.
FILES = ["README.md"] + sorted(os.path.join("docs", f) for f in os.listdir(os.path.join(ROOT, "docs"))
                               if f.endswith(".md"))


README_MAX_LINES = 250
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
# A repository file named in inline code (`src/verify.cpp`): it must exist. Folders and patterns
# (`configs/paper`, `configs/gains/*.yaml`) are not checked.
CODE_PATH = re.compile(r"`((?:include|src|tests|bench|scripts|configs|docs)/[A-Za-z0-9_./-]+\.[a-z]+)`")


def prose(text):
    """The lines of a Markdown text outside fenced code blocks, with their numbers."""
    fenced = False
    for number, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if not fenced:
            yield number, line


def anchors(text):
    """GitHub's anchors of a Markdown text's headings: lower case, punctuation dropped, spaces
    to hyphens, a repeated heading numbered -1, -2, ..."""
    seen, out = {}, set()
    for _, line in prose(text):
        m = re.match(r"#{1,6} +(.*?) *#* *$", line)
        if not m:
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else "%s-%d" % (slug, n))
    return out


def check_links():
    """Every relative link of README.md and docs/*.md names an existing file (and, with #anchor,
    a heading of it); every repository file named in inline code exists; README.md stays a
    front door of at most README_MAX_LINES lines. Returns the problems, one line each."""
    problems = []
    for rel in FILES:
        path = os.path.join(ROOT, rel)
        text = open(path).read()
        if rel == "README.md" and len(text.splitlines()) > README_MAX_LINES:
            problems.append("README.md: %d lines, at most %d (move reference text to docs/)"
                            % (len(text.splitlines()), README_MAX_LINES))
        for number, line in prose(text):
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target):
                    continue  # http:, https:, mailto:
                file_part, _, anchor = target.partition("#")
                dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
                if not os.path.exists(dest):
                    problems.append("%s:%d: link to %s: no such file" % (rel, number, target))
                elif anchor and dest.endswith(".md") and anchor not in anchors(open(dest).read()):
                    problems.append("%s:%d: link to %s: no heading with anchor #%s in %s"
                                    % (rel, number, target, anchor, os.path.relpath(dest, ROOT)))
            for named in CODE_PATH.findall(line):
                if "*" not in named and not os.path.exists(os.path.join(ROOT, named)):
                    problems.append("%s:%d: `%s`: no such file in the repository" % (rel, number, named))
    return problems


def main():
    global PBTUNE
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 when a generated block is out of date")
    ap.add_argument("--pbtune", default=PBTUNE, help="the pbtune binary (default build/pbtune)")
    ap.add_argument("--with-tune", action="store_true",
                    help="also rerun the worked example's tune (about a minute; its times vary) and the "
                         "search study of docs/tune.md (ten tunes, several minutes)")
    ap.add_argument("--only", default="",
                    help="regenerate only these blocks (comma-separated names), e.g. --with-tune --only robots-tunes")
    args = ap.parse_args()
    only = set(filter(None, args.only.split(",")))
    PBTUNE = os.path.abspath(args.pbtune)
    cache = {}
    stale = []
    for rel in FILES:
        path = os.path.join(ROOT, rel)
        text = open(path).read()
        new = text
        for name in re.findall(r"<!-- results:([\w-]+) -->", text):
            if name not in BLOCKS:
                sys.exit("results.py: %s names an unknown block '%s'" % (rel, name))
            if name in TIMED and (args.check or not args.with_tune):
                continue
            if only and name not in only:
                continue
            key = (name, rel) if name in LINKED else name
            if key not in cache:
                cache[key] = BLOCKS[name](rel)
            pattern = re.compile(r"(<!-- results:%s -->\n)(.*?)(<!-- /results:%s -->)" % (name, name), re.S)
            mask = MASKS.get(name)

            def replace(m):
                old, fresh = m.group(2), cache[key] + "\n"
                if mask and mask.sub("", old) == mask.sub("", fresh):
                    fresh = old  # only the wall-clock time differs
                return m.group(1) + fresh + m.group(3)
            new = pattern.sub(replace, new)
        if new != text:
            stale.append(rel)
            if not args.check:
                with open(path + ".tmp", "w") as f:
                    f.write(new)
                os.replace(path + ".tmp", path)
    problems = check_links()
    if problems:
        sys.exit("results.py: %d problem(s) in the docs' links and paths:\n  %s" % (len(problems), "\n  ".join(problems)))
    if args.check and stale:
        sys.exit("results.py: out of date (run python3 scripts/results.py): " + ", ".join(stale))
    print("results.py: %s %s; links and paths checked" % ("checked" if args.check else "wrote", ", ".join(FILES)))


if __name__ == "__main__":
    main()
