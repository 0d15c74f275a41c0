// Google Benchmark of `pbtune analyze`'s library call (the target: the analysis of a 2DSFJ
// design <= 10 ms): compensator Bode, continuous and sampled modes, both broken loops (continuous
// and sampled with the zero-order hold, up to Nyquist), for each
// shipped 2DSFJ lag-type design. Loading the files is outside the timed loop.
#include <benchmark/benchmark.h>

#include "pbtune/analyze/analyze.hpp"
#include "pbtune/io/config.hpp"

namespace {

void AnalyzeGainFile(benchmark::State& state, const char* name) {
  const std::string path = std::string(PBTUNE_SOURCE_DIR) + "/configs/gains/" + name + ".yaml";
  pbtune::Plant plant;
  std::string plant_path;
  pbtune::LoadGainFilePlant(path, plant, plant_path);
  const pbtune::GainFile g = pbtune::LoadGainFile(path, plant);
  pbtune::AnalyzeOptions options;
  options.sample_rate = g.sample_rate > 0 ? g.sample_rate : 1000.0;
  const pbtune::Vec target = g.target.size() ? g.target : pbtune::Vec::Ones(plant.m());
  for (auto _ : state) {
    const pbtune::Analysis a = pbtune::Analyze(plant, g.controller, target, options);
    benchmark::DoNotOptimize(a.loops.front().phase_margin);
  }
  state.SetLabel(name);
}

BENCHMARK_CAPTURE(AnalyzeGainFile, tuned_satlag, "tuned_satlag")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AnalyzeGainFile, tuned_lag, "tuned_lag")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AnalyzeGainFile, paper_exp1_red, "paper_exp1_red")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AnalyzeGainFile, paper_exp2_pid, "paper_exp2_pid")->Unit(benchmark::kMillisecond);

}  // namespace
