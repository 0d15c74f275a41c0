#!/usr/bin/env bash
# Regenerates the numbers of docs/performance.md, "Chain dynamics" (and docs/robots.md, which
# quotes them): Google Benchmark times of M, C qd and g of the 6-joint chains
# (bench/chain_bench.cpp) and of the shipped robots' 10 s rig-like runs (bench/robot_bench.cpp),
# callgrind instruction counts of one M, C qd, g call on the shipped PUMA 560 and the 6-joint
# test chain, by the templated DynamicsTermsInto and by the simulator's double kernel
# ChainKernel (bench/chain_repeat.cpp), and of one whole simulate run of the shipped robots'
# configs (bench/simulate_repeat.cpp).
# Usage: bash scripts/chain_performance.sh   (needs valgrind for the instruction counts)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j 2 --target pbtune_chain_bench pbtune_chain_repeat pbtune_robot_bench \
  pbtune_simulate_repeat >/dev/null

echo "== M, C qd, g (and the PUMA's plant, 9 coordinates), median of 5; load: $(cut -d' ' -f1-3 /proc/loadavg)"
./build/pbtune_chain_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  2>/dev/null | grep -E "median|Benchmark"
echo "== 10 s rig-like runs with metrics, median of 5; load: $(cut -d' ' -f1-3 /proc/loadavg)"
./build/pbtune_robot_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  2>/dev/null | grep -E "median|Benchmark"

if command -v valgrind >/dev/null; then
  collected() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
  echo "== callgrind instructions per M, C qd, g call: (count of 11000 calls - count of 1000) / 10000"
  for urdf in configs/robots/puma560.urdf tests/data/robots/test_chain6.urdf; do
    for path in "" kernel; do
      one=$(collected ./build/pbtune_chain_repeat "$urdf" 1000 $path)
      eleven=$(collected ./build/pbtune_chain_repeat "$urdf" 11000 $path)
      echo "$urdf ${path:-DynamicsTermsInto}: $(( (eleven - one) / 10000 )) instructions per call"
    done
  done
  echo "== callgrind instructions per simulate run with metrics: (count of 3 runs - count of 1) / 2"
  for run in "configs/simulate/puma560_step.yaml step" "configs/simulate/puma560_step.yaml step tuning" \
             "configs/simulate/pelican_step.yaml step"; do
    # shellcheck disable=SC2086
    set -- $run
    one=$(collected ./build/pbtune_simulate_repeat "$1" "$2" 1 ${3:-})
    three=$(collected ./build/pbtune_simulate_repeat "$1" "$2" 3 ${3:-})
    echo "$run: $(( (three - one) / 2 )) instructions per run"
  done
  echo "== where the PUMA run's go: callgrind, exclusive, one run (with the config's loading)"
  out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" ./build/pbtune_simulate_repeat \
    configs/simulate/puma560_step.yaml step 1 >/dev/null 2>&1
  callgrind_annotate "$out" 2>/dev/null | grep -E "pbtune::|sincos|log1p|exp" | head -16 | cut -c1-110
  rm -f "$out"
fi
