// Google Benchmark of identify (target: a 25 000-sample single-axis log with four free
// parameters by the inverse dynamic method in <= 1 s on this machine; the output-error time is
// reported too). The log is the shipped rotary-axis excitation run, written once as CSV; one
// iteration reads the CSV and identifies (configs/identify/rotary_axis_friction.yaml).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "pbtune/identify/identify.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/io/log_reader.hpp"
#include "pbtune/io/simulate_output.hpp"
#include "pbtune/sim/simulator.hpp"

namespace {

const std::string kDir = std::string(PBTUNE_SOURCE_DIR) + "/configs/identify/";

// A folder of its own under $TMPDIR (else /tmp), made on first use and removed with everything
// in it when the benchmark program ends.
class BenchFolder {
 public:
  BenchFolder() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern =
        (std::filesystem::path(base && *base ? base : "/tmp") / "pbtune_bench_XXXXXX").string();
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~BenchFolder() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  BenchFolder(const BenchFolder&) = delete;
  BenchFolder& operator=(const BenchFolder&) = delete;
  std::string Path(const std::string& name) const {
    if (path_.empty()) throw std::runtime_error("identify_bench: mkdtemp failed");
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

// The excitation log in a temporary CSV, and the identify config reading it.
pbtune::IdentifySetup Setup() {
  static const BenchFolder folder;
  static const std::string csv = [] {
    const pbtune::SimulateConfig sim =
        pbtune::LoadSimulateConfig(kDir + "rotary_axis_excitation.yaml");
    const pbtune::SimResult r =
        pbtune::Simulate(sim.plant, sim.controller, sim.scenarios.front(), sim.options);
    const std::string path = folder.Path("rotary_axis_excite.csv");
    pbtune::WriteFileAtomic(path, pbtune::TrajectoryCsv(sim.plant, sim.controller, r.trajectory));
    return path;
  }();
  pbtune::IdentifySetup setup = pbtune::LoadIdentifyConfig(kDir + "rotary_axis_friction.yaml");
  setup.estimation.front().file = csv;
  return setup;
}

void IdentifyRotaryAxis(benchmark::State& state, pbtune::IdMethod method, int decimation) {
  const pbtune::IdentifySetup setup = Setup();
  pbtune::IdentifyConfig cfg = setup.config;
  cfg.method = method;
  cfg.inverse_dynamics.decimation = decimation;
  double coulomb = 0.0;
  std::size_t samples = 0;
  for (auto _ : state) {
    const pbtune::LogData log = pbtune::ReadLog(setup.estimation.front(), cfg.plant);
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
BENCHMARK_CAPTURE(IdentifyRotaryAxis, inverse_dynamics_every_sample,
                  pbtune::IdMethod::kInverseDynamics, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(IdentifyRotaryAxis, output_error, pbtune::IdMethod::kOutputError, 0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

namespace {

// Output error on long logs (memory must grow linearly with the log). The logs are made by
// scripts/identify_long_logs.py (default build/long_logs, or $PBTUNE_LONG_LOGS): the shipped
// excitation schedules repeated to 1000 s (rotary axis) and 300 s (2DSFJ). One iteration reads
// the CSV and identifies by output error with the shipped identify config (validation logs
// left out). Peak memory: run this case alone under /usr/bin/time -v (docs/identify.md).
void IdentifyLongLog(benchmark::State& state, const std::string& name, const std::string& config) {
  const char* dir = std::getenv("PBTUNE_LONG_LOGS");
  const std::string csv =
      std::string(dir ? dir : PBTUNE_BINARY_DIR "/long_logs") + "/" + name + "_long.csv";
  if (!std::ifstream(csv)) {
    state.SkipWithError(("no " + csv + ": run scripts/identify_long_logs.py first").c_str());
    return;
  }
  pbtune::IdentifySetup setup = pbtune::LoadIdentifyConfig(kDir + config);
  pbtune::IdentifyConfig& cfg = setup.config;
  cfg.method = pbtune::IdMethod::kOutputError;
  setup.estimation.front().file = csv;
  setup.validation.clear();
  std::size_t samples = 0;
  double log_bytes = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    const pbtune::LogData log = pbtune::ReadLog(setup.estimation.front(), cfg.plant);
    const pbtune::IdentifyResult r = pbtune::Identify(cfg, {log}, {});
    samples = log.size();
    log_bytes = static_cast<double>(sizeof(double) * (log.t.size() + log.q.size() + log.u.size()));
    iterations = r.iterations;
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["log_MB"] = log_bytes / 1e6;  // the log in memory (t, q, u as doubles)
  state.counters["solver_iterations"] = iterations;
}

}  // namespace

BENCHMARK_CAPTURE(IdentifyLongLog, rotary_axis_1000s_output_error, std::string("rotary_axis"),
                  std::string("rotary_axis_friction.yaml"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(IdentifyLongLog, quanser_2dsfj_300s_output_error, std::string("quanser_2dsfj"),
                  std::string("quanser_2dsfj_motor_friction.yaml"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
