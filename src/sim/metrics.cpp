#include "pbtune/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "pbtune/error.hpp"

namespace pbtune {

void MetricOptions::Validate() const {
  if (!(final_window > 0.0) || !std::isfinite(final_window)) {
    throw InvalidParameter("final_window", -1, "final_window must be positive (s)");
  }
  if (!(settling_band > 0.0 && settling_band < 1.0)) {
    throw InvalidParameter("settling_band", -1, "settling_band must lie in (0, 1)");
  }
}

void MetricOptions::ValidateFor(const Scenario& scenario) const {
  if (final_window > scenario.duration) {
    throw InvalidParameter("duration", -1, "duration is shorter than metrics.final_window");
  }
}

namespace {

// One coordinate's step metrics from the motion start k0: IAE, peak error, overshoot, settling
// time (within the band around the target) and the steady-state error (mean |error| over the
// final window, from t_window).
void StepMetrics(const Trajectory& tr, int i, std::size_t k0, double t_window,
                 const MetricOptions& options, CoordinateMetrics& c) {
  const std::size_t ns = tr.size();
  const double y0 = tr.Q(k0, i);
  c.step_size = std::abs(c.target - y0);
  const double sgn = c.target >= y0 ? 1.0 : -1.0;
  double window_sum = 0.0, window_time = 0.0, peak_over = 0.0;
  std::size_t last_outside = k0;
  bool ever_outside = false;
  const double band = options.settling_band * c.step_size;
  const double window_start = t_window - 1e-12;
  const double* q = tr.q.data() + i;
  const double* t = tr.t.data();
  const std::size_t n = static_cast<std::size_t>(tr.n);
  double prev_abs_err = 0.0;                      // |error| of sample k - 1
  double iae = c.iae, peak_error = c.peak_error;  // locals: no store per sample
  for (std::size_t k = 0; k < ns; ++k) {
    const double err = q[k * n] - c.target;
    const double abs_err = std::abs(err);
    if (k > 0) {
      const double dt = t[k] - t[k - 1];
      const double mid = 0.5 * (abs_err + prev_abs_err);
      if (k > k0) iae += mid * dt;
      if (t[k - 1] >= window_start) window_sum += mid * dt, window_time += dt;
    }
    prev_abs_err = abs_err;
    if (k < k0) continue;
    peak_error = std::max(peak_error, abs_err);
    peak_over = std::max(peak_over, err * sgn);
    if (abs_err > band) last_outside = k, ever_outside = true;
  }
  c.iae = iae, c.peak_error = peak_error;
  c.steady_state_error =
      window_time > 0.0 ? window_sum / window_time : std::abs(tr.Q(ns - 1, i) - c.target);
  if (c.step_size > 1e-9) {
    c.overshoot = 100.0 * peak_over / c.step_size;
    c.settled = !ever_outside || last_outside + 1 < ns;
    if (c.settled) { c.settling_time = ever_outside ? tr.t[last_outside + 1] - tr.t[k0] : 0.0; }
  }
}

// Input j: peak, fraction of samples at the limit, mean |du/dt| over the final window.
InputMetrics InputMetricsOf(const Plant& plant, const Trajectory& tr, int j, double t_window) {
  const std::size_t ns = tr.size();
  InputMetrics in;
  in.name = plant.coordinates[plant.l() + j];
  const double limit = plant.actuator.limit[j];
  std::size_t at_limit = 0;
  for (std::size_t k = 0; k < ns; ++k) {
    const double a = std::abs(tr.U(k, j));
    in.peak = std::max(in.peak, a);
    if (std::isfinite(limit) && a >= limit * (1.0 - 1e-9)) ++at_limit;
  }
  in.saturation_fraction = static_cast<double>(at_limit) / static_cast<double>(ns);
  double variation = 0.0, window = 0.0;
  for (std::size_t k = 1; k < ns; ++k) {
    if (tr.t[k - 1] < t_window - 1e-12) continue;
    variation += std::abs(tr.U(k, j) - tr.U(k - 1, j));
    window += tr.t[k] - tr.t[k - 1];
  }
  in.final_variation = window > 0.0 ? variation / window : 0.0;
  if (std::isfinite(limit)) in.peak_ratio = in.peak / limit;
  return in;
}

// Work of the actuators on the motors, trapezoidal in |u . qdot_a|.
double ActuatorWork(const Plant& plant, const Trajectory& tr) {
  double work = 0.0;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    double p0 = 0.0, p1 = 0.0;
    for (int j = 0; j < tr.m; ++j) {
      p0 += tr.U(k - 1, j) * tr.V(k - 1, plant.l() + j);
      p1 += tr.U(k, j) * tr.V(k, plant.l() + j);
    }
    work += 0.5 * (std::abs(p0) + std::abs(p1)) * (tr.t[k] - tr.t[k - 1]);
  }
  return work;
}

// The closed loop's storage H_d: first, last and largest rise above its running minimum.
void EnergyMetrics(const Trajectory& tr, Metrics& out) {
  out.has_energy = tr.has_energy && tr.Hd.size() == tr.size();
  if (!out.has_energy) return;
  out.energy_initial = tr.Hd.front();
  out.energy_final = tr.Hd.back();
  double running_min = tr.Hd.front();
  for (double h : tr.Hd) {
    running_min = std::min(running_min, h);
    out.energy_max_increase = std::max(out.energy_max_increase, h - running_min);
  }
}

}  // namespace

Metrics ComputeMetrics(const Plant& plant, const Scenario& scenario, const SimResult& result,
                       const MetricOptions& options, const MetricSelection& selection) {
  const Trajectory& tr = result.trajectory;
  const std::size_t ns = tr.size();
  Metrics out;
  if (ns < 2) throw NumericalError("trajectory has fewer than two samples");
  const double t_end = tr.t.back();
  const double t_window = t_end - options.final_window;
  const double t0 = scenario.MotionStart();
  std::size_t k0 = 0;
  while (k0 + 1 < ns && tr.t[k0] < t0 - 1e-12) ++k0;

  for (int i = 0; i < tr.n; ++i) {
    CoordinateMetrics c;
    c.name = plant.coordinates[i];
    c.target = result.q_star[i];
    const bool selected = selection.coordinates.empty() ||
                          std::find(selection.coordinates.begin(), selection.coordinates.end(),
                                    i) != selection.coordinates.end();
    if (selected) StepMetrics(tr, i, k0, t_window, options, c);
    out.coordinates.push_back(c);
  }
  for (int j = 0; j < tr.m; ++j) out.inputs.push_back(InputMetricsOf(plant, tr, j, t_window));
  if (selection.actuator_work) out.actuator_work = ActuatorWork(plant, tr);
  EnergyMetrics(tr, out);
  return out;
}

}  // namespace pbtune
