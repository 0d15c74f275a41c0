// The analysis (analyze/analyze.hpp) as a table for the terminal and as JSON. Every column and
// every JSON quantity states its unit; the plant's units (rad, N m or m, N) are used throughout.
// JSON has no infinity: a margin that does not exist (no crossover) is null, with its reason.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "pbtune/analyze/analyze.hpp"

namespace pbtune {

// Header, compensator table, modes (continuous and sampled; one line per conjugate pair) and
// margins of the broken loops.
std::string AnalysisTable(const Plant& plant, const Controller& controller, const Analysis& a);

// {"units": {...}, "q_star", "compensator": [...], "modes": {"continuous", "sampled"},
// "loops": [...]}; the Bode and loop grids are included in full.
nlohmann::json AnalysisJson(const Plant& plant, const Controller& controller, const Analysis& a);

}  // namespace pbtune
