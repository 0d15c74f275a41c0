#!/usr/bin/env bash
# Regenerates the numbers of docs/performance.md: Google Benchmark wall-clock times (simulation,
# horizon, evaluation scaling in scenarios and threads, identify on the rotary-axis log, the
# shipped tunes), callgrind instruction
# counts of single runs, and the check that the shipped saturated-lag tune still writes the
# gains of configs/gains/tuned_satlag.yaml digit for digit.
# Usage: bash scripts/performance.sh [quick]
#   quick: only what the targets of docs/performance.md need: the paper runs' distance from the
#   stored reference, the simulation benchmarks (and the
#   plain-loop floor), the instruction counts and the shipped saturated-lag tune on its 2 threads
#   with its gain check; without quick also the evaluation scaling, identify and every shipped
#   tune (Google Benchmark, 1 and 2 threads).
# Needs valgrind for the instruction counts (skipped when it is missing).
set -euo pipefail
mode=${1:-}
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target pbtune_cli pbtune_bench pbtune_simulate_repeat \
  sim_reference_test >/dev/null

echo "== the seven paper runs against the stored reference (tests/data/sim_reference.txt)"
./build/sim_reference_test | grep -E "^largest position"

echo "== one evaluation (simulation + metrics), median of 5; PlainReferenceLoop: the same physics"
echo "   as one plain loop (bench/reference_loop_bench.cpp), the floor for exp1_red_rig"
./build/pbtune_bench --benchmark_filter='SimulateConfigScenario|PlainReferenceLoop$' \
  --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"

if [ "$mode" != quick ]; then
  echo "== evaluation scaling: threads x copies of the satlag spec's 2 scenarios, median of 3"
  ./build/pbtune_bench --benchmark_filter='EvaluateDesign' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"

  echo "== identify the rotary-axis excitation log (25 001 samples, 4 parameters), median of 3"
  ./build/pbtune_bench --benchmark_filter='IdentifyRotaryAxis' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"
fi

if command -v valgrind >/dev/null; then
  echo "== callgrind instructions per run: (count of 11 runs - count of 1 run) / 10"
  for run in "configs/paper/exp1_red.yaml step" "configs/paper/exp1_red.yaml step tuning" \
             "configs/paper/exp1_red_ideal.yaml step" "configs/paper/exp2_satlag.yaml clamp" \
             "configs/paper/exp2_satlag.yaml step tuning" "configs/paper/exp2_satlag.yaml clamp tuning"; do
    # shellcheck disable=SC2086
    set -- $run
    count() {
      valgrind --tool=callgrind --callgrind-out-file=/dev/null ./build/pbtune_simulate_repeat "$1" "$2" "$3" ${4:-} 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
    }
    one=$(count "$1" "$2" 1 "${3:-}")
    eleven=$(count "$1" "$2" 11 "${3:-}")
    echo "$run: $(( (eleven - one) / 10 )) instructions per run"
  done
  plain() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect='*PlainReferenceLoop*' \
      ./build/pbtune_bench --benchmark_filter="PlainReferenceLoop/iterations:$1\$" 2>&1 |
      sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
  }
  one=$(plain 1)
  eleven=$(plain 11)
  echo "PlainReferenceLoop (exp1_red.yaml step as one plain loop): $(( (eleven - one) / 10 )) instructions per run"
fi

if [ "$mode" != quick ]; then
  echo "== whole shipped tunes (one run each)"
  ./build/pbtune_bench --benchmark_filter='TuneShippedSpec' 2>/dev/null | grep -E "Tune|Benchmark"
fi
echo "== the shipped saturated-lag tune (its 2 threads) against configs/gains/tuned_satlag.yaml (date, plant path aside)"
echo "   load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
out=$(mktemp -d)
TIMEFORMAT='   process: %R s wall, %U s user CPU, %S s system CPU'
time (./build/pbtune tune configs/tune/quanser_2dsfj_satlag.yaml -o "$out/gains.yaml" 2>/dev/null |
  grep -E "evaluations in|total cost")
if diff <(grep -v -e 'date:' -e '^plant:' configs/gains/tuned_satlag.yaml) \
        <(grep -v -e 'date:' -e '^plant:' "$out/gains.yaml"); then
  echo "same gains, same cost, digit for digit"
fi
rm -rf "$out"
