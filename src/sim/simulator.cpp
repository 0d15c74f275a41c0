#include "pbtune/sim/simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "control/continuous_law.hpp"
#include "pbtune/control/compensation.hpp"
#include "pbtune/control/rk4.hpp"
#include "pbtune/error.hpp"
#include "pbtune/model/chain_kernel.hpp"

namespace pbtune {

const char* ToString(ScenarioType type) { return NameIn(kScenarioTypeNames, type); }
const char* ToString(SimMode mode) { return NameIn(kSimModeNames, mode); }
bool ParseScenarioType(const std::string& name, ScenarioType& type) {
  return ValueIn(kScenarioTypeNames, name, type);
}
bool ParseSimMode(const std::string& name, SimMode& mode) {
  return ValueIn(kSimModeNames, name, mode);
}

void Scenario::Validate(const Plant& plant) const {
  const int n = plant.n(), m = plant.m();
  if (target.size() != m) {
    throw InvalidParameter("target", -1,
                           "target has " + std::to_string(target.size()) +
                               " entries; the plant has " + std::to_string(m) +
                               " actuated coordinates");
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
      if (!std::isfinite((*vec)[i]))
        throw InvalidParameter(key, i, std::string(key) + " must be finite");
    }
  }
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw InvalidParameter("duration", -1, "duration must be positive (s)");
  }
  if (type == ScenarioType::kClamp && !(release_time > 0.0 && release_time < duration)) {
    throw InvalidParameter(
        "release_time", -1,
        "release_time must lie inside (0, duration) s, got " + std::to_string(release_time));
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
                               "below the duration; got " +
                                   std::to_string(time) + " s");
      }
      if (qa.size() != m) {
        throw InvalidParameter("set_points", idx,
                               "set point has " + std::to_string(qa.size()) +
                                   " target entries; the plant has " + std::to_string(m) +
                                   " actuated coordinates");
      }
      if (!qa.allFinite())
        throw InvalidParameter("set_points", idx, "set point target must be finite");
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

// For the small helpers of the RK4 stage that GCC otherwise keeps out of line (callgrind).
#if defined(__GNUC__)
#define PBTUNE_INLINE_STAGE __attribute__((always_inline)) inline
#else
#define PBTUNE_INLINE_STAGE inline
#endif

// Runs f with every call inside it inlined, recursively (GCC's flatten).
template <class F>
#if defined(__GNUC__)
__attribute__((flatten))
#endif
void Flattened(const F& f) {
  f();
}

// Why the loop is a template: with the number of coordinates N and the mode known at compile
// time every per-coordinate loop unrolls and the mode tests leave the step; for the 2DSFJ the
// fused kernel (bit for bit the generic dynamics and mass solve) replaces them, and cos/sin of
// the link angle is computed once per distinct state (the stick test and the recorded H_d reuse
// the one of the step's first stage). In sampled mode the law runs as a SampledController (bit
// for bit Controller::Output and Advance). So a run gives the numbers of the generic code bit
// for bit. (Inlined polynomial sin/cos/exp were tried and measured slower than glibc's here:
// docs/performance.md.)
template <int N>
struct Sizes {
  static constexpr int kM = N == 4 ? 2 : 1;      // actuated coordinates of the family
  static constexpr int kL = N - kM;              // unactuated
  static constexpr int kState = 2 * N + 2 * kM;  // q, qdot, x_c (x_c of a PID is 2 m)
};

// The sizes the loop's code reads as N, kM and kL: compile-time constants for the 2DSFJ (4) and
// the single axis (1); for the chain (kN = 0) the plant's, at run time, with the work arrays at
// their capacity (kMaxDof coordinates, kMaxDof / 2 inputs).
template <int kN>
struct LoopSizes {
  static constexpr int N = kN, kM = Sizes<kN>::kM, kL = Sizes<kN>::kL;
  explicit LoopSizes(const Plant&) {}
};
template <>
struct LoopSizes<0> {
  explicit LoopSizes(const Plant& plant) : N(plant.n()), kM(plant.m()), kL(plant.l()) {}
  const int N, kM, kL;
};

template <int N>
struct StepMode {
  std::array<bool, N> stuck{};
  std::array<int, N> dir{};  // +1 / -1 sliding with friction, 0 frictionless or stuck
  bool any_stuck{false};     // some stuck[i]
};

