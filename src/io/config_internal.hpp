// Parsers of the sections that several file kinds share (simulate configs, gain files, tune
// specs). Internal to the library.
#pragma once

#include <string>
#include <vector>

#include "pbtune/io/config.hpp"
#include "yaml_reader.hpp"

namespace pbtune::detail {

// `path` relative to the folder of `relative_to_file` (absolute paths unchanged).
std::string ResolvePath(const std::string& relative_to_file, const std::string& path);
// A plant file's mapping (the schema of docs/formats.md), wherever it is: a plant file's root or
// a config's inline plant; messages name the node's file, line and key path.
Plant ParsePlant(const YamlNode& root);
// A plant entry: a path, or {file, ideal, actuator_limit}. Sets plant_path.
Plant ParsePlantEntry(const YamlNode& entry, std::string& plant_path);
// One coordinate's friction entry {coulomb, breakaway, stribeck_velocity, stribeck_exponent,
// viscous, offset}; each level but the offset one number or {positive, negative}
// (friction.hpp). Values are checked by Plant::Validate.
DryFriction<double> ParseDryFriction(const YamlNode& entry);
// The index of a coordinate by name (fails naming the plant's coordinates).
int CoordinateIndex(const YamlNode& node, const std::string& name, const Plant& plant);
// A parameter `kind` ("coulomb", ...) of coordinate `coordinate`; fails when the family lacks it.
ParameterId ParseParameterId(const YamlNode& node, int coordinate, const std::string& kind,
                             const Plant& plant);
Controller ParseController(const YamlNode& node, const Plant& plant, GainRules rules);
SimOptions ParseOptions(const YamlNode& node);
MetricOptions ParseMetricOptions(const YamlNode& node);
// MetricOptions::ValidateFor at the scenario's node.
void CheckMetricWindow(const YamlNode& scenario_node, const MetricOptions& metrics,
                       const Scenario& scenario);
// A named scenario; `extra_keys` are allowed beside the scenario's own (a tune spec's weight).
Scenario ParseScenario(const std::string& name, const YamlNode& node, const Plant& plant,
                       const std::vector<std::string>& extra_keys = {});

}  // namespace pbtune::detail
