#!/usr/bin/env bash
# Measures how long `pbtune tune` takes to stop after SIGINT (docs/reliability.md): runs the
# shipped main tune (configs/tune/quanser_2dsfj_satlag.yaml) for a few seconds, sends SIGINT,
# and prints the time from the signal to the process's exit, for RUNS runs (default 5).
# Usage: bash scripts/measure_interrupt.sh [RUNS]   (after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-5}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for i in $(seq 1 "$runs"); do
  ./build/pbtune tune configs/tune/quanser_2dsfj_satlag.yaml -o "$work/g.yaml" --quiet \
    --max-evaluations 1000000 >"$work/out" 2>"$work/err" &
  pid=$!
  sleep 3
  t0=$(date +%s.%N)
  kill -INT "$pid"
  status=0
  wait "$pid" || status=$?
  t1=$(date +%s.%N)
  echo "run $i: exit $status, stopped $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }') s after SIGINT"
done
