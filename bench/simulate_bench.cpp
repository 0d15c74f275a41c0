// Google Benchmark of the closed-loop simulation: one 10 s evaluation of a shipped config.
// Target (issue 2): exp1_red.yaml, rig-like (1 kHz, dry friction, quantisation), <= 1 ms.
#include <benchmark/benchmark.h>

#include "pbtune/config.hpp"
#include "pbtune/metrics.hpp"
#include "pbtune/simulator.hpp"

namespace {

void SimulateConfigScenario(benchmark::State& state, const char* file, const char* scenario) {
  const pbtune::SimulateConfig cfg =
      pbtune::LoadSimulateConfig(std::string(PBTUNE_SOURCE_DIR) + "/configs/paper/" + file);
  const pbtune::Scenario& sc = cfg.FindScenario(scenario);
  long steps = 0;
  pbtune::SimResult r;  // reused, as the tuner does
  for (auto _ : state) {
    pbtune::Simulate(cfg.plant, cfg.controller, sc, cfg.options, r);
    const pbtune::Metrics m = pbtune::ComputeMetrics(cfg.plant, sc, r, cfg.metrics);
    benchmark::DoNotOptimize(m.coordinates.front().steady_state_error);
    steps += r.summary.steps;
  }
  state.counters["rk4_steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.SetLabel(std::string(file) + ":" + scenario);
}

}  // namespace

BENCHMARK_CAPTURE(SimulateConfigScenario, exp1_red_rig, "exp1_red.yaml", "step")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp1_red_ideal, "exp1_red_ideal.yaml", "step")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp2_satlag_clamp, "exp2_satlag.yaml", "clamp")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp2_pid_clamp, "exp2_pid.yaml", "clamp")
    ->Unit(benchmark::kMicrosecond);

