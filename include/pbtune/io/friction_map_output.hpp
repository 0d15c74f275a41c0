// What `pbtune identify` writes for method friction_map: the report, its JSON and the plant file
// with the fitted friction. Schemas in docs/formats.md.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "pbtune/identify/friction_map.hpp"
#include "pbtune/io/identify_config.hpp"

namespace pbtune {

// Per coordinate: the estimates with standard deviations, the residuals, the points (with the
// model's value and their source); then the resolved settings, warnings and notes.
std::string FrictionMapReport(const IdentifySetup& setup,
                              const std::vector<std::vector<FrictionPoint>>& points,
                              const FrictionMapResult& result);
nlohmann::json FrictionMapJson(const IdentifySetup& setup,
                               const std::vector<std::vector<FrictionPoint>>& points,
                               const FrictionMapResult& result);
// The plant with the fitted friction: provenance and estimates as comments, then PlantFile.
std::string FrictionMapPlantFile(const IdentifySetup& setup, const FrictionMapResult& result,
                                 const std::string& output_path);

}  // namespace pbtune
