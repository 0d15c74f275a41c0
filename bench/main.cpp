// pbtune's benchmarks: simulate_bench.cpp (one closed-loop evaluation), tune_bench.cpp
// (a whole shipped tune) and identify_bench.cpp (a 25 000-sample log). Run: ./build/pbtune_bench [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
