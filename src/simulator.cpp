#include "pbtune/simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "pbtune/error.hpp"

namespace pbtune {

const char* ToString(ScenarioType type) {
  switch (type) {
    case ScenarioType::kStep: return "step";
    case ScenarioType::kClamp: return "clamp";
    case ScenarioType::kForceStep: return "force_step";
    case ScenarioType::kSetPoints: return "set_points";
  }
  return "?";
}

void Scenario::Validate(const Plant& plant) const {
  const int n = plant.n(), m = plant.m();
  if (target.size() != m) {
    throw InvalidParameter("target", -1,
                           "target has " + std::to_string(target.size()) + " entries; the plant has " +
                               std::to_string(m) + " actuated coordinates");
  }
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(target[i])) throw InvalidParameter("target", i, "target must be finite");
  }
  for (const auto& [key, vec] : {std::pair{"initial_q", &initial_q}, {"initial_v", &initial_v}}) {
    if (vec->size() != 0 && vec->size() != n) {
      throw InvalidParameter(key, -1,
                             std::string(key) + " has " + std::to_string(vec->size()) +
                                 " entries; the plant has " + std::to_string(n) + " coordinates");
    }
    for (int i = 0; i < vec->size(); ++i) {
      if (!std::isfinite((*vec)[i])) throw InvalidParameter(key, i, std::string(key) + " must be finite");
    }
  }
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw InvalidParameter("duration", -1, "duration must be positive (s)");
  }
  if (type == ScenarioType::kClamp && !(release_time > 0.0 && release_time < duration)) {
    throw InvalidParameter("release_time", -1,
                           "release_time must lie inside (0, duration) s, got " +
                               std::to_string(release_time));
  }
  if (type == ScenarioType::kSetPoints) {
    if (set_points.empty()) throw InvalidParameter("set_points", -1, "set_points is empty");
    for (std::size_t j = 0; j < set_points.size(); ++j) {
      const auto& [time, qa] = set_points[j];
      const int idx = static_cast<int>(j);
      const double before = j == 0 ? -1.0 : set_points[j - 1].first;
      if (!(j == 0 ? time == 0.0 : time > before) || !(time < duration)) {
        throw InvalidParameter("set_points", idx,
                               "set point times must start at 0 s, increase strictly and stay "
                               "below the duration; got " + std::to_string(time) + " s");
      }
      if (qa.size() != m) {
        throw InvalidParameter("set_points", idx,
                               "set point has " + std::to_string(qa.size()) +
                                   " target entries; the plant has " + std::to_string(m) +
                                   " actuated coordinates");
      }
      if (!qa.allFinite()) throw InvalidParameter("set_points", idx, "set point target must be finite");
    }
  }
  if (type == ScenarioType::kForceStep) {
    if (force_coordinate < 0 || force_coordinate >= n) {
      throw InvalidParameter("coordinate", -1, "force coordinate out of range");
    }
    if (!std::isfinite(force)) throw InvalidParameter("force", -1, "force must be finite");
    if (!(force_time >= 0.0 && force_time < duration)) {
      throw InvalidParameter("time", -1, "force time must lie inside [0, duration) s");
    }
  }
}

void SimOptions::Validate() const {
  if (!(sample_rate > 0.0) || !std::isfinite(sample_rate)) {
    throw InvalidParameter("sample_rate", -1, "sample_rate must be positive (Hz)");
  }
  if (substeps < 1) throw InvalidParameter("substeps", -1, "substeps must be >= 1");
  if (!(step > 0.0) || !(step <= 0.1)) {
    throw InvalidParameter("step", -1, "step must be in (0, 0.1] s");
  }
  if (!(record_interval > 0.0) || !std::isfinite(record_interval)) {
    throw InvalidParameter("record_interval", -1, "record_interval must be positive (s)");
  }
  if (!(runaway > 0.0)) throw InvalidParameter("runaway", -1, "runaway must be positive");
}

double SimOptions::Step() const {
  return mode == SimMode::kSampled ? 1.0 / (sample_rate * substeps) : step;
}