// The closed loop of one scenario: the immutable descriptions plus the run's workspace.
// kSampled: the controller is sampled (its state is advanced per sample, not integrated).
template <int kN, bool kSampled>
class ClosedLoop : LoopSizes<kN> {
  using LoopSizes<kN>::N;
  using LoopSizes<kN>::kM;
  using LoopSizes<kN>::kL;
  // The work arrays' sizes (the chain's at capacity).
  static constexpr int kCap = kN > 0 ? kN : kMaxDof;
  static constexpr int kCapM = kN > 0 ? Sizes<kN>::kM : kMaxDof / 2;
  static constexpr int kS = 2 * kCap + 2 * kCapM;  // q, qdot, x_c (x_c of a PID is 2 m)
  using State = std::array<double, kS>;
  static constexpr int kLawM = kN > 0 ? Sizes<kN>::kM : 0;  // ContinuousLaw's joints (0: run time)
  using Mode = StepMode<kCap>;

 public:
  ClosedLoop(const Plant& plant, const Controller& ctrl, const Scenario& sc, const SimOptions& opt)
      : LoopSizes<kN>(plant), plant_(plant), p_(plant.params), ctrl_(ctrl), law_(ctrl), sc_(sc),
        opt_(opt), nc_(ctrl.StateSize()), kernel_(KernelFor(plant.params)),
        chain_kernel_(ChainKernelFor(plant.params)) {
    qa_star_ = sc.type == ScenarioType::kSetPoints ? sc.set_points.front().second : sc.target;
    q_star_ = plant.Equilibrium(sc.target);
    SetCompensation();
    for (int i = 0; i < N; ++i) {
      const DryFriction<double>& f = p_.friction[i];
      sliding_[i] = SlidingForceTable<double>(f);
      has_friction_[i] = f.active();
      any_friction_ = any_friction_ || has_friction_[i];
    }
    for (int i = 0; i < kM; ++i) {
      limit_[i] = plant_.actuator.limit[i];
      resolution_[i] = opt_.quantise ? plant_.encoder.resolution[kL + i] : 0.0;
    }
  }

  void Run(SimResult& result);

 private:
  static std::optional<Quanser2DsfjKernel> KernelFor(const PlantParams<double>& p) {
    if constexpr (kN == 4) return Quanser2DsfjKernel(p);
    return std::nullopt;
  }
  // The chain's precomputed double kernel (chain_kernel.hpp), for its dynamics and energy.
  static std::optional<ChainPlantKernel> ChainKernelFor(const PlantParams<double>& p) {
    if constexpr (kN == 0) return ChainPlantKernel(p);
    return std::nullopt;
  }

  // Measured actuated error e = quantise(q_a) - q_a*.
  PBTUNE_INLINE_STAGE void MeasureError(const double* q, double* e) const {
    for (int i = 0; i < kM; ++i) {
      double y = q[kL + i];
      const double r = resolution_[i];
      if (r > 0.0) y = r * std::round(y / r);
      e[i] = y - qa_star_[i];
    }
  }

  // Continuous mode: the input u (law, u*, clamp) and xc_dot at state xc and error e, in one
  // evaluation of the law (ContinuousLaw: Controller::Output and Derivative bit for bit).
  PBTUNE_INLINE_STAGE void LawAt(const double* xc, const double* e, double* u,
                                 double* xc_dot) const {
    law_.Evaluate<kLawM>(xc, e, compensated_ ? u_star_ : nullptr, u, xc_dot);
    Compensate(u);
    Clamp(u);
  }
  void ClampedOutput(const double* xc, const double* e, double* u) const {
    double xc_dot[2 * kCapM];
    LawAt(xc, e, u, xc_dot);
  }
  // The same through the sampled law (per sample in sampled mode).
  void SampledOutput(const double* xc, const double* e, double* u) {
    sampled_->Output(xc, e, u);
    Compensate(u);
    Clamp(u);
  }
  // u* of the target in force (compensation.hpp); without compensation nothing is added, so the
  // arithmetic is the plain law's.
  void SetCompensation() {
    compensated_ = ctrl_.gravity_compensation;
    if (!compensated_) return;
    const Vec u_star = CompensationAt(ctrl_, plant_, qa_star_);
    for (int i = 0; i < kM; ++i) u_star_[i] = u_star[i];
    if (sampled_) sampled_->SetCompensation(u_star_);
  }
  void Compensate(double* u) const {
    if (!compensated_) return;
    for (int i = 0; i < kM; ++i) u[i] += u_star_[i];
  }
  void Clamp(double* u) const {
    for (int i = 0; i < kM; ++i) u[i] = std::clamp(u[i], -limit_[i], limit_[i]);
  }

