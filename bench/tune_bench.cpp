// Google Benchmark of tuning. TuneShippedSpec: one whole shipped tune per iteration, for every
// spec of configs/tune/ on 2 and 1 threads (targets: the 2DSFJ's saturated-lag tune <= 10 s on 2
// threads; the PUMA 560's, 42 design variables on a 6-joint flexible chain, <= 10 min on 2 cores);
// counters: evaluations, designs and simulations per second, and simulations per second per core
// (per thread used); CPU time is the process's (every thread). EvaluateDesign: the cost of one
// design (the spec's initial one) again and again, for the scaling in the number of scenarios
// (the spec's scenarios repeated `copies` times), in the horizon (every scenario's times scaled)
// and in threads.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pbtune/io/tune_spec_loader.hpp"
#include "pbtune/tune/tuner.hpp"

namespace {

pbtune::TuneSpec Spec(const char* file) {
  return pbtune::LoadTuneSpec(std::string(PBTUNE_SOURCE_DIR) + "/configs/tune/" + file);
}

void TuneShippedSpec(benchmark::State& state, const char* file) {
  pbtune::TuneSpec spec = Spec(file);
  const int threads = static_cast<int>(state.range(0));
  spec.search.threads = threads;
  int evaluations = 0;
  double cost = 0.0;
  for (auto _ : state) {
    const pbtune::TuneResult r = pbtune::Tune(spec);
    evaluations += r.evaluations;
    cost = r.evaluation.cost;
  }
  const double sims = static_cast<double>(spec.scenarios.size() * spec.variants.size());
  state.counters["designs_per_s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  state.counters["simulations_per_s"] =
      benchmark::Counter(evaluations * sims, benchmark::Counter::kIsRate);
  state.counters["simulations_per_s_per_core"] =
      benchmark::Counter(evaluations * sims / threads, benchmark::Counter::kIsRate);
  state.counters["cost"] = cost;
  state.counters["evaluations"] = evaluations;
  state.SetLabel(file);
}

void EvaluateDesign(benchmark::State& state, const char* file) {
  pbtune::TuneSpec spec = Spec(file);
  const int threads = static_cast<int>(state.range(0)), copies = static_cast<int>(state.range(1));
  const double horizon = static_cast<double>(state.range(2)) / 100.0;
  for (pbtune::TuneScenario& ts : spec.scenarios) {
    ts.scenario.duration *= horizon;
    ts.scenario.release_time *= horizon;
  }
  const std::vector<pbtune::TuneScenario> once = spec.scenarios;
  for (int c = 1; c < copies; ++c) {
    spec.scenarios.insert(spec.scenarios.end(), once.begin(), once.end());
  }
  pbtune::Evaluator evaluator(spec, threads);
  const pbtune::DesignSpace space(spec);
  const pbtune::Controller controller = space.ToController(space.Initial());
  long sims = 0;
  for (auto _ : state) {
    const pbtune::Evaluation e = evaluator.Evaluate(controller);
    benchmark::DoNotOptimize(e.cost);
    sims += evaluator.Simulations();
  }
  state.counters["simulations_per_s"] =
      benchmark::Counter(static_cast<double>(sims), benchmark::Counter::kIsRate);
  state.counters["simulations_per_s_per_core"] =
      benchmark::Counter(static_cast<double>(sims) / threads, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(file) + ", " + std::to_string(spec.scenarios.size()) +
                 " scenarios, horizons x" + std::to_string(state.range(2)) + " %");
}

}  // namespace

// TuneShippedSpec/<spec>/<threads>: every configs/tune/*.yaml (name without the 2DSFJ's
// "quanser_2dsfj_" prefix), on 2 and 1 threads, one whole tune each.
const bool kTuneSpecsRegistered = [] {
  std::vector<std::string> files;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(PBTUNE_SOURCE_DIR) + "/configs/tune")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  static std::vector<std::string> kept;  // the file names outlive the registration
  kept = files;
  for (const std::string& file : kept) {
    std::string name = file.substr(0, file.size() - 5);
    const std::string prefix = "quanser_2dsfj_";
    if (name.compare(0, prefix.size(), prefix) == 0) name = name.substr(prefix.size());
    benchmark::RegisterBenchmark(("TuneShippedSpec/" + name).c_str(), TuneShippedSpec, file.c_str())
        ->Arg(2)
        ->Arg(1)
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  }
  return true;
}();
// {threads, copies of the spec's 2 scenarios, horizon in % of the spec's (durations and the
// clamp's release time scaled)}
BENCHMARK_CAPTURE(EvaluateDesign, satlag, "quanser_2dsfj_satlag.yaml")
    ->Args({1, 1, 100})
    ->Args({2, 1, 100})
    ->Args({1, 2, 100})
    ->Args({2, 2, 100})
    ->Args({1, 4, 100})
    ->Args({2, 4, 100})
    ->Args({1, 1, 50})
    ->Args({1, 1, 200})
    ->Args({1, 1, 400})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
