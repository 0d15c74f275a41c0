// Google Benchmark of the exported C step (issue 13 target: <= 200 ns per call for 6 joints).
// The 6-joint coefficient sets are synthetic (bench/export_synth.cpp): pbtune has no 6-DoF plant
// yet. Each call reads the next of 1024 precomputed readings, so nothing is constant-folded.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "synth6_lag.h"
#include "synth6_pid.h"
#include "synth6_pid_backcalc.h"
#include "synth6_satlag.h"

namespace {

std::vector<double> Readings() {
  std::vector<double> y(1024 * 6);
  for (int k = 0; k < 1024; ++k) {
    for (int i = 0; i < 6; ++i) y[k * 6 + i] = 0.8 * std::sin(0.01 * k + i);
  }
  return y;
}

#define PBTUNE_STEP_BENCH(id)                                                   \
  void Step_##id(benchmark::State& state) {                                     \
    id##_coefficients k;                                                        \
    id##_default_coefficients(&k);                                              \
    id##_controller c;                                                          \
    if (id##_init(&c, &k, 1000.0) != 0) state.SkipWithError("init refused");    \
    const std::vector<double> y = Readings();                                   \
    const double target[6] = {1.0, -1.0, 0.5, -0.5, 0.25, -0.25};               \
    double u[6];                                                                \
    std::size_t k_sample = 0;                                                   \
    for (auto _ : state) {                                                      \
      id##_step(&c, &y[(k_sample++ & 1023) * 6], target, nullptr, u);           \
      benchmark::DoNotOptimize(u);                                              \
      benchmark::ClobberMemory();                                               \
    }                                                                           \
  }                                                                             \
  BENCHMARK(Step_##id);

PBTUNE_STEP_BENCH(synth6_lag)
PBTUNE_STEP_BENCH(synth6_satlag)
PBTUNE_STEP_BENCH(synth6_pid)
PBTUNE_STEP_BENCH(synth6_pid_backcalc)

}  // namespace
