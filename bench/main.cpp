// pbtune's benchmarks: simulate_bench.cpp (one closed-loop evaluation) and tune_bench.cpp
// (a whole shipped tune). Run: ./build/pbtune_bench [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
