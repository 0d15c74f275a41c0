// What `pbtune tune` and `pbtune tune --evaluate` write: the cost breakdown (table, JSON) and the
// tuned gain file. Schemas in docs/formats.md.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "pbtune/io/tune_spec_loader.hpp"
#include "pbtune/tune/tuner.hpp"

namespace pbtune {

// The cost breakdown per scenario and variant, one row each, metric values in their units.
std::string CostTable(const Evaluation& evaluation);
nlohmann::json CostJson(const Evaluation& evaluation, const TuneSpec& spec);
// The tuned gain file (YAML, the schema LoadGainFile reads): design values, derived gains,
// margins, cost breakdown and provenance (the spec's and plant's paths and SHA-256 from `file`),
// units in comments. `output_path` makes the plant path relative to the file. The date is
// SOURCE_DATE_EPOCH's when set (reproducible files), else today's (UTC).
std::string TunedGainFile(const TuneSpecFile& file, const TuneResult& result,
                          const std::string& output_path);

}  // namespace pbtune