  // cos and sin of the 2DSFJ's link angle q_u2, computed once per distinct value.
  void LinkTrig(double q1) const {
    if (q1 != trig_q_) trig_q_ = q1, trig_c_ = std::cos(q1), trig_s_ = std::sin(q1);
  }

  // dx = f(x) with the friction mode frozen; `stick` receives the holding force of every stuck
  // coordinate. Always inlined (GCC, Clang): called through Rk4Step's lambda, GCC otherwise keeps
  // it out of line (+6 % instructions in the simulator, callgrind).
#if defined(__GNUC__)
  __attribute__((always_inline))
#endif
  void
  Evaluate(const double* x, const Mode& mode, double* dx, double* stick) const {
    const double* q = x;
    const double* v = x + N;
    const double* xc = x + 2 * N;
    double e[kCapM], u[kCapM];
    if (kSampled || clamped_) {
      for (int i = 0; i < kM; ++i) e[i] = e_hold_[i], u[i] = u_hold_[i];
    } else {
      MeasureError(q, e);
    }
    if constexpr (!kSampled) {
      // While clamped the input is the held one; the controller's state evolves all the same.
      // The entries past x_c stay 0 (see Integrated()).
      if constexpr (kN > 0) std::fill(dx + 2 * N, dx + kS, 0.0);
      double u_law[kCapM];
      LawAt(xc, e, clamped_ ? u_law : u, dx + 2 * N);
    }
    if (clamped_) {
      for (int i = 0; i < 2 * N; ++i) dx[i] = 0.0;
      return;
    }
    double tau[kCap];
    if constexpr (kN == 0) std::fill(tau, tau + kCap, 0.0);  // sizes at run time: GCC cannot tell
    for (int i = 0; i < N; ++i) {
      tau[i] = tau_ext_[i];
      if (mode.dir[i] != 0) tau[i] -= sliding_[i].Force(mode.dir[i], v[i]);
    }
    for (int i = 0; i < kM; ++i) tau[kL + i] += u[i];
    if constexpr (kN == 4) {
      LinkTrig(q[1]);
      kernel_->Accelerations(trig_c_, trig_s_, q, v, tau, mode.stuck.data(), dx + N, stick);
    } else if constexpr (kN == 0) {
      chain_kernel_->Accelerations(q, v, tau, mode.stuck.data(), dx + N, stick);
    } else {
      double M[kCap * kCap], F[kCap];
      DynamicsInto(p_, q, v, tau, M, F);
      SolveMass<double>(p_, M, F, mode.stuck.data(), dx + N, stick);
    }
    if (mode.any_stuck) {
      for (int i = 0; i < N; ++i) dx[i] = mode.stuck[i] ? 0.0 : v[i];
    } else {  // the common case without the selects (-8 % time of an ideal run, measured)
      for (int i = 0; i < N; ++i) dx[i] = v[i];
    }
  }

  // Decides which coordinates at rest stick at state x and fills k1 = f(x) for that mode.
  Mode DecideMode(const State& x, double* k1) {
    Mode mode;
    bool any_rest = false;
    if (any_friction_ && !clamped_) {
      for (int i = 0; i < N; ++i) {
        if (!has_friction_[i]) continue;
        if (x[N + i] == 0.0) {
          mode.stuck[i] = true;
          any_rest = mode.any_stuck = true;
        } else {
          mode.dir[i] = x[N + i] > 0.0 ? 1 : -1;
        }
      }
    }
    double stick[kCap] = {};
    Evaluate(x.data(), mode, k1, stick);
    // Release, one at a time, the stuck coordinate whose holding force exceeds its band most.
    while (any_rest) {
      int worst = -1;
      double worst_excess = 0.0;
      for (int i = 0; i < N; ++i) {
        if (!mode.stuck[i]) continue;
        const DryFriction<double>& f = p_.friction[i];
        // Outside the band [-F_s^-, F_s^+] around the offset (|.| - F_s when symmetric).
        const double held = stick[i] - f.offset;
        const double excess = held > 0.0 ? held - f.breakaway : -held - f.BreakawayOf(-1);
        if (excess > worst_excess) worst = i, worst_excess = excess;
      }
      if (worst < 0) break;
      mode.stuck[worst] = false;
      mode.any_stuck =
          std::find(mode.stuck.begin(), mode.stuck.begin() + N, true) != mode.stuck.begin() + N;
      mode.dir[worst] = stick[worst] - p_.friction[worst].offset > 0.0 ? 1 : -1;
      ++events_;
      Evaluate(x.data(), mode, k1, stick);
    }
    return mode;
  }

