#!/usr/bin/env bash
# Regenerates every number docs/export.md prints: the example export of the tuned lag, the
# agreement of the exported C with the simulator over every shipped design, and the benchmark
# of the exported 6-joint step. Usage: bash scripts/export_numbers.sh (after scripts/build.sh);
# BEFORE=OTHER_BUILD_DIR bash scripts/export_numbers.sh also benchmarks another build.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j2 --target pbtune_cli export_test pbtune_bench >/dev/null
mkdir -p out/export
./build/pbtune export configs/gains/tuned_lag.yaml --format c --format ros2-control --format matlab \
  -o out/export/tuned_lag
echo "--- decay factors of the example (out/export/tuned_lag.m)"
grep -E '\.(decay|Ad) =' out/export/tuned_lag.m
echo "--- exported C against the simulator (tests/export_test.cpp)"
./build/export_test --gtest_filter='ExportC.AgreesWithTheSimulatorsControllerOnEveryShippedDesign' |
  grep 'export C vs simulator'
echo "--- the exported step, synthetic 6-joint coefficients (bench/export_bench.cpp)"
./build/pbtune_bench --benchmark_filter='Step_' --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true 2>/dev/null | grep -E 'median|Benchmark'
# BEFORE=/path/to/another/build: that build's benchmark, interleaved with this one's twice, so
# that both see the same load.
if [ -n "${BEFORE:-}" ]; then
  for round in 1 2; do
    for b in "$BEFORE" build; do
      echo "--- round $round: $b/pbtune_bench"
      "$b"/pbtune_bench --benchmark_filter='Step_synth6_(satlag|pid_backcalc)' --benchmark_repetitions=5 \
        --benchmark_report_aggregates_only=true 2>/dev/null | grep -E 'median'
    done
  done
fi
echo "--- instructions per call of the exported step (callgrind; independent of the machine's load)"
if command -v valgrind >/dev/null; then
  synth=build/export_synth
  cat >out/export/step_driver.c <<'C'
#include <math.h>
#include <stdio.h>
#include "synth6_lag.h"
#include "synth6_pid.h"
#include "synth6_pid_backcalc.h"
#include "synth6_pid_clamping.h"
#include "synth6_satlag.h"
/* 10000 steps on the benchmark's saturating readings (bench/export_bench.cpp, Arg 0). */
#define RUN(id)                                                              \
  {                                                                          \
    id##_coefficients k;                                                     \
    id##_controller c;                                                       \
    id##_default_coefficients(&k);                                           \
    if (id##_init(&c, &k, 1000.0) != 0) return 1;                            \
    for (int n = 0; n < 10000; ++n) {                                        \
      double y[6];                                                           \
      for (int i = 0; i < 6; ++i) y[i] = 0.8 * sin(0.01 * (n & 1023) + i);   \
      id##_step(&c, y, t, NULL, u);                                          \
      s += u[0];                                                             \
    }                                                                        \
  }
int main(int argc, char **argv) {
  const double t[6] = {1.0, -1.0, 0.5, -0.5, 0.25, -0.25};
  double u[6], s = 0.0;
  const char w = argc > 1 ? argv[1][0] : '0';
  if (w == '0') RUN(synth6_lag)
  if (w == '1') RUN(synth6_satlag)
  if (w == '2') RUN(synth6_pid)
  if (w == '3') RUN(synth6_pid_backcalc)
  if (w == '4') RUN(synth6_pid_clamping)
  printf("%g\n", s);
  return 0;
}
C
  cc -O3 -std=c99 -I"$synth" out/export/step_driver.c "$synth"/synth6_*.c -o out/export/step_driver -lm
  for w in 0 1 2 3 4; do
    valgrind --tool=callgrind --callgrind-out-file=out/export/callgrind.$w out/export/step_driver $w \
      >/dev/null 2>&1
    callgrind_annotate --inclusive=yes out/export/callgrind.$w 2>/dev/null | grep -E '_step ' |
      head -1 | awk '{gsub(",", "", $1); sub(".*:", "", $3); printf "%s: %d instructions per call\n", $3, $1 / 10000}'
  done
else
  echo "valgrind not installed: skipped"
fi
