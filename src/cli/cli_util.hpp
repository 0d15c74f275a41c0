// Option checks and option groups shared by the subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "pbtune/sim/simulator.hpp"

namespace pbtune::cli {

// A path option given as "" is an error, not "option absent".
inline CLI::Validator NonEmptyPath() {
  return CLI::Validator(
      [](std::string& s) {
        return s.empty() ? std::string("empty path; expected the path of a file") : std::string();
      },
      "PATH", "NonEmptyPath");
}

// Rejects nan and inf (CLI11's number checks let nan through: every comparison with it is false).
inline CLI::Validator FiniteNumber() {
  return CLI::Validator(
      [](std::string& s) {
        double x = 0.0;
        try {
          std::size_t used = 0;
          x = std::stod(s, &used);
          if (used != s.size()) return std::string("expected a number, got '" + s + "'");
        } catch (const std::exception&) {
          return std::string("expected a number, got '" + s + "'");
        }
        return std::isfinite(x) ? std::string()
                                : std::string("expected a finite number, got '" + s + "'");
      },
      "FINITE", "FiniteNumber");
}

// --max-samples / --max-steps: the bounds on one simulation's work (simulator.hpp WorkLimits).
inline void AddWorkLimitOptions(CLI::App* cmd, WorkLimits& limits) {
  cmd->add_option(
         "--max-samples", limits.max_samples,
         "most recorded samples per simulation (default 1e6); more is an error before the run")
      ->check(FiniteNumber() & CLI::PositiveNumber);
  cmd->add_option("--max-steps", limits.max_steps,
                  "most RK4 steps per simulation (default 1e8); more is an error before the run")
      ->check(FiniteNumber() & CLI::PositiveNumber);
}

}  // namespace pbtune::cli
