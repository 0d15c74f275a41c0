// Google Benchmark of tuning. TuneShippedSpec: one whole shipped tune per iteration
// (targets: the 2DSFJ's saturated-lag tune <= 10 s on 2 threads; the PUMA 560's, 42 design
// variables on a 6-joint flexible chain, <= 10 min on 2 cores, its CPU time that of the whole
// process, every thread); counters: evaluations, designs and simulations per second, and
// simulations per second per core (per thread used). EvaluateDesign: the cost of one
// design (the spec's initial one) again and again, for the scaling in the number of scenarios
// (the spec's scenarios repeated `copies` times) and of threads.
#include <benchmark/benchmark.h>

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
  state.SetLabel(std::string(file) + ", " + std::to_string(spec.scenarios.size()) + " scenarios");
}

}  // namespace

BENCHMARK_CAPTURE(TuneShippedSpec, satlag, "quanser_2dsfj_satlag.yaml")
    ->Arg(2)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(TuneShippedSpec, lag, "quanser_2dsfj_lag.yaml")
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(TuneShippedSpec, pid, "quanser_2dsfj_pid.yaml")
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(TuneShippedSpec, pid_antiwindup, "quanser_2dsfj_pid_antiwindup.yaml")
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(TuneShippedSpec, puma560_satlag, "puma560_satlag.yaml")
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
// {threads, copies of the spec's 2 scenarios}
BENCHMARK_CAPTURE(EvaluateDesign, satlag, "quanser_2dsfj_satlag.yaml")
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 2})
    ->Args({2, 2})
    ->Args({1, 4})
    ->Args({2, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