namespace {

constexpr int kMaxState = 3 * kMaxDof;  // q, qdot, x_c (x_c of a PID with m = 2 is 4)
using State = std::array<double, kMaxState>;

// Friction state of each coordinate over one step: stuck, or sliding with a fixed direction.
struct StepMode {
  std::array<bool, kMaxDof> stuck{};
  std::array<int, kMaxDof> dir{};  // +1 / -1 sliding with friction, 0 frictionless or stuck
};

// The closed loop of one scenario: the immutable descriptions plus the run's workspace.
class ClosedLoop {
 public:
  ClosedLoop(const Plant& plant, const Controller& ctrl, const Scenario& sc, const SimOptions& opt)
      : plant_(plant), p_(plant.params), ctrl_(ctrl), sc_(sc), opt_(opt),
        n_(plant.n()), m_(plant.m()), l_(plant.l()), nc_(ctrl.StateSize()) {
    qa_star_ = sc.type == ScenarioType::kSetPoints ? sc.set_points.front().second : sc.target;
    q_star_ = plant.Equilibrium(sc.target);
    for (int i = 0; i < n_; ++i) {
      const DryFriction<double>& f = p_.friction[i];
      has_friction_[i] = f.active();
    }
  }

  void Run(SimResult& result);

 private:
  // Measured actuated error e = quantise(q_a) - q_a*.
  void MeasureError(const double* q, double* e) const {
    for (int i = 0; i < m_; ++i) {
      double y = q[l_ + i];
      const double r = opt_.quantise ? plant_.encoder.resolution[l_ + i] : 0.0;
      if (r > 0.0) y = r * std::round(y / r);
      e[i] = y - qa_star_[i];
    }
  }

  void ClampedOutput(const double* xc, const double* e, double* u) const {
    ctrl_.Output(xc, e, u);
    for (int i = 0; i < m_; ++i) {
      u[i] = std::clamp(u[i], -plant_.actuator.limit[i], plant_.actuator.limit[i]);
    }
  }

  // dx = f(x) with the friction mode frozen; `stick` receives the holding force of every stuck
  // coordinate.
  void Evaluate(const double* x, const StepMode& mode, double* dx, double* stick) const {
    const double* q = x;
    const double* v = x + n_;
    const double* xc = x + 2 * n_;
    double e[kMaxDof], u[kMaxDof];
    if (opt_.mode == SimMode::kSampled || clamped_) {
      for (int i = 0; i < m_; ++i) e[i] = e_hold_[i], u[i] = u_hold_[i];
    } else {
      MeasureError(q, e);
      ClampedOutput(xc, e, u);
    }
    if (opt_.mode == SimMode::kSampled) {
      for (int i = 0; i < nc_; ++i) dx[2 * n_ + i] = 0.0;  // advanced per sample instead
    } else {
      ctrl_.Derivative(xc, e, dx + 2 * n_);
    }
    if (clamped_) {
      for (int i = 0; i < 2 * n_; ++i) dx[i] = 0.0;
      return;
    }
    double tau[kMaxDof], M[kMaxDof * kMaxDof], F[kMaxDof];
    for (int i = 0; i < n_; ++i) {
      tau[i] = tau_ext_[i];
      if (mode.dir[i] != 0) {
        const DryFriction<double>& f = p_.friction[i];
        tau[i] -= f.offset + mode.dir[i] * f.SlidingLevel(v[i]);
      }
    }
    for (int i = 0; i < m_; ++i) tau[l_ + i] += u[i];
    DynamicsInto(p_, q, v, tau, M, F);
    SolveMass<double>(p_, M, F, mode.stuck.data(), dx + n_, stick);
    for (int i = 0; i < n_; ++i) dx[i] = mode.stuck[i] ? 0.0 : v[i];
  }

