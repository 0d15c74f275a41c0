// What `pbtune identify` writes: the report, its JSON and the identified plant file. Schemas in
// docs/formats.md.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "pbtune/identify/identify.hpp"
#include "pbtune/io/identify_config.hpp"

namespace pbtune {

// Estimates with standard deviations, the fit of every log, condition number, notes.
// `setup` gives the config's and the plant's provenance (an inline plant: the config's SHA-256).
std::string IdentifyReport(const IdentifySetup& setup, const IdentifyResult& result);
nlohmann::json IdentifyJson(const IdentifySetup& setup, const IdentifyResult& result);
// A plant file (the schema LoadPlantFile reads) after `header` (comment lines), units in comments.
std::string PlantFile(const Plant& plant, const std::string& header);
// The identified plant's file: provenance, estimates and fits as comments, then PlantFile with
// the standard deviations. `output_path` makes the paths in the comments relative to the file.
std::string IdentifiedPlantFile(const IdentifySetup& setup, const IdentifyResult& result,
                                const std::string& output_path);

}  // namespace pbtune
