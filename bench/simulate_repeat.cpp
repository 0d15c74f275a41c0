// pbtune_simulate_repeat CONFIG SCENARIO N [tuning]: simulates (and measures) one scenario of a
// simulate config N times, for instruction counts under callgrind (scripts/performance.sh takes
// the difference between N = 11 and N = 1, which leaves out loading). `tuning`: as the tuner
// runs (no H_d, only the links' metrics).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pbtune/io/config.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: pbtune_simulate_repeat CONFIG SCENARIO N [tuning]\n");
    return 2;
  }
  const pbtune::SimulateConfig cfg = pbtune::LoadSimulateConfig(argv[1]);
  const pbtune::Scenario& sc = cfg.FindScenario(argv[2]);
  const int n = std::atoi(argv[3]);
  pbtune::SimOptions options = cfg.options;
  pbtune::MetricSelection selection;
  if (argc > 4 && std::string(argv[4]) == "tuning") {
    options.record_energy = false;
    selection.coordinates = {0, 1};
    selection.actuator_work = false;
  }
  pbtune::SimResult r;
  double iae = 0.0;
  for (int i = 0; i < n; ++i) {
    pbtune::Simulate(cfg.plant, cfg.controller, sc, options, r);
    iae += pbtune::ComputeMetrics(cfg.plant, sc, r, cfg.metrics, selection).coordinates[0].iae;
  }
  std::printf("%d runs, %ld RK4 steps each, sum of link1 IAE %.6g rad s\n", n, r.summary.steps,
              iae);
  return 0;
}