  // The entries RK4 integrates: the plant's, plus the controller's in continuous mode. For a
  // plant of fixed size in continuous mode that is all kS (a loop of known length): the entries
  // past the controller's state start at 0 and have slope 0 (Evaluate), so they stay 0.
  int Integrated() const {
    if constexpr (kSampled) return 2 * N;
    if constexpr (kN > 0) return kS;
    return 2 * N + nc_;
  }

  // Runs f; for the continuous 2DSFJ with every call inside inlined (GCC keeps the fused kernel
  // out of line otherwise: -1.9 M instructions per exp1_red_ideal run, callgrind).
  template <class F>
  void Inlined(const F& f) const {
    if constexpr (kN == 4 && !kSampled) {
      Flattened(f);
    } else {
      f();
    }
  }

  void Rk4(const State& x, const double* k1, const Mode& mode, double h, State& out) const {
    Inlined([&] { Rk4Stages(x, k1, mode, h, out); });
  }
  void Rk4Stages(const State& x, const double* k1, const Mode& mode, double h, State& out) const {
    const int ns = Integrated();
    double stick[kCap];
    const auto derivative = [&](const double* y, double* ydot) { Evaluate(y, mode, ydot, stick); };
    Rk4Step<kS>(ns, x.data(), k1, h, derivative, out.data());
    for (int i = ns; i < kS; ++i) out[i] = x[i];
  }

