// Option checks and option groups shared by the subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "pbtune/error.hpp"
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

// The rule of one member of an options struct as a check of the flag that sets it: the value
// goes into a default `Options` and `Options::Validate()` decides, so that a flag and a file
// obey the struct's one rule, with its message. (Text that is no number of type T is left to
// CLI11's conversion, which names the flag.)
template <typename Options, typename T>
CLI::Validator RuleOf(T Options::*member) {
  return CLI::Validator(
      [member](std::string& text) {
        T value{};
        if (!CLI::detail::lexical_cast(text, value)) return std::string();
        Options options;
        options.*member = value;
        try {
          options.Validate();
        } catch (const InvalidParameter& e) { return std::string(e.what()); }
        return std::string();
      },
      "", "RuleOf");
}

// --max-samples / --max-steps: the bounds on one simulation's work (simulator.hpp WorkLimits).
inline void AddWorkLimitOptions(CLI::App* cmd, WorkLimits& limits) {
  cmd->add_option(
         "--max-samples", limits.max_samples,
         "most recorded samples per simulation (default 1e6); more is an error before the run")
      ->check(FiniteNumber() & RuleOf(&WorkLimits::max_samples));
  cmd->add_option("--max-steps", limits.max_steps,
                  "most RK4 steps per simulation (default 1e8); more is an error before the run")
      ->check(FiniteNumber() & RuleOf(&WorkLimits::max_steps));
}

}  // namespace pbtune::cli
