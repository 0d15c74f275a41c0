#include "pbtune/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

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
// final window: the pieces [t_{k-1}, t_k] of the samples k >= kw, kw = WindowStart). The samples
// are passed in ranges that each need the same work (before or after the motion start, in the
// window or not), so no test of k is left in the loops; every sum adds the same terms in the same
// order as one loop over k would.
void StepMetrics(const Trajectory& tr, int i, std::size_t k0, std::size_t kw,
                 const MetricOptions& options, CoordinateMetrics& c) {
  const std::size_t ns = tr.size();
  const double y0 = tr.Q(k0, i);
  c.step_size = std::abs(c.target - y0);
  const double sgn = c.target >= y0 ? 1.0 : -1.0;
  double window_sum = 0.0, window_time = 0.0, peak_over = 0.0;
  std::size_t last_outside = k0;
  bool ever_outside = false;
  const double band = options.settling_band * c.step_size;
  const double* q = tr.q.data() + i;
  const double* t = tr.t.data();
  const std::size_t n = static_cast<std::size_t>(tr.n);
  double iae = c.iae, peak_error = c.peak_error;  // locals: no store per sample
  const auto peaks = [&](std::size_t k, double err, double abs_err) {
    peak_error = std::max(peak_error, abs_err);
    peak_over = std::max(peak_over, err * sgn);
    if (abs_err > band) last_outside = k, ever_outside = true;
  };
  double prev_abs_err = std::abs(q[0] - c.target);  // |error| of sample k - 1
  if (k0 == 0) peaks(0, q[0] - c.target, prev_abs_err);
  // Samples [from, to): the trapezoid of |error| into the IAE and the window's sums, the peaks.
  const auto pass = [&](std::size_t from, std::size_t to, auto with_iae, auto with_window,
                        auto with_peaks) {
    for (std::size_t k = from; k < to; ++k) {
      const double err = q[k * n] - c.target;
      const double abs_err = std::abs(err);
      const double dt = t[k] - t[k - 1];
      const double mid = 0.5 * (abs_err + prev_abs_err);
      if constexpr (decltype(with_iae)::value) iae += mid * dt;
      if constexpr (decltype(with_window)::value) window_sum += mid * dt, window_time += dt;
      prev_abs_err = abs_err;
      if constexpr (decltype(with_peaks)::value) peaks(k, err, abs_err);
    }
  };
  const std::true_type yes;
  const std::false_type no;
  // Before the motion start: the window's sums only (the window may reach back before t_0).
  pass(1, std::min(k0, kw), no, no, no);
  pass(kw, k0, no, yes, no);
  if (k0 > 0) {  // the motion start: its piece is not in the IAE
    if (k0 >= kw) {
      pass(k0, k0 + 1, no, yes, yes);
    } else {
      pass(k0, k0 + 1, no, no, yes);
    }
  }
  const std::size_t split = std::max(k0 + 1, std::min(kw, ns));
  pass(k0 + 1, split, yes, no, yes);
  pass(split, ns, yes, yes, yes);
  c.iae = iae, c.peak_error = peak_error;
  c.steady_state_error =
      window_time > 0.0 ? window_sum / window_time : std::abs(tr.Q(ns - 1, i) - c.target);
  if (c.step_size > 1e-9) {
    c.overshoot = 100.0 * peak_over / c.step_size;
    c.settled = !ever_outside || last_outside + 1 < ns;
    if (c.settled) { c.settling_time = ever_outside ? tr.t[last_outside + 1] - tr.t[k0] : 0.0; }
  }
}

// The first sample whose piece [t_{k-1}, t_k] is in the final window (t_{k-1} >= t_window, to
// 1e-12 s; the sample times increase), at least 1; ns when none is.
std::size_t WindowStart(const Trajectory& tr, double t_window) {
  const double start = t_window - 1e-12;
  const auto first = std::partition_point(tr.t.begin(), tr.t.end() - 1,
                                          [start](double t) { return !(t >= start); });
  return static_cast<std::size_t>(first - tr.t.begin()) + 1;
}

// Input j: peak, fraction of samples at the limit, mean |du/dt| over the final window.
InputMetrics InputMetricsOf(const Plant& plant, const Trajectory& tr, int j, std::size_t kw) {
  const std::size_t ns = tr.size();
  InputMetrics in;
  in.name = plant.coordinates[plant.l() + j];
  const double limit = plant.actuator.limit[j];
  const double* u = tr.u.data() + j;
  const std::size_t m = static_cast<std::size_t>(tr.m);
  std::size_t at_limit = 0;
  double peak = in.peak;  // a local: no store per sample
  for (std::size_t k = 0; k < ns; ++k) peak = std::max(peak, std::abs(u[k * m]));
  if (std::isfinite(limit)) {
    const double at = limit * (1.0 - 1e-9);
    for (std::size_t k = 0; k < ns; ++k) at_limit += std::abs(u[k * m]) >= at;
  }
  in.peak = peak;
  in.saturation_fraction = static_cast<double>(at_limit) / static_cast<double>(ns);
  double variation = 0.0, window = 0.0;
  for (std::size_t k = kw; k < ns; ++k) {  // the final window's samples (WindowStart)
    variation += std::abs(u[k * m] - u[(k - 1) * m]);
    window += tr.t[k] - tr.t[k - 1];
  }
  in.final_variation = window > 0.0 ? variation / window : 0.0;
  if (std::isfinite(limit)) in.peak_ratio = in.peak / limit;
  return in;
}

// Work of the actuators on the motors, trapezoidal in |u . qdot_a| (each sample's power formed
// once, in the same order for both pieces it ends).
double ActuatorWork(const Plant& plant, const Trajectory& tr) {
  const int l = plant.l();
  const auto power = [&](std::size_t k) {
    double p = 0.0;
    for (int j = 0; j < tr.m; ++j) p += tr.U(k, j) * tr.V(k, l + j);
    return p;
  };
  double work = 0.0, p0 = power(0);
  for (std::size_t k = 1; k < tr.size(); ++k) {
    const double p1 = power(k);
    work += 0.5 * (std::abs(p0) + std::abs(p1)) * (tr.t[k] - tr.t[k - 1]);
    p0 = p1;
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
  const std::size_t kw = WindowStart(tr, t_window);

  for (int i = 0; i < tr.n; ++i) {
    CoordinateMetrics c;
    c.name = plant.coordinates[i];
    c.target = result.q_star[i];
    const bool selected = selection.coordinates.empty() ||
                          std::find(selection.coordinates.begin(), selection.coordinates.end(),
                                    i) != selection.coordinates.end();
    if (selected) StepMetrics(tr, i, k0, kw, options, c);
    out.coordinates.push_back(c);
  }
  for (int j = 0; j < tr.m; ++j) out.inputs.push_back(InputMetricsOf(plant, tr, j, kw));
  if (selection.actuator_work) out.actuator_work = ActuatorWork(plant, tr);
  EnergyMetrics(tr, out);
  return out;
}

}  // namespace pbtune
