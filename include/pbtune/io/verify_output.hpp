// What `pbtune verify` writes: the table of checks, the JSON report and JUnit XML. Schemas in
// docs/formats.md.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "pbtune/io/config.hpp"
#include "pbtune/verify/verify.hpp"

namespace pbtune {

// One line per check: status, id, joint, quantity = value relation bound unit, margin; a failing
// check listed in `expected` carries "(expected: reason)".
std::string VerifyTable(const VerifyReport& report, const ExpectedFailures& expected);
nlohmann::json VerifyJson(const VerifyReport& report, const std::string& file,
                          const ExpectedFailures& expected);

// JUnit XML: one <testcase> per check and joint (classname pbtune.verify.<id>), <failure> for
// FAIL, <skipped> for SKIP.
std::string VerifyJunit(const VerifyReport& report, const std::string& file);

}  // namespace pbtune