  // Advances x by h, cutting the step where a sliding coordinate comes to rest.
  void Step(State& x, double h) {
    double remaining = h;
    for (int cuts = 0; remaining > 0.0; ++cuts) {
      State k1, next;
      const Mode mode = DecideMode(x, k1.data());
      if (energy_due_ != nullptr) *energy_due_ = EnergyAt(x), energy_due_ = nullptr;
      Rk4(x, k1.data(), mode, remaining, next);
      ++steps_;
      // Earliest velocity reversal among the sliding coordinates with friction.
      double theta = 1.0;
      int first = -1;
      for (int i = 0; i < N; ++i) {
        if (mode.dir[i] == 0) continue;
        const double v0 = x[N + i] * mode.dir[i], v1 = next[N + i] * mode.dir[i];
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
      for (int i = 0; i < N; ++i) {
        if (mode.dir[i] != 0 && next[N + i] * mode.dir[i] <= 1e-9 * (1.0 + std::abs(x[N + i]))) {
          next[N + i] = 0.0;  // at rest: the next DecideMode applies the stick test
        }
      }
      next[N + first] = 0.0;
      x = next;
      remaining -= hc;
    }
  }

  void SetSample(double t, const State& x) {
    clamped_ = sc_.type == ScenarioType::kClamp && t < sc_.release_time - 1e-12;
    for (int i = 0; i < N; ++i) tau_ext_[i] = 0.0;
    if (sc_.type == ScenarioType::kForceStep && t >= sc_.force_time - 1e-12) {
      tau_ext_[sc_.force_coordinate] = sc_.force;
    }
    if (sc_.type == ScenarioType::kSetPoints) {
      while (next_set_point_ < sc_.set_points.size() &&
             t >= sc_.set_points[next_set_point_].first - 1e-12) {
        qa_star_ = sc_.set_points[next_set_point_++].second;
        SetCompensation();
      }
    }
    if (kSampled) {
      MeasureError(x.data(), e_hold_);
      SampledOutput(x.data() + 2 * N, e_hold_, u_hold_);
    } else if (clamped_) {
      MeasureError(x.data(), e_hold_);
      ClampedOutput(x.data() + 2 * N, e_hold_, u_hold_);
    }
  }

  double PlantEnergy(const double* q, const double* v) const {
    if constexpr (kN == 4) {
      LinkTrig(q[1]);
      return kernel_->Energy(trig_c_, q, v);
    }
    if constexpr (kN == 0) return chain_kernel_->Energy(q, v);
    return EnergyOf(p_, q, v);
  }

  // H_d = H + Hbar' at state x, J.
  double EnergyAt(const State& x) const {
    const double* q = x.data();
    double e[kCapM];
    for (int i = 0; i < kM; ++i) e[i] = q[kL + i] - qa_star_[i];
    // Hbar' = Hbar - u*^T e with compensation
    double shaped = law_.Storage<kLawM>(x.data() + 2 * N, e);
    if (compensated_) {
      for (int i = 0; i < kM; ++i) shaped -= u_star_[i] * e[i];
    }
    return PlantEnergy(q, x.data() + N) + shaped;
  }

  // Writes sample k (the trajectory is sized in advance). With `more` (a step follows), H_d is
  // left to that step, which computes it after its first stage: there the link angle's cos and
  // sin at x are computed already (computing them here costs 0.08 ms per exp1_red_ideal run of
  // 1.7 ms, measured: the call's place in the loop, not its count).
  void Record(Trajectory& tr, std::size_t k, double t, const State& x, bool more) {
    const double* q = x.data();
    const double* v = x.data() + N;
    const double* xc = x.data() + 2 * N;
    tr.t[k] = t;
    double* row_q = tr.q.data() + k * N;
    double* row_v = tr.v.data() + k * N;
    double* row_xc = tr.xc.data() + k * nc_;
    for (int i = 0; i < N; ++i) row_q[i] = q[i], row_v[i] = v[i];
    for (int i = 0; i < nc_; ++i) row_xc[i] = xc[i];
    double* u = tr.u.data() + k * kM;
    double e[kCapM];
    if (kSampled || clamped_) {
      for (int i = 0; i < kM; ++i) u[i] = u_hold_[i];
    } else {
      MeasureError(q, e);
      ClampedOutput(xc, e, u);
    }
    if (tr.has_energy) {
      if (more) {
        energy_due_ = tr.Hd.data() + k;
      } else {
        tr.Hd[k] = EnergyAt(x);
      }
    }
  }

  static void Resize(Trajectory& tr, std::size_t samples) {
    tr.t.resize(samples);
    tr.q.resize(samples * tr.n);
    tr.v.resize(samples * tr.n);
    tr.u.resize(samples * tr.m);
    tr.xc.resize(samples * tr.nc);
    tr.Hd.resize(tr.has_energy ? samples : 0);
  }

  // -1 when finite and bounded; otherwise the index of the first offending state entry.
  int FirstBad(const State& x) const {
    // The common case in one pass without branches: every |q|, |qdot| within the runaway
    // limit and finite (false for NaN and inf), every x_c finite (x - x is 0 only for finite x).
    const double limit = std::min(opt_.runaway, std::numeric_limits<double>::max());
    bool ok = true;
    for (int i = 0; i < 2 * N; ++i) ok &= std::abs(x[i]) <= limit;
    for (int i = 2 * N; i < kS; ++i) ok &= x[i] - x[i] == 0.0;
    if (ok) return -1;
    const int ns = 2 * N + nc_;
    for (int i = 0; i < ns; ++i) {
      if (!std::isfinite(x[i]) || (i < 2 * N && std::abs(x[i]) > opt_.runaway)) return i;
    }
    return -1;
  }

  std::string Describe(const State& x, int i) const {
    std::ostringstream s;
    if (i < N) {
      s << "position of " << plant_.coordinates[i];
    } else if (i < 2 * N) {
      s << "velocity of " << plant_.coordinates[i - N];
    } else {
      s << "controller state " << (i - 2 * N + 1);
    }
    s << " is " << x[i] << " (runaway limit " << opt_.runaway << ")";
    return s.str();
  }

  const Plant& plant_;
  const PlantParams<double>& p_;
  const Controller& ctrl_;
  const ContinuousLaw law_;  // continuous mode: the law at every RK4 stage; H_d's Hbar
  const Scenario& sc_;
  const SimOptions& opt_;
  const int nc_;
  const std::optional<Quanser2DsfjKernel> kernel_;
  const std::optional<ChainPlantKernel> chain_kernel_;  // the chain (kN = 0)
  std::optional<SampledController> sampled_;  // sampled mode: the law at the sample period
  Vec qa_star_, q_star_;
  std::array<bool, kCap> has_friction_{};
  std::array<SlidingForceTable<double>, kCap> sliding_;  // SlidingForce per coordinate
  bool any_friction_{false};
  double limit_[kCapM];       // actuator limits, N m (N)
  double resolution_[kCapM];  // encoder resolution of the actuated coordinates (0 = exact)
  // The last link angle whose cos/sin were computed (NaN: none yet).
  mutable double trig_q_{std::numeric_limits<double>::quiet_NaN()};
  mutable double trig_c_{1.0}, trig_s_{0.0};
  // Per-sample inputs of the loop (held over a controller period / a step).
  bool clamped_{false};
  double e_hold_[kCapM] = {};
  double u_hold_[kCapM] = {};
  bool compensated_{false};
  double u_star_[kCapM] = {};  // N m (N), u* of the target in force
  double tau_ext_[kCap] = {};
  double* energy_due_{nullptr};  // the recorded H_d the next step writes (Record)
  long steps_{0};
  long events_{0};
  std::size_t next_set_point_{0};
};

template <int kN, bool kSampled>
void ClosedLoop<kN, kSampled>::Run(SimResult& result) {
  result.summary = SimSummary{};
  result.q_star = q_star_;
  Trajectory& tr = result.trajectory;
  tr.n = N, tr.m = kM, tr.nc = nc_;
  tr.has_energy = ctrl_.IsPassive() && opt_.record_energy;

  State x{};
  for (int i = 0; i < N; ++i) {
    x[i] = sc_.initial_q.size() ? sc_.initial_q[i] : 0.0;
    x[N + i] = sc_.initial_v.size() ? sc_.initial_v[i] : 0.0;
  }
  double e0[kCapM];
  MeasureError(x.data(), e0);
  Vec e0v(kM);
  for (int i = 0; i < kM; ++i) e0v[i] = e0[i];
  const Vec xc0 = ctrl_.InitialState(e0v);
  for (int i = 0; i < nc_; ++i) x[2 * N + i] = xc0[i];

  const double h = opt_.Step();
  const long total = std::lround(sc_.duration / h);
  // In sampled mode the controller runs every `substeps` plant steps.
  const long per_sample = kSampled ? opt_.substeps : 1;
  if (kSampled) {
    sampled_.emplace(ctrl_, h * static_cast<double>(per_sample));
    if (compensated_) sampled_->SetCompensation(u_star_);  // a PID's anti-windup tests u* + v
  }
  const long record_every = std::max(
      per_sample,
      per_sample * std::lround(opt_.record_interval / (h * static_cast<double>(per_sample))));
  // Samples at k = 0, record_every, 2 record_every, ... and at the final step.
  const std::size_t samples =
      static_cast<std::size_t>(total / record_every + 1 + (total % record_every != 0 ? 1 : 0));
  Resize(tr, samples);
  std::size_t recorded = 0;

  const bool report = static_cast<bool>(opt_.progress);
  // k % per_sample and k % record_every, counted instead of divided.
  long sample_phase = 0, record_phase = 0;
  for (long k = 0; k <= total; ++k) {
    const double t = static_cast<double>(k) * h;
    if (sample_phase == 0) SetSample(t, x);
    if (record_phase == 0 || k == total) Record(tr, recorded++, t, x, k < total);
    if (report && k % SimOptions::kProgressSteps == 0) opt_.progress(t);
    if (k == total) break;
    Step(x, h);
    if (++sample_phase == per_sample) sample_phase = 0;
    if (++record_phase == record_every) record_phase = 0;
    if (kSampled && sample_phase == 0) sampled_->Advance(x.data() + 2 * N, e_hold_);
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

template <int N, bool kSampled>
void RunWith(const Plant& plant, const Controller& controller, const Scenario& scenario,
             const SimOptions& options, SimResult& result) {
  ClosedLoop<N, kSampled> loop(plant, controller, scenario, options);
  loop.Run(result);
}

template <int N>
void RunLoop(const Plant& plant, const Controller& controller, const Scenario& scenario,
             const SimOptions& options, SimResult& result) {
  if (options.mode == SimMode::kSampled) {
    RunWith<N, true>(plant, controller, scenario, options, result);
  } else {
    RunWith<N, false>(plant, controller, scenario, options, result);
  }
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
  if (plant.params.family == PlantFamily::kChain) {
    RunLoop<0>(plant, controller, scenario, options, result);  // sizes at run time
  } else if (plant.n() == 4) {
    RunLoop<4>(plant, controller, scenario, options, result);
  } else {
    RunLoop<1>(plant, controller, scenario, options, result);
  }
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

void WorkLimits::Validate() const {
  for (const auto& [key, value] :
       {std::pair{"max_samples", max_samples}, {"max_steps", max_steps}}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream s;
      s << key << " is " << value << "; it must be positive and finite";
      throw InvalidParameter(key, -1, s.str());
    }
  }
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
