// Google Benchmark of the shipped saturated-lag tune (issue 4 target: <= 60 s on this 2-core
// machine). One iteration is one whole tune; the counters give designs and simulations per s.
#include <benchmark/benchmark.h>

#include "pbtune/tuner.hpp"

namespace {

void TuneShippedSpec(benchmark::State& state, const char* file) {
  pbtune::TuneSpec spec =
      pbtune::LoadTuneSpec(std::string(PBTUNE_SOURCE_DIR) + "/configs/tune/" + file);
  spec.search.threads = static_cast<int>(state.range(0));
  int evaluations = 0;
  double cost = 0.0;
  for (auto _ : state) {
    const pbtune::TuneResult r = pbtune::Tune(spec);
    evaluations += r.evaluations;
    cost = r.evaluation.cost;
  }
  const double sims = static_cast<double>(spec.scenarios.size() * spec.variants.size());
  state.counters["designs_per_s"] =
      benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  state.counters["simulations_per_s"] =
      benchmark::Counter(evaluations * sims, benchmark::Counter::kIsRate);
  state.counters["cost"] = cost;
  state.SetLabel(file);
}

}  // namespace

BENCHMARK_CAPTURE(TuneShippedSpec, satlag, "quanser_2dsfj_satlag.yaml")
    ->Arg(2)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(TuneShippedSpec, lag, "quanser_2dsfj_lag.yaml")
    ->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
