// Loads a simulate config, simulates each of its scenarios with the installed library and prints
// the steady-state error of every coordinate:
//   <scenario> <coordinate> e_ss <value, %.17g> <unit>
// Usage: pbtune_consumer CONFIG. Exit 2 on a user error, 3 on a numerical failure.
#include <cstdio>
#include <exception>

#include "pbtune/error.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pbtune_consumer CONFIG\n");
    return 2;
  }
  try {
    const pbtune::SimulateConfig cfg = pbtune::LoadSimulateConfig(argv[1]);
    for (const pbtune::Scenario& sc : cfg.scenarios) {
      const pbtune::SimResult r = pbtune::Simulate(cfg.plant, cfg.controller, sc, cfg.options);
      if (!r.summary.usable()) {
        std::fprintf(stderr, "%s: %s\n", sc.name.c_str(), r.summary.message.c_str());
        return 3;
      }
      const pbtune::Metrics m = pbtune::ComputeMetrics(cfg.plant, sc, r, cfg.metrics);
      for (const pbtune::CoordinateMetrics& c : m.coordinates) {
        std::printf("%s %s e_ss %.17g %s\n", sc.name.c_str(), c.name.c_str(), c.steady_state_error,
                    cfg.plant.PositionUnit());
      }
    }
  } catch (const pbtune::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 4;
  }
  return 0;
}
