// Loading of pbtune's YAML files. Every error is an InputError whose one-line message names the
// file, the key path, yaml-cpp's line and column, and what was expected:
//   configs/x.yaml:12:10: controller.alpha[2]: alpha of joint motor2 is 0.9; a lag needs alpha > 1
// Unknown (misspelled) keys are errors. Schemas are documented in README.md.
#pragma once

#include <string>
#include <vector>

#include "pbtune/controller.hpp"
#include "pbtune/metrics.hpp"
#include "pbtune/plant.hpp"
#include "pbtune/simulator.hpp"

namespace pbtune {

// A plant file (configs/plants/*.yaml).
Plant LoadPlantFile(const std::string& path);

// A simulate config (configs/paper/*.yaml): plant (file + overrides), controller, simulation
// options, metric options and named scenarios.
struct SimulateConfig {
  std::string path;
  std::string plant_path;
  Plant plant;
  Controller controller;
  SimOptions options;
  MetricOptions metrics;
  std::vector<Scenario> scenarios;

  const Scenario& FindScenario(const std::string& name) const;  // throws InputError
};
SimulateConfig LoadSimulateConfig(const std::string& path);

}  // namespace pbtune
