// What `pbtune identify` writes: the report, its JSON and the identified plant file. Schemas in
// docs/formats.md.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "pbtune/identify/identify.hpp"

namespace pbtune {

// Estimates with standard deviations, the fit of every log, condition number, notes.
std::string IdentifyReport(const IdentifyConfig& config, const IdentifyResult& result);
nlohmann::json IdentifyJson(const IdentifyConfig& config, const IdentifyResult& result);
// A plant file (the schema LoadPlantFile reads) after `header` (comment lines), units in comments.
std::string PlantFile(const Plant& plant, const std::string& header);
// The identified plant's file: provenance, estimates and fits as comments, then PlantFile with
// the standard deviations. `output_path` makes the paths in the comments relative to the file.
std::string IdentifiedPlantFile(const IdentifyConfig& config, const IdentifyResult& result,
                                const std::string& output_path);

}  // namespace pbtune