  // Decides which coordinates at rest stick at state x and fills k1 = f(x) for that mode.
  StepMode DecideMode(State& x, double* k1) {
    StepMode mode;
    bool any_rest = false;
    for (int i = 0; i < n_; ++i) {
      if (!has_friction_[i] || clamped_) continue;
      if (x[n_ + i] == 0.0) {
        mode.stuck[i] = true;
        any_rest = true;
      } else {
        mode.dir[i] = x[n_ + i] > 0.0 ? 1 : -1;
      }
    }
    double stick[kMaxDof] = {0, 0, 0, 0};
    Evaluate(x.data(), mode, k1, stick);
    // Release, one at a time, the stuck coordinate whose holding force exceeds its band most.
    while (any_rest) {
      int worst = -1;
      double worst_excess = 0.0;
      for (int i = 0; i < n_; ++i) {
        if (!mode.stuck[i]) continue;
        const DryFriction<double>& f = p_.friction[i];
        const double excess = std::abs(stick[i] - f.offset) - f.breakaway;
        if (excess > worst_excess) worst = i, worst_excess = excess;
      }
      if (worst < 0) break;
      mode.stuck[worst] = false;
      mode.dir[worst] = stick[worst] - p_.friction[worst].offset > 0.0 ? 1 : -1;
      ++events_;
      Evaluate(x.data(), mode, k1, stick);
    }
    return mode;
  }

