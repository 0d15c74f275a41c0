#!/usr/bin/env bash
# Regenerates the numbers of docs/performance.md, "Chain dynamics" (and docs/robots.md, which
# quotes them): Google Benchmark times of M, C qd and g of the 6-joint chains
# (bench/chain_bench.cpp) and callgrind instruction counts of one DynamicsTermsInto call on the
# shipped PUMA 560 and the 6-joint test chain (bench/chain_repeat.cpp).
# Usage: bash scripts/chain_performance.sh   (needs valgrind for the instruction counts)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j 2 --target pbtune_chain_bench pbtune_chain_repeat >/dev/null

echo "== M, C qd, g (and the PUMA's plant, 9 coordinates), median of 5; load: $(cut -d' ' -f1-3 /proc/loadavg)"
./build/pbtune_chain_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  2>/dev/null | grep -E "median|Benchmark"

if command -v valgrind >/dev/null; then
  echo "== callgrind instructions per DynamicsTermsInto call: (count of 11000 calls - count of 1000) / 10000"
  for urdf in configs/robots/puma560.urdf tests/data/robots/test_chain6.urdf; do
    count() {
      valgrind --tool=callgrind --callgrind-out-file=/dev/null ./build/pbtune_chain_repeat "$urdf" "$1" 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
    }
    one=$(count 1000)
    eleven=$(count 11000)
    echo "$urdf: $(( (eleven - one) / 10000 )) instructions per call"
  done
  echo "== where they go: callgrind, exclusive, 20 000 calls on the PUMA 560 (divide by 20 000)"
  out=$(mktemp)
  valgrind --tool=callgrind --callgrind-out-file="$out" ./build/pbtune_chain_repeat \
    configs/robots/puma560.urdf 20000 >/dev/null 2>&1
  callgrind_annotate "$out" 2>/dev/null | grep -E "pbtune::|sincos" | head -14 | cut -c1-110
  rm -f "$out"
fi
