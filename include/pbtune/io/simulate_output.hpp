// What `pbtune simulate` writes: the trajectory CSV, the metrics and controller as JSON, and the
// terminal tables. Schemas in docs/formats.md.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "pbtune/control/controller.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {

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

}  // namespace pbtune