  void Rk4(const State& x, const double* k1, const StepMode& mode, double h, State& out) const {
    const int ns = opt_.mode == SimMode::kSampled ? 2 * n_ : 2 * n_ + nc_;
    State k2, k3, k4, tmp;
    double stick[kMaxDof];
    for (int i = 0; i < ns; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    Evaluate(tmp.data(), mode, k2.data(), stick);
    for (int i = 0; i < ns; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    Evaluate(tmp.data(), mode, k3.data(), stick);
    for (int i = 0; i < ns; ++i) tmp[i] = x[i] + h * k3[i];
    Evaluate(tmp.data(), mode, k4.data(), stick);
    for (int i = 0; i < ns; ++i) out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    for (int i = ns; i < 2 * n_ + nc_; ++i) out[i] = x[i];
  }

  // Advances x by h, cutting the step where a sliding coordinate comes to rest.
  void Step(State& x, double h) {
    double remaining = h;
    for (int cuts = 0; remaining > 0.0; ++cuts) {
      State k1, next;
      const StepMode mode = DecideMode(x, k1.data());
      Rk4(x, k1.data(), mode, remaining, next);
      ++steps_;
      // Earliest velocity reversal among the sliding coordinates with friction.
      double theta = 1.0;
      int first = -1;
      for (int i = 0; i < n_; ++i) {
        if (mode.dir[i] == 0) continue;
        const double v0 = x[n_ + i] * mode.dir[i], v1 = next[n_ + i] * mode.dir[i];
        if (v1 > 0.0) continue;
        const double th = v0 > 0.0 ? v0 / (v0 - v1) : 0.0;
        if (th < theta || first < 0) theta = th, first = i;
      }
      if (first < 0) {
        x = next;
        return;
      }
      ++events_;
      // Cut at the crossing unless it is (numerically) at either end of the step; at most a few
      // cuts per step so that chatter cannot stall time.
      const bool cut = theta > 1e-6 && theta < 1.0 - 1e-6 && cuts < 8;
      const double hc = cut ? theta * remaining : remaining;
      if (cut) Rk4(x, k1.data(), mode, hc, next), ++steps_;
      for (int i = 0; i < n_; ++i) {
        if (mode.dir[i] != 0 && next[n_ + i] * mode.dir[i] <= 1e-9 * (1.0 + std::abs(x[n_ + i]))) {
          next[n_ + i] = 0.0;  // at rest: the next DecideMode applies the stick test
        }
      }
      next[n_ + first] = 0.0;
      x = next;
      remaining -= hc;
    }
  }

  void SetSample(double t, const State& x) {
    clamped_ = sc_.type == ScenarioType::kClamp && t < sc_.release_time - 1e-12;
    for (int i = 0; i < n_; ++i) tau_ext_[i] = 0.0;
    if (sc_.type == ScenarioType::kForceStep && t >= sc_.force_time - 1e-12) {
      tau_ext_[sc_.force_coordinate] = sc_.force;
    }
    if (sc_.type == ScenarioType::kSetPoints) {
      while (next_set_point_ < sc_.set_points.size() &&
             t >= sc_.set_points[next_set_point_].first - 1e-12) {
        qa_star_ = sc_.set_points[next_set_point_++].second;
      }
    }
    if (opt_.mode == SimMode::kSampled || clamped_) {
      MeasureError(x.data(), e_hold_);
      ClampedOutput(x.data() + 2 * n_, e_hold_, u_hold_);
    }
  }

  // Writes sample k (the trajectory is sized in advance).
  void Record(Trajectory& tr, std::size_t k, double t, const State& x) const {
    const double* q = x.data();
    const double* v = x.data() + n_;
    const double* xc = x.data() + 2 * n_;
    tr.t[k] = t;
    std::copy(q, q + n_, tr.q.begin() + static_cast<long>(k * n_));
    std::copy(v, v + n_, tr.v.begin() + static_cast<long>(k * n_));
    std::copy(xc, xc + nc_, tr.xc.begin() + static_cast<long>(k * nc_));
    double* u = tr.u.data() + k * m_;
    double e[kMaxDof];
    if (opt_.mode == SimMode::kSampled || clamped_) {
      for (int i = 0; i < m_; ++i) u[i] = u_hold_[i];
    } else {
      MeasureError(q, e);
      ClampedOutput(xc, e, u);
    }
    if (tr.has_energy) {
      for (int i = 0; i < m_; ++i) e[i] = q[l_ + i] - qa_star_[i];
      tr.Hd[k] = EnergyOf(p_, q, v) + ctrl_.Storage(xc, e);
    }
  }

  static void Resize(Trajectory& tr, std::size_t samples) {
    tr.t.resize(samples);
    tr.q.resize(samples * tr.n);
    tr.v.resize(samples * tr.n);
    tr.u.resize(samples * tr.m);
    tr.xc.resize(samples * tr.nc);
    if (tr.has_energy) tr.Hd.resize(samples);
  }

  // -1 when finite and bounded; otherwise the index of the first offending state entry.
  int FirstBad(const State& x) const {
    const int ns = 2 * n_ + nc_;
    for (int i = 0; i < ns; ++i) {
      if (!std::isfinite(x[i]) || (i < 2 * n_ && std::abs(x[i]) > opt_.runaway)) return i;
    }
    return -1;
  }

  std::string Describe(const State& x, int i) const {
    std::ostringstream s;
    if (i < n_) {
      s << "position of " << plant_.coordinates[i];
    } else if (i < 2 * n_) {
      s << "velocity of " << plant_.coordinates[i - n_];
    } else {
      s << "controller state " << (i - 2 * n_ + 1);
    }
    s << " is " << x[i] << " (runaway limit " << opt_.runaway << ")";
    return s.str();
  }

  const Plant& plant_;
  const PlantParams<double>& p_;
  const Controller& ctrl_;
  const Scenario& sc_;
  const SimOptions& opt_;
  const int n_, m_, l_, nc_;
  Vec qa_star_, q_star_;
  std::array<bool, kMaxDof> has_friction_{};
  // Per-sample inputs of the loop (held over a controller period / a step).
  bool clamped_{false};
  double e_hold_[kMaxDof] = {0, 0, 0, 0};
  double u_hold_[kMaxDof] = {0, 0, 0, 0};
  double tau_ext_[kMaxDof] = {0, 0, 0, 0};
  long steps_{0};
  long events_{0};
  std::size_t next_set_point_{0};
};

void ClosedLoop::Run(SimResult& result) {
  result.summary = SimSummary{};
  result.q_star = q_star_;
  Trajectory& tr = result.trajectory;
  tr.n = n_, tr.m = m_, tr.nc = nc_;
  tr.has_energy = ctrl_.IsPassive();

  State x{};
  for (int i = 0; i < n_; ++i) {
    x[i] = sc_.initial_q.size() ? sc_.initial_q[i] : 0.0;
    x[n_ + i] = sc_.initial_v.size() ? sc_.initial_v[i] : 0.0;
  }
  double e0[kMaxDof];
  MeasureError(x.data(), e0);
  Vec e0v(m_);
  for (int i = 0; i < m_; ++i) e0v[i] = e0[i];
  const Vec xc0 = ctrl_.InitialState(e0v);
  for (int i = 0; i < nc_; ++i) x[2 * n_ + i] = xc0[i];

  const double h = opt_.Step();
  const long total = std::lround(sc_.duration / h);
  // In sampled mode the controller runs every `substeps` plant steps.
  const long per_sample = opt_.mode == SimMode::kSampled ? opt_.substeps : 1;
  const long record_every =
      std::max(per_sample, per_sample * std::lround(opt_.record_interval / (h * static_cast<double>(per_sample))));
  // Samples at k = 0, record_every, 2 record_every, ... and at the final step.
  const std::size_t samples = static_cast<std::size_t>(total / record_every + 1 +
                                                       (total % record_every != 0 ? 1 : 0));
  Resize(tr, samples);
  std::size_t recorded = 0;

  for (long k = 0; k <= total; ++k) {
    const double t = static_cast<double>(k) * h;
    if (k % per_sample == 0) SetSample(t, x);
    if (k % record_every == 0 || k == total) Record(tr, recorded++, t, x);
    if (k == total) break;
    Step(x, h);
    if (opt_.mode == SimMode::kSampled && (k + 1) % per_sample == 0) {
      ctrl_.Advance(x.data() + 2 * n_, e_hold_, h * static_cast<double>(per_sample));
    }
    const int bad = FirstBad(x);
    if (bad >= 0) {
      std::ostringstream s;
      s << "simulation diverged at t = " << (static_cast<double>(k + 1) * h)
        << " s: " << Describe(x, bad);
      result.summary.status = SimStatus::kDiverged;
      result.summary.message = s.str();
      result.summary.t_end = static_cast<double>(k + 1) * h;
      result.summary.steps = steps_;
      Resize(tr, recorded);
      return;
    }
  }
  result.summary.t_end = static_cast<double>(total) * h;
  result.summary.steps = steps_;
  result.summary.friction_events = events_;
}

}  // namespace

SimResult Simulate(const Plant& plant, const Controller& controller, const Scenario& scenario,
                   const SimOptions& options) {
  SimResult result;
  Simulate(plant, controller, scenario, options, result);
  return result;
}

void Simulate(const Plant& plant, const Controller& controller, const Scenario& scenario,
              const SimOptions& options, SimResult& result) {
  if (controller.m() != plant.m()) {
    throw InvalidParameter("controller", -1,
                           "the controller has " + std::to_string(controller.m()) +
                               " joints; the plant has " + std::to_string(plant.m()) + " inputs");
  }
  ClosedLoop loop(plant, controller, scenario, options);
  loop.Run(result);
}

SimWork EstimateWork(const Scenario& scenario, const SimOptions& options) {
  // The counts of ClosedLoop::Run, in doubles (no overflow for any finite input).
  const double h = options.Step();
  const double total = std::round(scenario.duration / h);
  const double per_sample = options.mode == SimMode::kSampled ? options.substeps : 1.0;
  const double record_every =
      std::max(per_sample, per_sample * std::round(options.record_interval / (h * per_sample)));
  return {total, std::floor(total / record_every) + 2.0};
}

void CheckWork(const Scenario& scenario, const SimOptions& options, const WorkLimits& limits,
               const std::string& where) {
  const SimWork w = EstimateWork(scenario, options);
  auto num = [](double x) {
    std::ostringstream s;
    s << std::setprecision(4) << x;
    return s.str();
  };
  const std::string at = where + ": scenario " + scenario.name + ": ";
  if (!(w.samples <= limits.max_samples)) {
    throw InputError(at + num(w.samples) + " recorded samples (duration " + num(scenario.duration) +
                     " s / record_interval " + num(options.record_interval) +
                     " s) exceed the limit of " + num(limits.max_samples) +
                     "; shorten the duration, raise simulation.record_interval, or raise the "
                     "limit with --max-samples");
  }
  if (!(w.steps <= limits.max_steps)) {
    throw InputError(at + num(w.steps) + " RK4 steps (duration " + num(scenario.duration) +
                     " s / step " + num(options.Step()) + " s) exceed the limit of " +
                     num(limits.max_steps) +
                     "; shorten the duration, lower sample_rate or substeps (or raise step), or "
                     "raise the limit with --max-steps");
  }
}

}  // namespace pbtune
