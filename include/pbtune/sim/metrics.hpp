// Metrics of a recorded trajectory: pure functions, they do not simulate.
//
// Per coordinate with a target y* (every coordinate of q*): steady-state error e_ss = mean
// |y - y*| over the final window (rad); for a step of size s = |y* - y(t_0)| > 0 from the motion
// start t_0: overshoot 100 max(0, max_t (y - y*) sgn(y* - y(t_0))) / s (%), settling time (2 %
// band by default) counted from t_0 (s), and the peak error after t_0; IAE = int_{t_0} |y - y*| dt
// (rad s): a clamp's hold, which no controller can shorten, is not counted. Per input: fraction of
// recorded samples at the actuator limit, peak |u| (N m) and peak |u| / U_max, and the input's
// variation over the final window (sum |du| per second: zero at a clean rest, large when the input
// chatters). For the passive laws: H_d at start and end and its largest increase max_k (H_d(t_k) -
// min_{j<=k} H_d(t_j)) (J), plus the actuator work int |u . qdot_a| dt (J).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pbtune/sim/simulator.hpp"

namespace pbtune {

struct MetricOptions {
  double final_window{1.0};    // s, window at the end for the steady-state error
  double settling_band{0.02};  // fraction of the step size
  // Throws InvalidParameter (keys final_window, settling_band).
  void Validate() const;
  // The window must fit in the scenario: throws InvalidParameter (key duration, the scenario's)
  // when scenario.duration < final_window.
  void ValidateFor(const Scenario& scenario) const;
};

// What to measure: a tuner skips what its cost never reads.
struct MetricSelection {
  std::vector<int> coordinates;  // indices (empty = all); the others keep only name and target
  bool actuator_work{true};
};

struct CoordinateMetrics {
  std::string name;
  double target{0.0};                   // rad (m)
  double step_size{0.0};                // rad (m)
  double steady_state_error{0.0};       // rad (m)
  double iae{0.0};                      // rad s (m s), from the motion start
  double peak_error{0.0};               // rad (m), after the motion start
  std::optional<double> overshoot;      // %, only for a step of nonzero size
  std::optional<double> settling_time;  // s after the motion start; empty if never settled
  bool settled{false};
};

struct InputMetrics {
  std::string name;
  double saturation_fraction{0.0};   // 1
  double peak{0.0};                  // N m (N)
  std::optional<double> peak_ratio;  // 1, peak / limit (when limited)
  double final_variation{
      0.0};  // N m/s (N/s): sum |u_k - u_{k-1}| over the final window / its length
};

struct Metrics {
  std::vector<CoordinateMetrics> coordinates;
  std::vector<InputMetrics> inputs;
  bool has_energy{false};
  double energy_initial{0.0};       // J
  double energy_final{0.0};         // J
  double energy_max_increase{0.0};  // J
  double actuator_work{0.0};        // J
};

Metrics ComputeMetrics(const Plant& plant, const Scenario& scenario, const SimResult& result,
                       const MetricOptions& options, const MetricSelection& selection = {});

}  // namespace pbtune
