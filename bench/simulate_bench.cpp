// Google Benchmark of the closed-loop simulation: one evaluation (simulation + metrics) of a
// shipped config. Targets: exp1_red.yaml, rig-like (1 kHz, dry friction,
// quantisation), 10 s, <= 1 ms; exp1_red_ideal.yaml (continuous) <= 1.5 ms. The horizon sweep
// runs exp1_red.yaml for other durations (time against horizon); `tuning` runs as the tuner does
// (no H_d, only the cost's metrics).
#include <benchmark/benchmark.h>

#include "pbtune/io/config.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

namespace {

void SimulateConfigScenario(benchmark::State& state, const char* file, const char* scenario,
                            bool tuning, double duration) {
  const pbtune::SimulateConfig cfg =
      pbtune::LoadSimulateConfig(std::string(PBTUNE_SOURCE_DIR) + "/configs/paper/" + file);
  pbtune::Scenario sc = cfg.FindScenario(scenario);
  if (duration > 0.0) sc.duration = duration;
  pbtune::SimOptions options = cfg.options;
  pbtune::MetricSelection selection;
  if (tuning) {
    options.record_energy = false;
    selection.coordinates = {0, 1};  // the links, as the shipped tune specs' costs
    selection.actuator_work = false;
  }
  long steps = 0;
  pbtune::SimResult r;  // reused, as the tuner does
  for (auto _ : state) {
    pbtune::Simulate(cfg.plant, cfg.controller, sc, options, r);
    const pbtune::Metrics m = pbtune::ComputeMetrics(cfg.plant, sc, r, cfg.metrics, selection);
    benchmark::DoNotOptimize(m.coordinates.front().steady_state_error);
    steps += r.summary.steps;
  }
  state.counters["rk4_steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(file) + ":" + scenario + (tuning ? " (tuning)" : ""));
}

}  // namespace

BENCHMARK_CAPTURE(SimulateConfigScenario, exp1_red_rig, "exp1_red.yaml", "step", false, 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp1_red_rig_tuning, "exp1_red.yaml", "step", true, 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp1_red_ideal, "exp1_red_ideal.yaml", "step", false, 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp2_satlag_step, "exp2_satlag.yaml", "step", false, 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp2_satlag_clamp, "exp2_satlag.yaml", "clamp", false,
                  0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, exp2_pid_clamp, "exp2_pid.yaml", "clamp", false, 0.0)
    ->Unit(benchmark::kMicrosecond);
// Time against horizon (exp1_red.yaml, rig-like).
BENCHMARK_CAPTURE(SimulateConfigScenario, horizon_2_5s, "exp1_red.yaml", "step", false, 2.5)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, horizon_5s, "exp1_red.yaml", "step", false, 5.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, horizon_20s, "exp1_red.yaml", "step", false, 20.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SimulateConfigScenario, horizon_40s, "exp1_red.yaml", "step", false, 40.0)
    ->Unit(benchmark::kMicrosecond);
