#!/usr/bin/env bash
# Regenerates the pictures docs/plots.md embeds (docs/img/*.png) with pbtune's own --plot, from
# the shipped configs and gain files. Usage: bash scripts/plots.sh [path/to/pbtune]
set -euo pipefail
cd "$(dirname "$0")/.."
pbtune=${1:-build/pbtune}
out=docs/img
mkdir -p "$out"
run() { echo "+ pbtune $*"; "$pbtune" "$@" > /dev/null; }
# The paper's experiments reproduced (rig-like model: 1 kHz, dry friction, quantised encoders).
run simulate configs/paper/exp1_blue.yaml --scenario step --gains configs/gains/paper_exp1_red.yaml \
    --plot "$out/exp1_blue_vs_red.png"
run simulate configs/paper/exp2_satlag.yaml --scenario clamp --gains configs/gains/paper_exp2_pid.yaml \
    --plot "$out/exp2_satlag_vs_pid.png"
# The paper's Fig. 1 reading: the compensators of Experiment 1 (blue and red differ in K only).
run analyze configs/gains/paper_exp1_red.yaml configs/gains/tuned_lag.yaml --plot "$out/bode_exp1_red_vs_tuned_lag.png"
# The shipped tuned designs against the paper's on Experiment 2's clamp.
run simulate configs/paper/exp2_satlag.yaml --scenario clamp --gains configs/gains/tuned_satlag.yaml \
    --gains configs/gains/tuned_pid_antiwindup.yaml --plot "$out/exp2_tuned.png"
run analyze configs/gains/tuned_satlag.yaml configs/gains/tuned_pid_antiwindup.yaml --plot "$out/bode_tuned_satlag_vs_pid.png"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run tune configs/tune/quanser_2dsfj_lag.yaml --max-evaluations 300 --seed 1 --quiet -o "$tmp/gains.yaml" \
    --plot "$out/tune_lag_short.png"
# identify reads the excitation logs from out/ (as in docs/identify.md).
run simulate configs/identify/rotary_axis_excitation.yaml -o out/rotary_axis.csv
run identify configs/identify/rotary_axis_friction.yaml --plot "$out/identify_rotary_axis.png"
echo "plots.sh: wrote $(ls "$out"/*.png | wc -l) pictures in $out"
