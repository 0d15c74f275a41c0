// Loading of pbtune's YAML files. Every error is an InputError whose one-line message names the
// file, the key path, yaml-cpp's line and column, and what was expected:
//   configs/x.yaml:12:10: controller.alpha[2]: alpha of joint motor2 is 0.9; a lag needs alpha > 1
// Unknown (misspelled) keys are errors. Schemas are in docs/formats.md.
#pragma once

#include <string>
#include <vector>

#include "pbtune/control/controller.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {

// A plant file (configs/plants/*.yaml).
Plant LoadPlantFile(const std::string& path);

// Whether loading enforces the controller's rules (alpha > 1, positive gains). `verify` loads
// without them, so that it can report a broken file check by check instead of refusing it.
enum class GainRules { kEnforce, kReport };

// Checks a file is meant to fail, with the reason (key `expected_failures: {check: reason}`).
using ExpectedFailures = std::vector<std::pair<std::string, std::string>>;

// A gain file (configs/gains/*.yaml; written by `tune`): a controller section in the schema of
// a simulate config's, plus optional `plant` (as in a simulate config, relative to the file),
// `target` (q_a*, m entries, or the whole q*, n entries, for verify), `sample_rate` (Hz, the
// controller rate the gains were designed at; `export` needs it), `expected_failures` (names
// from CheckIds()), and informational sections a tuner writes.
struct GainFile {
  std::string path;
  std::string plant_path;  // empty when the file names none
  Controller controller;
  Vec target;               // q_a* (m) or q* (n); empty when the file gives none
  double sample_rate{0.0};  // Hz, `sample_rate`: the controller rate of the design; 0 when none
  std::string description;
  ExpectedFailures expected_failures;
};
// Loads a gain file for `plant`; `plant_override` (when not empty) replaces the file's plant.
GainFile LoadGainFile(const std::string& path, const Plant& plant,
                      GainRules rules = GainRules::kEnforce);
// The plant a gain file names (a path, or {file, ideal, actuator_limit} as in a simulate config),
// with its resolved path; false when the file names none.
bool LoadGainFilePlant(const std::string& path, Plant& plant, std::string& plant_path);

// A simulate config (configs/paper/*.yaml): plant (file + overrides), controller (inline or the
// path of a gain file), simulation options, metric options and named scenarios.
struct SimulateConfig {
  std::string path;
  std::string plant_path;
  std::string controller_path;  // the gain file `controller` names; empty when inline
  Plant plant;
  Controller controller;
  SimOptions options;
  MetricOptions metrics;
  std::vector<Scenario> scenarios;
  ExpectedFailures expected_failures;

  const Scenario& FindScenario(const std::string& name) const;  // throws InputError
};
SimulateConfig LoadSimulateConfig(const std::string& path, GainRules rules = GainRules::kEnforce);

// True when the YAML file at `path` is a simulate config (it has `scenarios`), false for a gain
// file. Throws InputError when it cannot be read.
bool IsSimulateConfig(const std::string& path);

}  // namespace pbtune
