// Google Benchmark of the exported C step (target: <= 200 ns per call for 6 joints).
// The 6-joint coefficient sets are synthetic (bench/export_synth.cpp): pbtune has no 6-DoF plant
// yet. Each call reads the next of 1024 precomputed readings, so nothing is constant-folded.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "synth6_lag.h"
#include "synth6_pid.h"
#include "synth6_pid_backcalc.h"
#include "synth6_pid_clamping.h"
#include "synth6_satlag.h"

namespace {

const double kTarget[6] = {1.0, -1.0, 0.5, -0.5, 0.25, -0.25};

// Arg 0: large errors (up to 1.8 rad), every joint of every law at its 0.5 N m clamp: the worst
// case (the PID's anti-windup works on every RK4 stage). Arg 1: tracking within 10 mrad of the
// target, nothing saturates.
std::vector<double> Readings(bool near_target) {
  std::vector<double> y(1024 * 6);
  for (int k = 0; k < 1024; ++k) {
    for (int i = 0; i < 6; ++i) {
      y[k * 6 + i] =
          near_target ? kTarget[i] + 0.01 * std::sin(0.01 * k + i) : 0.8 * std::sin(0.01 * k + i);
    }
  }
  return y;
}

#define PBTUNE_STEP_BENCH(id)                                                \
  void Step_##id(benchmark::State& state) {                                  \
    id##_coefficients k;                                                     \
    id##_default_coefficients(&k);                                           \
    id##_controller c;                                                       \
    if (id##_init(&c, &k, 1000.0) != 0) state.SkipWithError("init refused"); \
    const std::vector<double> y = Readings(state.range(0) == 1);             \
    double u[6];                                                             \
    std::size_t k_sample = 0;                                                \
    for (auto _ : state) {                                                   \
      id##_step(&c, &y[(k_sample++ & 1023) * 6], kTarget, nullptr, u);       \
      benchmark::DoNotOptimize(u);                                           \
      benchmark::ClobberMemory();                                            \
    }                                                                        \
  }                                                                          \
  BENCHMARK(Step_##id)->Arg(0)->Arg(1);

PBTUNE_STEP_BENCH(synth6_lag)
PBTUNE_STEP_BENCH(synth6_satlag)
PBTUNE_STEP_BENCH(synth6_pid)
PBTUNE_STEP_BENCH(synth6_pid_clamping)
PBTUNE_STEP_BENCH(synth6_pid_backcalc)

}  // namespace
