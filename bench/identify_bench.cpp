// Google Benchmark of identify (issue 5 target: a 25 000-sample single-axis log with four free
// parameters by the inverse dynamic method in <= 1 s on this machine; the output-error time is
// reported too). The log is the shipped rotary-axis excitation run, written once as CSV; one
// iteration reads the CSV and identifies (configs/identify/rotary_axis_friction.yaml).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "pbtune/config.hpp"
#include "pbtune/identify.hpp"
#include "pbtune/output.hpp"
#include "pbtune/simulator.hpp"

namespace {

const std::string kDir = std::string(PBTUNE_SOURCE_DIR) + "/configs/identify/";

// The excitation log in a temporary CSV, and the identify config reading it.
pbtune::IdentifyConfig Setup() {
  static const std::string csv = [] {
    const pbtune::SimulateConfig sim = pbtune::LoadSimulateConfig(kDir + "rotary_axis_excitation.yaml");
    const pbtune::SimResult r = pbtune::Simulate(sim.plant, sim.controller, sim.scenarios.front(), sim.options);
    const std::string path = "/tmp/pbtune_bench_rotary_axis_excite.csv";
    pbtune::WriteFileAtomic(path, pbtune::TrajectoryCsv(sim.plant, sim.controller, r.trajectory));
    return path;
  }();
  pbtune::IdentifyConfig cfg = pbtune::LoadIdentifyConfig(kDir + "rotary_axis_friction.yaml");
  cfg.estimation.front().file = csv;
  return cfg;
}

void IdentifyRotaryAxis(benchmark::State& state, pbtune::IdMethod method, int decimation) {
  pbtune::IdentifyConfig cfg = Setup();
  cfg.method = method;
  cfg.inverse_dynamics.decimation = decimation;
  double coulomb = 0.0;
  std::size_t samples = 0;
  for (auto _ : state) {
    const pbtune::LogData log = pbtune::ReadLog(cfg.estimation.front(), cfg.plant);
    const pbtune::IdentifyResult r = pbtune::Identify(cfg, {log}, {});
    coulomb = r.estimate[2];
    samples = log.size();
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["coulomb_Nm"] = coulomb;
}

}  // namespace

// decimation 0 = the default (25 at 1 kHz and a 10 Hz cut-off); 1 = every sample.
BENCHMARK_CAPTURE(IdentifyRotaryAxis, inverse_dynamics, pbtune::IdMethod::kInverseDynamics, 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(IdentifyRotaryAxis, inverse_dynamics_every_sample, pbtune::IdMethod::kInverseDynamics, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(IdentifyRotaryAxis, output_error, pbtune::IdMethod::kOutputError, 0)
    ->Unit(benchmark::kMillisecond)->Iterations(2);
