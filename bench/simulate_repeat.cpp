// pbtune_simulate_repeat CONFIG SCENARIO N [tuning]: simulates (and measures) one scenario of a
// simulate config N times, for instruction counts under callgrind (scripts/performance.sh takes
// the difference between N = 11 and N = 1, which leaves out loading). `tuning`: as the tuner
// runs (no H_d, only the links' metrics). It also prints a fingerprint of the last run: FNV-1a
// over the bits of every recorded number (t, q, qdot, u, x_c, H_d) and the step and event
// counts, so that two builds can be compared bit for bit (the same fingerprint) on any config.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pbtune/io/config.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

namespace {

std::uint64_t Fingerprint(const pbtune::SimResult& r) {
  std::uint64_t hash = 14695981039346656037ull;
  auto add = [&hash](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  };
  const pbtune::Trajectory& tr = r.trajectory;
  for (const std::vector<double>* v : {&tr.t, &tr.q, &tr.v, &tr.u, &tr.xc, &tr.Hd}) {
    add(v->data(), v->size() * sizeof(double));
  }
  add(&r.summary.steps, sizeof r.summary.steps);
  add(&r.summary.friction_events, sizeof r.summary.friction_events);
  return hash;
}

}  // namespace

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
  std::printf(
      "%d runs, %ld RK4 steps each, %ld friction events, sum of link1 IAE %.6g rad s, "
      "fingerprint %016llx\n",
      n, r.summary.steps, r.summary.friction_events, iae,
      static_cast<unsigned long long>(Fingerprint(r)));
  return 0;
}
