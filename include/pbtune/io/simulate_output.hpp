// Files pbtune writes. Every file is written atomically: to a temporary file in the target's
// folder, then renamed, so an interrupted run leaves nothing half-written.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "pbtune/io/config.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"
#include "pbtune/tune/tuner.hpp"
#include "pbtune/verify/verify.hpp"

namespace pbtune {

// Writes `content` to `path` atomically (creates parent folders) through TemporaryPath(path)
// (files.hpp), removed when the write fails. Throws InputError. It does not compare `path`
// with the files read: a command does that for all its outputs first (CheckOutputPaths).
void WriteFileAtomic(const std::string& path, const std::string& content);

// Trajectory CSV: header `t[s]`, `q_<name>[unit]` (n), `v_<name>[unit]` (n), `u_<name>[unit]` (m),
// `xc<i>[unit]` (controller state), `H_d[J]` for the passive laws, `y_<name>[unit]` (n, the
// encoder reading: q quantised to the plant's resolution); %.9g numbers.
std::string TrajectoryCsv(const Plant& plant, const Controller& controller, const Trajectory& traj);
// "" when every recorded number is finite; else which one is not ("H_d at t = 0 s is inf"):
// a result with inf or NaN is a numerical failure, never written.
std::string FirstNonFinite(const Plant& plant, const Trajectory& traj);

// Metrics of one scenario as JSON; keys carry their unit as a suffix (`_rad`, `_s`, `_percent`).
nlohmann::json MetricsJson(const Plant& plant, const Metrics& metrics);
// Controller gains in both forms, with units.
nlohmann::json ControllerJson(const Controller& controller);

// Fixed-width metrics table for the terminal.
std::string MetricsTable(const Plant& plant, const Scenario& scenario, const Metrics& metrics);
std::string ControllerSummary(const Plant& plant, const Controller& controller);

// ---- verify (src/verify_output.cpp) ----
// One line per check: status, id, joint, quantity = value relation bound unit, margin; a failing
// check listed in `expected` carries "(expected: reason)".
std::string VerifyTable(const VerifyReport& report, const ExpectedFailures& expected);
nlohmann::json VerifyJson(const VerifyReport& report, const std::string& file,
                          const ExpectedFailures& expected);
// ---- tune and evaluate (src/tune_output.cpp) ----
// The cost breakdown per scenario and variant, one row each, metric values in their units.
std::string CostTable(const Evaluation& evaluation);
nlohmann::json CostJson(const Evaluation& evaluation, const TuneSpec& spec);
// SHA-256 of a file's bytes, lowercase hex. Throws InputError when unreadable.
std::string Sha256OfFile(const std::string& path);
// The tuned gain file (YAML, the schema LoadGainFile reads): design values, derived gains,
// margins, cost breakdown and provenance, units in comments. `output_path` makes the plant
// path relative to the file. The date is SOURCE_DATE_EPOCH's when set (reproducible files),
// else today's (UTC).
std::string TunedGainFile(const TuneSpec& spec, const TuneResult& result,
                          const std::string& output_path);

// ---- identify (src/identify_output.cpp) ----
// Estimates with standard deviations, the fit of every log, condition number, notes.
std::string IdentifyReport(const IdentifyConfig& config, const IdentifyResult& result);
nlohmann::json IdentifyJson(const IdentifyConfig& config, const IdentifyResult& result);
// A plant file (the schema LoadPlantFile reads) after `header` (comment lines), units in comments.
std::string PlantFile(const Plant& plant, const std::string& header);
// The identified plant's file: provenance, estimates and fits as comments, then PlantFile with
// the standard deviations. `output_path` makes the paths in the comments relative to the file.
std::string IdentifiedPlantFile(const IdentifyConfig& config, const IdentifyResult& result,
                                const std::string& output_path);

// JUnit XML: one <testcase> per check and joint (classname pbtune.verify.<id>), <failure> for
// FAIL, <skipped> for SKIP.
std::string VerifyJunit(const VerifyReport& report, const std::string& file);

}  // namespace pbtune
