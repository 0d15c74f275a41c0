#!/usr/bin/env python3
"""Regenerates every result the README and docs/results.md print, from the shipped configs.

    python3 scripts/results.py           # rewrite the generated blocks
    python3 scripts/results.py --check   # exit 1 if a block differs from what pbtune prints now

A generated block sits between `<!-- results:NAME -->` and `<!-- /results:NAME -->` in README.md
and docs/results.md; nothing outside the markers is touched. Runs `build/pbtune` (or --pbtune
PATH) on configs/paper, configs/gains and configs/tune; where a run needs a variant of a shipped
config (a 40 s horizon, quantisation off) the script writes the variant to a temporary folder
and says which key it changed. Standard library only.
"""
import argparse
import json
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


def variant(config, edits, name):
    """A copy of a shipped config with textual edits, in the temporary folder."""
    text = open(os.path.join(ROOT, config)).read()
    for old, new in edits:
        if old not in text:
            sys.exit("results.py: %r not found in %s" % (old, config))
        text = text.replace(old, new)
    text = text.replace("../plants/", os.path.join(ROOT, "configs", "plants") + "/")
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

CASES = [
    ("Exp. 1 blue, K = (0.2, 0.4)", "visible steady-state error", "exp1_blue", "step"),
    ("Exp. 1 red, K = (0.4, 0.6)", "steady-state error zero", "exp1_red", "step"),
    ("Exp. 2 sat. lag, step (Fig. 5)", "no overshoot; error almost zero", "exp2_satlag", "step"),
    ("Exp. 2 PID, step (Fig. 5)", "overshoot; error almost zero", "exp2_pid", "step"),
    ("Exp. 2 sat. lag, clamp 2 s (Fig. 6)", "no overshoot after release", "exp2_satlag", "clamp"),
    ("Exp. 2 PID, clamp 2 s (Fig. 6)", "overshoot after release (windup)", "exp2_pid", "clamp"),
]


def results_table():
    rows = ["| case | paper (Figs. 3-6) | rig: e_ss link1, link2 [rad] | overshoot [%] | ideal: e_ss [rad] | overshoot [%] |",
            "| --- | --- | --- | --- | --- | --- |"]
    for label, paper, cfg, scen in CASES:
        rig = metrics("configs/paper/%s.yaml" % cfg, scen)
        ideal = metrics("configs/paper/%s_ideal.yaml" % cfg, scen)
        cells = []
        for m in (rig, ideal):
            l1, l2 = coord(m, "link1"), coord(m, "link2")
            cells.append("%s, %s" % (g(l1["steady_state_error_rad"]), g(l2["steady_state_error_rad"])))
            cells.append("%s, %s" % (pct(l1["overshoot_percent"]), pct(l2["overshoot_percent"])))
        rows.append("| %s | %s | %s |" % (label, paper, " | ".join(cells)))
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
        "(spec section 1b); red's error sits inside that band. The rig's real dry friction is not in "
        "the paper; the model's values (README, model assumptions) are pbtune's guess."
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


def designs_table():
    """Every design priced by `pbtune evaluate` under the saturated-lag tune spec."""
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
        rows.append("| %s | %.2f | %s | %s | %.0f %%, %.0f %% |" % (
            label, total, cell(parts["step"]), cell(parts["clamp"]),
            100 * float(parts["step"][7]), 100 * float(parts["clamp"][7])))
    return "\n".join(rows)


def tune_example():
    """The README's worked example: the main job's tune, as it prints (times vary run to run)."""
    out_path = os.path.join(TMP, "gains.yaml")
    text = run("tune", "configs/tune/quanser_2dsfj_satlag.yaml", "-o", out_path)
    text = text.replace(out_path, "out/quanser_2dsfj_satlag_gains.yaml")
    return ("```\n$ ./build/pbtune tune configs/tune/quanser_2dsfj_satlag.yaml -o out/quanser_2dsfj_satlag_gains.yaml\n%s\n```"
            % text.rstrip("\n"))


# Blocks whose text holds wall-clock times: regenerated with --with-tune only, never checked.
ANALYZED = [
    ("paper Exp. 1 red lag", "configs/gains/paper_exp1_red.yaml"),
    ("tuned lag", "configs/gains/tuned_lag.yaml"),
    ("tuned saturated lag (linearisation (34))", "configs/gains/tuned_satlag.yaml"),
    ("paper Exp. 2 PID", "configs/gains/paper_exp2_pid.yaml"),
    ("tuned PID", "configs/gains/tuned_pid.yaml"),
]


def analyze_table():
    """docs/analyze.md: margins of the loop broken at each motor and the slowest mode, per design."""
    rows = ["| design | input | gain crossover (rad/s) | phase margin (deg) | delay margin (s) | "
            "gain margin (dB) | slowest mode (1/s) | least damping ratio, sampled (1) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for label, gains in ANALYZED:
        out = os.path.join(TMP, "a.json")
        run("analyze", gains, "--json", out)
        d = json.load(open(out))["designs"][0]
        os.remove(out)
        slowest = max(m["s_real"] for m in d["modes"]["continuous"])
        damping = min(m["damping_ratio"] for m in d["modes"]["sampled"])
        for i, l in enumerate(d["loops"]):
            gm = "inf" if l["gain_margin_dB"] is None else g(l["gain_margin_dB"], 3)
            wc = "none" if l["gain_crossover"] is None else g(l["gain_crossover"], 3)
            pm = "inf" if l["phase_margin"] is None else g(l["phase_margin"] * 180 / 3.141592653589793, 3)
            dm = "inf" if l["delay_margin"] is None else g(l["delay_margin"], 3)
            first = i == 0
            rows.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                label if first else "", l["input"], wc, pm, dm, gm,
                g(slowest, 3) if first else "", g(damping, 3) if first else ""))
    return "\n".join(rows)


TIMED = {"tune-example"}

BLOCKS = {
    "tune-example": tune_example,
    "designs": designs_table,
    "table": results_table,
    "experiment1": experiment1_text,
    "experiment2": experiment2_text,
    "simulate-satlag-clamp": lambda: simulate_example("configs/paper/exp2_satlag.yaml", "clamp"),
    "simulate-pid-clamp": lambda: clamp_table("configs/paper/exp2_pid.yaml"),
    "verify-example": verify_example,
    "analyze-margins": analyze_table,
}

FILES = ["README.md", "docs/results.md", "docs/analyze.md"]


def main():
    global PBTUNE
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 when a generated block is out of date")
    ap.add_argument("--pbtune", default=PBTUNE, help="the pbtune binary (default build/pbtune)")
    ap.add_argument("--with-tune", action="store_true",
                    help="also rerun the worked example's tune (about a minute; its times vary)")
    args = ap.parse_args()
    PBTUNE = args.pbtune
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
            if name not in cache:
                cache[name] = BLOCKS[name]()
            pattern = re.compile(r"(<!-- results:%s -->\n).*?(<!-- /results:%s -->)" % (name, name), re.S)
            new = pattern.sub(lambda m: m.group(1) + cache[name] + "\n" + m.group(2), new)
        if new != text:
            stale.append(rel)
            if not args.check:
                with open(path + ".tmp", "w") as f:
                    f.write(new)
                os.replace(path + ".tmp", path)
    if args.check and stale:
        sys.exit("results.py: out of date (run python3 scripts/results.py): " + ", ".join(stale))
    print("results.py: %s %s" % ("checked" if args.check else "wrote", ", ".join(FILES)))


if __name__ == "__main__":
    main()
