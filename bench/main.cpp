// pbtune's benchmarks: simulate_bench.cpp (one closed-loop evaluation, horizon sweep),
// tune_bench.cpp (whole shipped tunes; one design's cost against scenarios and threads) and
// identify_bench.cpp (a 25 000-sample log). docs/performance.md and scripts/performance.sh use
// them. Run: ./build/pbtune_bench [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
