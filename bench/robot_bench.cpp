// Google Benchmark of the shipped 6-DoF flexible-joint arm through the simulator: one 10 s
// rig-like run (1 kHz sampled saturated lag with gravity compensation, dry friction per
// direction, quantised encoders) of configs/simulate/puma560_step.yaml, the PUMA 560 with joints
// 1-3 flexible (9 coordinates), with its metrics, as one tuner evaluation. Target: <= 20 ms.
// BM_Puma560RigLike10sTuning runs as the tuner does (no H_d recorded). The Pelican's rig-like
// step (2 coordinates, 10 s) is there for scale.
#include <benchmark/benchmark.h>

#include <string>

#include "pbtune/io/config.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

namespace {

void RobotRun(benchmark::State& state, const char* file, bool tuning) {
  const pbtune::SimulateConfig cfg =
      pbtune::LoadSimulateConfig(std::string(PBTUNE_SOURCE_DIR) + "/configs/simulate/" + file);
  pbtune::Scenario sc = cfg.FindScenario("step");
  sc.duration = 10.0;  // s
  pbtune::SimOptions options = cfg.options;
  if (tuning) options.record_energy = false;
  long steps = 0;
  pbtune::SimResult r;  // reused, as the tuner does
  for (auto _ : state) {
    pbtune::Simulate(cfg.plant, cfg.controller, sc, options, r);
    const pbtune::Metrics m = pbtune::ComputeMetrics(cfg.plant, sc, r, cfg.metrics);
    benchmark::DoNotOptimize(m.coordinates.front().steady_state_error);
    steps += r.summary.steps;
  }
  state.counters["rk4_steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.SetLabel(std::string(file) + ":step 10 s" + (tuning ? " (tuning)" : ""));
}

}  // namespace

BENCHMARK_CAPTURE(RobotRun, puma560_rig_10s, "puma560_step.yaml", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RobotRun, puma560_rig_10s_tuning, "puma560_step.yaml", true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RobotRun, pelican_rig_10s, "pelican_step.yaml", false)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
