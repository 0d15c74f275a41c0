#include "pbtune/identify/identify.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <utility>

#include "ceres_options.hpp"
#include "format_internal.hpp"
#include "pbtune/control/rk4.hpp"
#include "pbtune/error.hpp"
#include "pbtune/identify/filter.hpp"

namespace pbtune {

const char* ToString(IdMethod method) { return NameIn(kIdMethodNames, method); }
bool ParseIdMethod(const std::string& name, IdMethod& method) {
  return ValueIn(kIdMethodNames, name, method);
}

void SolverOptions::Validate() const {
  const std::pair<const char*, double> tolerances[] = {{"function_tolerance", function_tolerance},
                                                       {"parameter_tolerance", parameter_tolerance},
                                                       {"gradient_tolerance", gradient_tolerance}};
  for (const auto& [key, value] : tolerances) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InvalidParameter(
          key, -1, std::string(key) + " must be positive and finite, got " + detail::Num(value));
    }
  }
}

double FreeParameter::Scale() const {
  if (initial != 0.0) return std::abs(initial);
  if (std::isfinite(upper - lower) && upper > lower && upper - lower < 1e299)
    return 0.5 * (upper - lower);
  return 1.0;
}

namespace {

using detail::Num;

// A free input delay as a FreeParameter (for its scale and bounds; its id is not used).
FreeParameter DelayParameter(const IdentifyConfig& cfg) {
  FreeParameter d;
  d.initial = cfg.input_delay;
  d.lower = cfg.input_delay_lower, d.upper = cfg.input_delay_upper;
  return d;
}

constexpr int kStride = 8;  // Jet width of the dynamic autodiff cost functions

// A breakaway level that is not free keeps its nominal ratio to a free Coulomb level, in each
// direction the Coulomb parameter sets (both for a symmetric one; the friction's own ratio of
// that direction).
template <typename T>
PlantParams<T> Model(const PlantParams<double>& nominal, const std::vector<FreeParameter>& free,
                     const T* theta) {
  PlantParams<T> p = WithParameters(nominal, free, theta);
  for (std::size_t j = 0; j < free.size(); ++j) {
    if (free[j].id.kind != ParamKind::kCoulomb) continue;
    const int c = free[j].id.coordinate, dir = free[j].id.direction;
    const auto breakaway_free = [&](int side) {
      for (const auto& f : free) {
        if (f.id.coordinate == c && f.id.kind == ParamKind::kBreakaway &&
            (f.id.direction == 0 || f.id.direction == side))
          return true;
      }
      return false;
    };
    if (dir >= 0 && !breakaway_free(1))
      p.friction[c].breakaway = nominal.friction[c].BreakawayAt(theta[j]);
    if (dir <= 0 && p.friction[c].asymmetric && !breakaway_free(-1)) {
      const FrictionSide<double> side = nominal.friction[c].Side(-1);
      p.friction[c].negative.breakaway =
          side.coulomb > 0.0 ? theta[j] * T(side.breakaway / side.coulomb) : theta[j];
    }
  }
  return p;
}

// Whether coordinate c's friction needs the law of both directions (friction.hpp) in the
// residuals: levels per direction (the plant's or a free parameter's), another Stribeck exponent
// than 2 or a sliding viscous term. Otherwise the symmetric law of before, to the bit.
bool Directional(const PlantParams<double>& nominal, const std::vector<FreeParameter>& free,
                 int c) {
  const DryFriction<double>& f = nominal.friction[c];
  if (f.asymmetric || f.stribeck_exponent != 2.0 || f.viscous != 0.0) return true;
  for (const FreeParameter& x : free) {
    if (x.id.coordinate == c && x.id.direction != 0) return true;
  }
  return false;
}

std::vector<bool> DirectionalCoordinates(const PlantParams<double>& nominal,
                                         const std::vector<FreeParameter>& free) {
  std::vector<bool> d(static_cast<std::size_t>(nominal.n()), false);
  for (int c = 0; c < nominal.n(); ++c)
    d[static_cast<std::size_t>(c)] = Directional(nominal, free, c);
  return d;
}

// The nominal plant as the fit sees it: a coordinate with a free level of one direction gets an
// asymmetric friction (both sides the nominal's), so that the regressors of each side exist.
Plant FittedNominal(const Plant& plant, const std::vector<FreeParameter>& free) {
  Plant out = plant;
  for (const FreeParameter& x : free) {
    DryFriction<double>& f = out.params.friction[x.id.coordinate];
    if (x.id.direction != 0 && !f.asymmetric) f.negative = f.Side(1), f.asymmetric = true;
  }
  return out;
}

// A parameter of a chain's body (the payload, a link's inertial parameter) acts on the
// equations of its joint and every joint before it: every row is fitted.
bool ActsOnEveryRow(const FreeParameter& f) {
  return f.id.kind == ParamKind::kPayloadMass || f.id.kind == ParamKind::kPayloadComX ||
         f.id.kind == ParamKind::kPayloadComY || f.id.kind == ParamKind::kPayloadComZ ||
         IsLinkInertial(f.id.kind);
}

// Which coordinates carry a free parameter (their equations are the inverse dynamic rows); every
// coordinate when a payload or link parameter is free.
std::vector<int> FreeRows(const Plant& plant, const std::vector<FreeParameter>& free) {
  std::vector<int> rows;
  for (int c = 0; c < plant.n(); ++c) {
    for (const auto& f : free) {
      if (f.id.coordinate == c || ActsOnEveryRow(f)) {
        rows.push_back(c);
        break;
      }
    }
  }
  return rows;
}

inline double ValueOf(double x) { return x; }
template <int N>
double ValueOf(const ceres::Jet<double, N>& x) {
  return x.a;
}

// The m inputs at the fractional sample x = k0 + w of a series of `size` samples (m values each):
// (1 - w) u_k0 + w u_k0+1, the first sample's for x <= 0 (u_k0+1 is the last sample at the end).
template <typename T>
void InterpolatedInput(const std::vector<double>& series, std::size_t size, int m, const T& x,
                       T* u) {
  if (!(ValueOf(x) > 0.0)) {
    for (int i = 0; i < m; ++i) u[i] = T(series[static_cast<std::size_t>(i)]);
    return;
  }
  const auto k0 = static_cast<std::size_t>(std::floor(ValueOf(x) + 1e-9));
  const T w = x - T(static_cast<double>(k0));
  const std::size_t k1 = std::min(size - 1, k0 + 1);
  for (int i = 0; i < m; ++i)
    u[i] = (T(1.0) - w) * T(series[k0 * m + i]) + w * T(series[k1 * m + i]);
}

// The force acting over [t_k, t_k+1) when the logged inputs (held between samples) act `delay`
// s late: their mean over that interval, (1 - w) u_k0 + w u_k0+1 with k - delay / dt = k0 + w
// (DelayInputs' rule; the first logged value before the log starts). Differentiable in the delay
// between whole samples.
template <typename T>
void DelayedInput(const LogData& log, std::size_t k, const T& delay, T* u) {
  InterpolatedInput(log.u, log.size(), log.m, T(static_cast<double>(k)) - delay / T(log.dt), u);
}

// ---- Inverse dynamics -------------------------------------------------------------------------

struct IdSample {
  std::size_t k;
  int row;  // coordinate
};

class IdResidual {
 public:
  // delay_index >= 0: theta[delay_index] is the input delay (s), applied to the log's filtered
  // inputs at every raw sample (PreparedLog::raw_u) here; < 0: the inputs as prepared.
  IdResidual(const PlantParams<double>& nominal, const std::vector<FreeParameter>& free,
             const PreparedLog& log, std::vector<IdSample> samples,
             const std::vector<double>& weight, int delay_index = -1)
      : nominal_(nominal), free_(free), log_(log), samples_(std::move(samples)), weight_(weight),
        stribeck_free_(static_cast<std::size_t>(log.n), false), delay_index_(delay_index) {
    for (const auto& f : free) {
      if (f.id.kind == ParamKind::kStribeckVelocity)
        stribeck_free_[static_cast<std::size_t>(f.id.coordinate)] = true;
    }
  }

  template <typename T>
  bool operator()(T const* const* params, T* residuals) const {
    const PlantParams<T> p = Model<T>(nominal_, free_, params[0]);
    const int n = log_.n, l = log_.n - log_.m;
    const T* delay = delay_index_ >= 0 ? params[0] + delay_index_ : nullptr;
    for (std::size_t s = 0; s < samples_.size(); ++s) {
      residuals[s] = Residual(p, samples_[s], n, l, delay) *
                     T(weight_[static_cast<std::size_t>(samples_[s].row)]);
    }
    return true;
  }

  // The (filtered) input of actuated coordinate c at sample s: as prepared, or with `delay` s
  // applied (DelayInputs' rule on the raw samples; filtering and the zero-order hold are linear
  // and time-invariant, so delaying the filtered inputs is filtering the delayed ones, up to the
  // filter's edges, which Trim() drops).
  template <typename T>
  T Input(const IdSample& s, int c, int l, const T* delay) const {
    const int m = log_.m;
    if (delay == nullptr) return T(log_.u[s.k * m + (c - l)]);
    T u[kMaxDof];
    const double raw = static_cast<double>(s.k * log_.decimation);
    InterpolatedInput(log_.raw_u, log_.raw_u.size() / static_cast<std::size_t>(m), m,
                      T(raw) - *delay / T(log_.raw_dt), u);
    return u[c - l];
  }

  template <typename T>
  T Residual(const PlantParams<T>& p, const IdSample& s, int n, int l,
             const T* delay = nullptr) const {
    T q[kMaxDof], v[kMaxDof], a[kMaxDof], tau[kMaxDof], M[kMaxDof * kMaxDof], F[kMaxDof];
    for (int i = 0; i < n; ++i) {
      q[i] = T(log_.q[s.k * n + i]), v[i] = T(log_.v[s.k * n + i]), a[i] = T(log_.a[s.k * n + i]);
      tau[i] = T(0.0);  // the input is the measured side of the equation
    }
    DynamicsInto(p, q, v, tau, M, F);
    const int c = s.row;
    T r = -F[c];
    for (int j = 0; j < n; ++j) r += M[c * n + j] * a[j];
    const DryFriction<T>& f = p.friction[c];
    const double vc = log_.v[s.k * n + c];
    const std::size_t ci = static_cast<std::size_t>(c);
    const bool directional = !log_.directional.empty() && log_.directional[ci];
    if (directional) {
      // Both directions' laws (friction.hpp), each side's regressors filtered like the inputs.
      const FrictionSide<T> pos = f.Side(1), neg = f.Side(-1);
      const std::size_t i = s.k * n + ci;
      if (log_.filtered_friction && !stribeck_free_[ci]) {
        r += f.offset + pos.coulomb * T(log_.sgn[i]) +
             (pos.breakaway - pos.coulomb) * T(log_.dip[i]) + neg.coulomb * T(log_.sgn_neg[i]) +
             (neg.breakaway - neg.coulomb) * T(log_.dip_neg[i]) + pos.viscous * T(log_.vis_pos[i]) +
             neg.viscous * T(log_.vis_neg[i]);
      } else {
        const int dir = vc > 0.0 ? 1 : -1;
        r += f.offset + T(static_cast<double>(dir)) * f.SlidingLevel(dir, T(std::abs(vc))) +
             (dir > 0 ? pos.viscous : neg.viscous) * T(vc);
      }
    } else if (log_.filtered_friction && !stribeck_free_[ci]) {
      r += f.offset + f.coulomb * T(log_.sgn[s.k * n + c]) +
           (f.breakaway - f.coulomb) * T(log_.dip[s.k * n + c]);
    } else {
      r += f.offset + (vc > 0.0 ? T(1.0) : T(-1.0)) * f.SlidingLevel(T(std::abs(vc)));
    }
    if (c >= l) r -= Input(s, c, l, delay);
    return r;
  }

  std::size_t size() const { return samples_.size(); }

 private:
  const PlantParams<double>& nominal_;
  const std::vector<FreeParameter>& free_;
  const PreparedLog& log_;
  std::vector<IdSample> samples_;
  const std::vector<double>& weight_;
  std::vector<bool> stribeck_free_;
  int delay_index_;
};

// ---- Output error ----------------------------------------------------------------------------

// Smooth dry friction: offset + tanh(v / eps) * sliding level. With directions (Directional):
// each direction's sliding force blended by the same smooth sign,
// offset + w+ (L+(|v|) + d_f+ v) - w- (L-(|v|) - d_f- v), w+- = (1 +- tanh(v / eps)) / 2.
template <typename T>
T SmoothFriction(const DryFriction<T>& f, const T& v, double eps, bool directional = false) {
  using std::abs;
  using std::tanh;
  if (directional) {
    const T th = tanh(v / T(eps)), speed = abs(v);
    const T wp = T(0.5) * (T(1.0) + th), wn = T(0.5) * (T(1.0) - th);
    const FrictionSide<T> pos = f.Side(1), neg = f.Side(-1);
    return f.offset + wp * (f.SlidingLevel(1, speed) + pos.viscous * v) -
           wn * (f.SlidingLevel(-1, speed) - neg.viscous * v);
  }
  return f.offset + tanh(v / T(eps)) * f.SlidingLevel(abs(v));
}

class SegmentResidual {
 public:
  // delay_index >= 0: theta[delay_index] is the input delay (s), applied to the log's inputs here
  // (IdentifyConfig::input_delay_free); < 0: the log's inputs act as logged.
  SegmentResidual(const PlantParams<double>& nominal, const std::vector<FreeParameter>& free,
                  const LogData& log, std::size_t k0, std::size_t k1, const OutputErrorOptions& opt,
                  const std::vector<double>& weight, int substeps, int delay_index = -1)
      : nominal_(nominal), free_(free), log_(log), k0_(k0), k1_(k1), opt_(opt), weight_(weight),
        substeps_(substeps), delay_index_(delay_index),
        dry_(static_cast<std::size_t>(log.n), false),
        directional_(DirectionalCoordinates(nominal, free)) {
    // A coordinate without dry friction (the 2DSFJ's links) whose friction is not free: its
    // smooth friction is exactly zero (value and derivatives), so it is not evaluated.
    for (int c = 0; c < log.n; ++c) {
      const DryFriction<double>& f = nominal.friction[c];
      bool dry = f.offset != 0.0 || f.coulomb != 0.0 || f.breakaway != 0.0 || f.active();
      for (const FreeParameter& x : free) {
        dry |= x.id.coordinate == c &&
               (x.id.kind == ParamKind::kCoulomb || x.id.kind == ParamKind::kBreakaway ||
                x.id.kind == ParamKind::kStribeckVelocity || x.id.kind == ParamKind::kOffset ||
                (x.id.kind == ParamKind::kViscous && x.id.direction != 0));
      }
      dry_[static_cast<std::size_t>(c)] = dry;
    }
  }

  // params[0] = theta, params[1] = the segment's initial state (q0, qdot0), 2n entries.
  template <typename T>
  bool operator()(T const* const* params, T* residuals) const {
    const T* x0 = params[1];
    return Simulate(params[0], x0, residuals);
  }

  template <typename T>
  bool Simulate(const T* theta, const T* x0, T* residuals) const {
    const PlantParams<T> p = Model<T>(nominal_, free_, theta);
    const int n = log_.n, m = log_.m, l = n - m;
    T x[2 * kMaxDof];
    for (int i = 0; i < 2 * n; ++i) x[i] = x0[i];
    const double h = log_.dt / substeps_;
    auto deriv = [&](const T* s, const T* u, T* ds) {
      T tau[kMaxDof], M[kMaxDof * kMaxDof], F[kMaxDof], a[kMaxDof];
      for (int i = 0; i < n; ++i) {
        tau[i] = i >= l ? u[i - l] : T(0.0);
        if (dry_[static_cast<std::size_t>(i)])
          tau[i] -= SmoothFriction(p.friction[i], s[n + i], opt_.smoothing_velocity,
                                   directional_[static_cast<std::size_t>(i)]);
      }
      DynamicsInto(p, s, s + n, tau, M, F);
      SolveMass<T>(p, M, F, nullptr, a, nullptr);
      for (int i = 0; i < n; ++i) ds[i] = s[n + i], ds[n + i] = a[i];
    };
    for (std::size_t k = k0_; k <= k1_; ++k) {
      for (int i = 0; i < n; ++i) {
        residuals[(k - k0_) * n + i] = (T(log_.q[k * n + i]) - x[i]) * T(weight_[i]);
      }
      if (k == k1_) break;
      T u[kMaxDof];
      if (delay_index_ >= 0) {
        DelayedInput(log_, k, theta[delay_index_], u);
      } else {
        for (int i = 0; i < m; ++i) u[i] = T(log_.u[k * m + i]);
      }
      const auto derivative = [&](const T* y, T* ydot) { deriv(y, u, ydot); };
      for (int s = 0; s < substeps_; ++s) {
        T k1[2 * kMaxDof];
        deriv(x, u, k1);
        Rk4Step<2 * kMaxDof, Rk4Sum::kInOrder>(2 * n, static_cast<const T*>(x),
                                               static_cast<const T*>(k1), h, derivative, x);
      }
      using std::abs;
      using std::isfinite;
      for (int i = 0; i < 2 * n; ++i) {
        if (!isfinite(x[i]) || abs(x[i]) > T(1e6)) return false;  // diverged: Ceres backs off
      }
    }
    return true;
  }

  std::size_t size() const { return (k1_ - k0_ + 1) * static_cast<std::size_t>(log_.n); }

 private:
  const PlantParams<double>& nominal_;
  const std::vector<FreeParameter>& free_;
  const LogData& log_;
  std::size_t k0_, k1_;
  const OutputErrorOptions& opt_;
  const std::vector<double>& weight_;
  int substeps_;
  int delay_index_;
  std::vector<bool> dry_;          // per coordinate: its dry friction is evaluated
  std::vector<bool> directional_;  // per coordinate: both directions' laws (Directional)
};

// OutputErrorOptions::substeps, resolved (0 = the default rule of identify.hpp).
int Substeps(const IdentifyConfig& cfg, double dt) {
  if (cfg.output_error.substeps > 0) return cfg.output_error.substeps;
  const PlantParams<double>& p = cfg.plant.params;
  const Vec zero = Vec::Zero(p.n());
  const Mat M = MassMatrix(p, zero);
  double rate = 0.0;
  for (int c = 0; c < p.n(); ++c) {
    double level = std::max(p.friction[c].breakaway, p.friction[c].coulomb);
    const FrictionSide<double> neg = p.friction[c].Side(-1);
    level = std::max(level, std::max(neg.breakaway, neg.coulomb));
    for (const auto& f : cfg.free) {
      if (f.id.coordinate == c &&
          (f.id.kind == ParamKind::kCoulomb || f.id.kind == ParamKind::kBreakaway)) {
        level = std::max(level, f.initial);
      }
    }
    rate = std::max(rate, level / (cfg.output_error.smoothing_velocity * M(c, c)));
  }
  return static_cast<int>(std::clamp(std::ceil(rate * dt), 1.0, 1e9));
}

// Before any work: the filter must leave samples to fit, and output error's steps must stay
// within cfg.max_steps (a stiff friction model or a huge substeps makes the work unbounded).
void CheckWork(const IdentifyConfig& cfg, const std::vector<LogData>& estimation,
               const std::vector<LogData>& validation) {
  double steps = 0.0;
  for (const std::vector<LogData>* logs : {&estimation, &validation}) {
    for (const LogData& log : *logs) {
      const double fs = 1.0 / log.dt, fc = cfg.inverse_dynamics.CutoffFor(fs);
      const double n = static_cast<double>(log.size());
      if (!(fc < 0.5 * fs)) {
        throw InputError(cfg.label + ": inverse_dynamics.cutoff: " + detail::Num(fc) +
                         " Hz is not below the Nyquist frequency " + detail::Num(0.5 * fs) +
                         " Hz of " + log.file);
      }
      // Trim() leaves 2 fs / fc samples out at each end (the filter's edges). When that exceeds
      // the whole log, the decimation and the buffers sized from it are absurd: refuse here.
      // (Edges that merely leave too few samples are the usable-residuals rule's, later.)
      const double trim = std::ceil(2.0 * fs / fc);
      if (!(trim < n)) {
        throw InputError(cfg.label + ": inverse_dynamics.cutoff: " + detail::Num(fc) +
                         " Hz drops " + detail::Num(trim) + " samples at each end of " + log.file +
                         ", which has " + detail::Num(n) + "; raise the cutoff above " +
                         detail::Num(4.0 * fs / (n - 3.0)) + " Hz or use a longer log");
      }
      if (cfg.method == IdMethod::kOutputError) steps += n * Substeps(cfg, log.dt);
    }
  }
  if (steps > cfg.max_steps) {
    throw InputError(cfg.label + ": output_error.substeps: " + detail::Num(steps) +
                     " RK4 steps per residual evaluation exceed the limit of " +
                     detail::Num(cfg.max_steps) +
                     "; lower substeps (or raise smoothing_velocity), shorten the logs, or raise "
                     "the limit with --max-steps");
  }
}

// ---- The problem ----------------------------------------------------------------------------

// The segments' initial states, one block of 2n values each, in ONE buffer: Ceres orders the
// parameter blocks it eliminates by address, so separately allocated blocks would make the
// Schur complement's summation order (and the estimate's last digits) depend on the heap.
class SegmentStates {
 public:
  void Add(const std::vector<double>& x0) {
    width_ = x0.size();
    values_.insert(values_.end(), x0.begin(), x0.end());
  }
  double* operator[](std::size_t s) { return values_.data() + s * width_; }
  const double* operator[](std::size_t s) const { return values_.data() + s * width_; }

 private:
  std::vector<double> values_;
  std::size_t width_{0};
};

// One estimation problem: the residual blocks, their groups (one per coordinate) and the
// parameter blocks (theta first, then the segments' initial states).
struct Built {
  std::unique_ptr<ceres::Problem> problem;
  std::unique_ptr<ceres::LossFunction> loss;
  std::vector<double*> blocks;  // theta, then segment states
  std::vector<int> block_sizes;
  std::vector<int> group;  // per residual (in Evaluate's order): coordinate
  std::size_t residuals{0};
};

ceres::LossFunction* MakeLoss(const InverseDynamicsOptions& o) {
  switch (o.loss) {
    case Loss::kHuber: return new ceres::HuberLoss(o.loss_scale);
    case Loss::kCauchy: return new ceres::CauchyLoss(o.loss_scale);
    case Loss::kSoftL1: return new ceres::SoftLOneLoss(o.loss_scale);
    case Loss::kNone: break;
  }
  return nullptr;
}

ceres::Problem::Options ProblemOptions() {
  ceres::Problem::Options o;
  o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return o;
}

void Bound(ceres::Problem& problem, double* theta, const std::vector<FreeParameter>& free) {
  for (std::size_t j = 0; j < free.size(); ++j) {
    if (free[j].lower > -1e299)
      problem.SetParameterLowerBound(theta, static_cast<int>(j), free[j].lower);
    if (free[j].upper < 1e299)
      problem.SetParameterUpperBound(theta, static_cast<int>(j), free[j].upper);
  }
}

}  // namespace

double MinSpeed(const PreparedLog& log, int c, const InverseDynamicsOptions& o,
                const Plant& plant) {
  if (o.min_speed >= 0.0) return o.min_speed;
  double vmax = 0.0;
  if (log.last >= log.first && log.size() > 0) {
    for (std::size_t k = log.first; k <= log.last; ++k)
      vmax = std::max(vmax, std::abs(log.v[k * log.n + c]));
  }
  const double fc = o.CutoffFor(1.0 / log.raw_dt);
  return std::max(0.02 * vmax, 2.0 * M_PI * fc * plant.encoder.resolution[c]);
}

namespace {

// Samples of each inverse dynamic row: away from the edges, sliding (|qdot_c| >= min speed) the
// same way at every kept sample within the sliding margin (InverseDynamicsOptions).
std::vector<IdSample> IdSamples(const PreparedLog& log, const std::vector<int>& rows,
                                const InverseDynamicsOptions& o, const Plant& plant) {
  std::vector<IdSample> samples;
  if (log.last < log.first) return samples;
  const double margin = o.SlidingMarginFor(1.0 / log.raw_dt);
  const auto reach = static_cast<std::size_t>(std::ceil(margin / log.dt * (1.0 - 1e-9)));
  for (int c : rows) {
    const double min_speed = MinSpeed(log, c, o, plant);
    const auto slides = [&](std::size_t k, double sign) {
      const double v = log.v[k * log.n + c];
      return std::abs(v) >= min_speed && v * sign > 0.0;
    };
    for (std::size_t k = log.first; k <= log.last; ++k) {
      const double v = log.v[k * log.n + c];
      const double sign = v > 0.0 ? 1.0 : -1.0;
      bool ok = slides(k, sign);
      const std::size_t lo = k > reach ? k - reach : 0, hi = std::min(log.size() - 1, k + reach);
      for (std::size_t j = lo; ok && j <= hi; ++j) ok = slides(j, sign);
      if (ok) samples.push_back({k, c});
    }
  }
  return samples;
}

// theta: the free parameters, then (delay_index >= 0) the input delay.
Built BuildInverseDynamics(const IdentifyConfig& cfg, const std::vector<PreparedLog>& logs,
                           std::vector<double>& theta, const std::vector<double>& weight,
                           int delay_index) {
  Built b;
  b.problem = std::make_unique<ceres::Problem>(ProblemOptions());
  b.loss.reset(MakeLoss(cfg.inverse_dynamics));
  const std::vector<int> rows = FreeRows(cfg.plant, cfg.free);
  const int p = static_cast<int>(theta.size());
  const std::size_t chunk = b.loss ? 1 : 256;  // a robust loss acts per sample
  for (const PreparedLog& log : logs) {
    const std::vector<IdSample> all = IdSamples(log, rows, cfg.inverse_dynamics, cfg.plant);
    for (std::size_t s0 = 0; s0 < all.size(); s0 += chunk) {
      std::vector<IdSample> part(all.begin() + static_cast<long>(s0),
                                 all.begin() + static_cast<long>(std::min(all.size(), s0 + chunk)));
      for (const auto& s : part) b.group.push_back(s.row);
      auto* functor = new IdResidual(cfg.plant.params, cfg.free, log, part, weight, delay_index);
      auto* cost = new ceres::DynamicAutoDiffCostFunction<IdResidual, kStride>(functor);
      cost->AddParameterBlock(p);
      cost->SetNumResiduals(static_cast<int>(part.size()));
      b.problem->AddResidualBlock(cost, b.loss.get(), theta.data());
      b.residuals += part.size();
    }
  }
  b.blocks = {theta.data()};
  b.block_sizes = {p};
  if (b.residuals > 0) {
    Bound(*b.problem, theta.data(), cfg.free);
    if (delay_index >= 0) {
      b.problem->SetParameterLowerBound(theta.data(), delay_index, cfg.input_delay_lower);
      b.problem->SetParameterUpperBound(theta.data(), delay_index, cfg.input_delay_upper);
    }
  }
  return b;
}

struct Segment {
  std::size_t log, k0, k1;
};

std::vector<Segment> Segments(const std::vector<LogData>& logs, double duration) {
  std::vector<Segment> segs;
  for (std::size_t j = 0; j < logs.size(); ++j) {
    const std::size_t N = logs[j].size();
    const std::size_t len =
        std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(duration / logs[j].dt)));
    for (std::size_t k0 = 0; k0 + 1 < N; k0 += len) {
      std::size_t k1 = std::min(N - 1, k0 + len);
      if (N - 1 - k1 < len / 2) k1 = N - 1;  // no short tail segment
      segs.push_back({j, k0, k1});
      if (k1 == N - 1) break;
    }
  }
  return segs;
}

// A segment's autodiff cost function (theta: p values, its state: w). The Jet is as wide as both
// blocks together (rounded up to an even width, at most 16), so that one pass of the segment's
// simulation gives every derivative: DynamicAutoDiffCostFunction runs the whole simulation once
// per `Stride` parameters, and the fixed width of 8 took two passes on the 2DSFJ (6 + 8 values).
template <int Stride>
ceres::CostFunction* SegmentCostOfWidth(SegmentResidual* functor, int p, int w) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentResidual, Stride>(functor);
  cost->AddParameterBlock(p);
  cost->AddParameterBlock(w);
  cost->SetNumResiduals(static_cast<int>(functor->size()));
  return cost;
}

ceres::CostFunction* SegmentCost(SegmentResidual* functor, int p, int w) {
  const int width = p + w;
  if (width <= 4) return SegmentCostOfWidth<4>(functor, p, w);
  if (width <= 6) return SegmentCostOfWidth<6>(functor, p, w);
  if (width <= 8) return SegmentCostOfWidth<8>(functor, p, w);
  if (width <= 10) return SegmentCostOfWidth<10>(functor, p, w);
  if (width <= 12) return SegmentCostOfWidth<12>(functor, p, w);
  if (width <= 14) return SegmentCostOfWidth<14>(functor, p, w);
  return SegmentCostOfWidth<16>(functor, p, w);
}

// The first states of output error's segments, each log filtered in turn (positions, then
// velocities by central differences: PrepareLog's q and v without decimation, to the bit) and
// only the segments' starts kept: output error needs nothing else of the filtered log, whose
// full preparation held 1 + 5n + m doubles per sample.
SegmentStates SegmentStarts(const std::vector<LogData>& logs, const std::vector<Segment>& segs,
                            const InverseDynamicsOptions& prep) {
  SegmentStates states;
  std::vector<std::vector<double>> x0(segs.size());
  for (std::size_t j = 0; j < logs.size(); ++j) {
    const LogData& log = logs[j];
    const double fs = 1.0 / log.dt;
    const LowPass filter(prep.order, prep.CutoffFor(fs), fs);
    const int n = log.n;
    std::vector<double> x(log.size());
    for (int i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < log.size(); ++k) x[k] = log.q[k * n + i];
      const std::vector<double> qf = filter.FiltFilt(x);
      const std::vector<double> vf = FirstDerivative(qf, log.dt);
      for (std::size_t s = 0; s < segs.size(); ++s) {
        if (segs[s].log != j) continue;
        x0[s].resize(static_cast<std::size_t>(2 * n));
        x0[s][i] = qf[segs[s].k0], x0[s][n + i] = vf[segs[s].k0];
      }
    }
  }
  for (const std::vector<double>& x : x0) states.Add(x);
  return states;
}

// theta: the free parameters, then (delay_index >= 0) the input delay.
Built BuildOutputError(const IdentifyConfig& cfg, const std::vector<LogData>& logs,
                       const std::vector<Segment>& segs, std::vector<double>& theta,
                       SegmentStates& states, const std::vector<double>& weight, int delay_index) {
  Built b;
  b.problem = std::make_unique<ceres::Problem>(ProblemOptions());
  const int p = static_cast<int>(theta.size()), n = cfg.plant.n();
  b.blocks = {theta.data()};
  b.block_sizes = {p};
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const Segment& g = segs[s];
    auto* functor =
        new SegmentResidual(cfg.plant.params, cfg.free, logs[g.log], g.k0, g.k1, cfg.output_error,
                            weight, Substeps(cfg, logs[g.log].dt), delay_index);
    ceres::CostFunction* cost = SegmentCost(functor, p, 2 * n);
    b.problem->AddResidualBlock(cost, nullptr, theta.data(), states[s]);
    for (std::size_t k = g.k0; k <= g.k1; ++k) {
      for (int i = 0; i < n; ++i) b.group.push_back(i);
    }
    b.residuals += functor->size();
    b.blocks.push_back(states[s]);
    b.block_sizes.push_back(2 * n);
  }
  Bound(*b.problem, theta.data(), cfg.free);
  if (delay_index >= 0 && !segs.empty()) {
    b.problem->SetParameterLowerBound(theta.data(), delay_index, cfg.input_delay_lower);
    b.problem->SetParameterUpperBound(theta.data(), delay_index, cfg.input_delay_upper);
  }
  return b;
}

// Hands each Ceres iteration to the caller's progress function.
class ProgressCallback : public ceres::IterationCallback {
 public:
  ProgressCallback(const IdentifyProgress& progress, std::string stage)
      : progress_(progress), stage_(std::move(stage)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    progress_({stage_, s.iteration, s.cost, s.cumulative_time_in_seconds});
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const IdentifyProgress& progress_;
  std::string stage_;
};

ceres::Solver::Summary Solve(Built& b, const IdentifyConfig& cfg, const IdentifyProgress& progress,
                             const std::string& stage) {
  ceres::Solver::Options o;
  ProgressCallback callback(progress, stage);
  if (progress) o.callbacks.push_back(&callback);
  o.max_num_iterations = cfg.max_iterations;
  // Output error: the Schur complement eliminates the segments' states (each touches its own
  // residuals only), leaving the p x p system of theta: time and memory linear in the log.
  o.linear_solver_type = b.blocks.size() > 1 ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  if (b.blocks.size() > 1) {
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (std::size_t k = 1; k < b.blocks.size(); ++k) ordering->AddElementToGroup(b.blocks[k], 0);
    ordering->AddElementToGroup(b.blocks[0], 1);
    o.linear_solver_ordering = ordering;
  }
  detail::ApplySolverOptions(cfg.solver, o);
  ceres::Solver::Summary summary;
  ceres::Solve(o, b.problem.get(), &summary);
  return summary;
}

// Residuals (weighted, without the robust loss) at the current parameters.
void Evaluate(Built& b, std::vector<double>& residuals) {
  ceres::Problem::EvaluateOptions o;
  o.parameter_blocks = b.blocks;
  o.apply_loss_function = false;  // Ceres' default applies it
  o.num_threads = 2;
  double cost = 0.0;
  b.problem->Evaluate(o, &cost, &residuals, nullptr, nullptr);
}

// RMS per group (coordinate) of the unweighted residuals.
std::vector<double> GroupRms(const Built& b, const std::vector<double>& r,
                             const std::vector<double>& weight) {
  std::vector<double> sum(weight.size(), 0.0);
  std::vector<std::size_t> count(weight.size(), 0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto g = static_cast<std::size_t>(b.group[i]);
    const double e = r[i] / weight[g];
    sum[g] += e * e, ++count[g];
  }
  for (std::size_t g = 0; g < sum.size(); ++g)
    sum[g] = count[g] ? std::sqrt(sum[g] / static_cast<double>(count[g])) : 0.0;
  return sum;
}

// Integrated autocorrelation time tau = 1 + 2 sum_k rho_k of each group's residual sequence
// (in time order), the sum stopped at the first lag whose rho_k <= 0 (initial positive sequence);
// the largest over the groups. Correlated residuals carry less information than their count:
// the covariance is scaled by tau.
double CorrelationTime(const Built& b, const std::vector<double>& r, int groups) {
  double worst = 1.0;
  for (int g = 0; g < groups; ++g) {
    std::vector<double> x;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (b.group[i] == g) x.push_back(r[i]);
    }
    if (x.size() < 8) continue;
    double mean = 0.0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    double c0 = 0.0;
    for (double& v : x) v -= mean, c0 += v * v;
    if (!(c0 > 0.0)) continue;
    double tau = 1.0;
    const std::size_t max_lag = x.size() / 4;
    for (std::size_t lag = 1; lag < max_lag; ++lag) {
      double c = 0.0;
      for (std::size_t i = lag; i < x.size(); ++i) c += x[i] * x[i - lag];
      const double rho = c / c0;
      if (rho <= 0.0) break;
      tau += 2.0 * rho;
    }
    worst = std::max(worst, tau);
  }
  return worst;
}

// J^T J of theta with the other blocks (each touching its own residual rows) eliminated, the
// Jacobian evaluated residual block by residual block (with the robust loss's corrections when
// `loss`): only one block's Jacobian exists at a time, never the whole problem's (which Ceres'
// compressed-row form held twice over, values and column indices, 6 values per sample on the
// rotary axis). With `residuals` and `meat` given, also the residuals (weighted, in Evaluate's
// order) and the sum over the other blocks (output error's segments) of g_k g_k^T,
// g_k = J_t,k^T r_k - A_tx,k A_xx,k^+ J_x,k^T r_k the reduced gradient of segment k (the theta
// score of its residuals with its own state eliminated); all in the scaled theta.
Eigen::MatrixXd ThetaInformation(const Built& b, const std::vector<double>& scale, bool loss,
                                 std::vector<double>* residuals = nullptr,
                                 Eigen::MatrixXd* meat = nullptr) {
  const int p = b.block_sizes[0];
  const std::size_t nb = b.blocks.size() - 1;
  const int w = nb ? b.block_sizes[1] : 0;
  Eigen::MatrixXd Att = Eigen::MatrixXd::Zero(p, p);
  std::vector<Eigen::MatrixXd> Axx(nb, Eigen::MatrixXd::Zero(w, w)),
      Atx(nb, Eigen::MatrixXd::Zero(p, w));
  const bool scores = residuals != nullptr && meat != nullptr;
  std::vector<Eigen::VectorXd> gt(scores ? nb : 0, Eigen::VectorXd::Zero(p)),
      gx(scores ? nb : 0, Eigen::VectorXd::Zero(w));
  if (residuals != nullptr) residuals->clear();
  std::vector<ceres::ResidualBlockId> ids;
  b.problem->GetResidualBlocks(&ids);
  std::vector<double> r, jt, jx;
  std::vector<double*> params;
  Eigen::VectorXd rt(p), rx(w);
  for (const ceres::ResidualBlockId id : ids) {
    b.problem->GetParameterBlocksForResidualBlock(id, &params);
    const int rows = b.problem->GetCostFunctionForResidualBlock(id)->num_residuals();
    r.resize(static_cast<std::size_t>(rows));
    jt.resize(static_cast<std::size_t>(rows) * p);
    long block = -1;
    if (params.size() > 1) {
      block = (params[1] - b.blocks[1]) / w;  // the states are one buffer (SegmentStates)
      jx.resize(static_cast<std::size_t>(rows) * w);
    }
    double* jacobians[2] = {jt.data(), block >= 0 ? jx.data() : nullptr};
    double cost = 0.0;
    if (!b.problem->EvaluateResidualBlock(id, loss, &cost, r.data(), jacobians)) {
      throw NumericalError("identify: the model could not be evaluated at the estimate");
    }
    if (residuals != nullptr) residuals->insert(residuals->end(), r.begin(), r.end());
    for (int i = 0; i < rows; ++i) {
      for (int c = 0; c < p; ++c) rt[c] = jt[static_cast<std::size_t>(i) * p + c] * scale[c];
      Att.noalias() += rt * rt.transpose();
      if (block < 0) continue;
      for (int c = 0; c < w; ++c) rx[c] = jx[static_cast<std::size_t>(i) * w + c];
      Axx[block].noalias() += rx * rx.transpose();
      Atx[block].noalias() += rt * rx.transpose();
      if (scores) {
        const double e = r[static_cast<std::size_t>(i)];
        gt[block] += e * rt, gx[block] += e * rx;
      }
    }
  }
  if (scores) *meat = Eigen::MatrixXd::Zero(p, p);
  // A_xx^+ (pseudo-inverse): a direction of a segment's state that no residual sees (J_x v = 0)
  // has A_tx v = J_t^T J_x v = 0 too, so it carries no information about theta either way.
  for (std::size_t k = 0; k < nb; ++k) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Axx[k]);
    const Eigen::VectorXd& l = eig.eigenvalues();
    Eigen::VectorXd inv = Eigen::VectorXd::Zero(w);
    for (int i = 0; i < w; ++i) {
      if (l[i] > 1e-14 * l.maxCoeff()) inv[i] = 1.0 / l[i];
    }
    const Eigen::MatrixXd B = Atx[k] * eig.eigenvectors();
    Att -= B * inv.asDiagonal() * B.transpose();
    if (scores) {
      const Eigen::VectorXd g =
          gt[k] - B * inv.asDiagonal() * (eig.eigenvectors().transpose() * gx[k]);
      meat->noalias() += g * g.transpose();
    }
  }
  return 0.5 * (Att + Att.transpose());
}

// Throws NumericalError when a direction of the scaled information is not determined.
double CheckIdentifiable(const Eigen::MatrixXd& A, double s2, const Plant& plant,
                         const std::vector<FreeParameter>& free, const IdentifiabilityOptions& o) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
  const double lmax = lambda.maxCoeff();
  const double lmin = std::max(lambda.minCoeff(), 0.0);
  const double condition = lmin > 0.0 ? lmax / lmin : std::numeric_limits<double>::infinity();
  const double worst_rel =
      lmin > 0.0 ? std::sqrt(s2 / lmin) : std::numeric_limits<double>::infinity();
  if (condition <= o.max_condition && worst_rel <= o.max_relative_std) return condition;
  const Eigen::VectorXd v = eig.eigenvectors().col(0);
  std::string names;
  for (int j = 0; j < v.size(); ++j) {
    if (std::abs(v[j]) >= 0.05 * v.cwiseAbs().maxCoeff()) {
      const std::string name =
          j < static_cast<int>(free.size()) ? plant.ParameterName(free[j].id) : "input_delay";
      names += (names.empty() ? "" : ", ") + name + " (" + Num(v[j], 2) + ")";
    }
  }
  throw NumericalError(
      "identify: rank-deficient problem: the logs do not determine the combination of " + names +
      " (condition number " + Num(condition, 3) + ", limit " + Num(o.max_condition, 3) +
      "; relative standard deviation along it " + Num(worst_rel, 3) + ", limit " +
      Num(o.max_relative_std, 3) +
      "); excite these parameters (motion in both directions, at several speeds and "
      "accelerations) or fix some of them");
}

double Norm(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s);
}

// Fit of one inverse dynamic log: force residuals at theta.
LogFit IdFit(const IdentifyConfig& cfg, const PreparedLog& log, const std::vector<double>& theta,
             bool validation, const std::string& file) {
  const std::vector<int> rows = FreeRows(cfg.plant, cfg.free);
  const std::vector<IdSample> samples = IdSamples(log, rows, cfg.inverse_dynamics, cfg.plant);
  const std::vector<double> unit(static_cast<std::size_t>(cfg.plant.n()), 1.0);
  // theta longer than the free parameters: its last entry is the fitted input delay.
  const int delay_index = theta.size() > cfg.free.size() ? static_cast<int>(cfg.free.size()) : -1;
  const double* delay = delay_index >= 0 ? theta.data() + delay_index : nullptr;
  const IdResidual functor(cfg.plant.params, cfg.free, log, samples, unit, delay_index);
  const PlantParams<double> p = Model<double>(cfg.plant.params, cfg.free, theta.data());
  const int l = cfg.plant.l();
  std::vector<double> e, y;
  for (const IdSample& s : samples) {
    e.push_back(functor.Residual(p, s, log.n, l, delay));
    y.push_back(s.row >= l ? functor.Input(s, s.row, l, delay) : 0.0);
  }
  LogFit fit;
  fit.file = file, fit.validation = validation, fit.quantity = "force";
  fit.unit = cfg.plant.ForceUnit(), fit.residuals = e.size();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    fit.t.push_back(log.t[samples[i].k]), fit.coordinate.push_back(samples[i].row);
    fit.measured.push_back(y[i]), fit.predicted.push_back(y[i] + e[i]);  // r = model - G u
  }
  const double ny = Norm(y);
  fit.relative_error = ny > 0.0 ? 100.0 * Norm(e) / ny : 0.0;
  fit.rms = e.empty() ? 0.0 : Norm(e) / std::sqrt(static_cast<double>(e.size()));
  return fit;
}

LogFit OeFit(const IdentifyConfig& cfg, const LogData& log, const std::vector<Segment>& segs,
             std::size_t index, const std::vector<double>& theta, const SegmentStates& states,
             bool validation) {
  const std::vector<double> unit(static_cast<std::size_t>(cfg.plant.n()), 1.0);
  // theta longer than the free parameters: its last entry is the fitted input delay.
  const int delay_index = theta.size() > cfg.free.size() ? static_cast<int>(cfg.free.size()) : -1;
  std::vector<double> e, y;
  LogFit fit;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    if (segs[s].log != index) continue;
    const SegmentResidual f(cfg.plant.params, cfg.free, log, segs[s].k0, segs[s].k1,
                            cfg.output_error, unit, Substeps(cfg, log.dt), delay_index);
    std::vector<double> r(f.size());
    if (!f.Simulate(theta.data(), states[s], r.data())) {
      throw NumericalError("identify: the identified model diverges on " + log.file +
                           " (segment from t = " + Num(log.t[segs[s].k0], 6) + " s)");
    }
    e.insert(e.end(), r.begin(), r.end());
    for (std::size_t k = segs[s].k0; k <= segs[s].k1; ++k) {
      for (int i = 0; i < log.n; ++i) {
        y.push_back(log.q[k * log.n + i]);
        fit.t.push_back(log.t[k]), fit.coordinate.push_back(i);
      }
    }
  }
  fit.file = log.file, fit.validation = validation, fit.quantity = "position";
  fit.unit = cfg.plant.PositionUnit(), fit.residuals = e.size();
  for (std::size_t i = 0; i < e.size(); ++i) {
    fit.measured.push_back(y[i]), fit.predicted.push_back(y[i] - e[i]);  // r = q - q_simulated
  }
  const double ny = Norm(y);
  fit.relative_error = ny > 0.0 ? 100.0 * Norm(e) / ny : 0.0;
  fit.rms = e.empty() ? 0.0 : Norm(e) / std::sqrt(static_cast<double>(e.size()));
  return fit;
}

// The settings resolved on one log (LogSettings).
// Inverse dynamics fits the decimated filtered logs; output error fits every raw sample and
// takes only the segments' first states from the (undecimated) filtered data.
InverseDynamicsOptions PreparationOf(const IdentifyConfig& cfg) {
  InverseDynamicsOptions prep = cfg.inverse_dynamics;
  if (cfg.method != IdMethod::kInverseDynamics) prep.decimation = 1;
  return prep;
}

// The logs prepared for inverse dynamics; for output error, which takes only its segments' first
// states from the filtered data (SegmentStarts), empty ones.
std::vector<PreparedLog> PrepareLogs(const IdentifyConfig& cfg, const std::vector<LogData>& logs,
                                     const InverseDynamicsOptions& prep) {
  std::vector<PreparedLog> out(cfg.method == IdMethod::kInverseDynamics ? 0 : logs.size());
  if (cfg.method == IdMethod::kInverseDynamics) {
    for (const LogData& log : logs)
      out.push_back(PrepareLog(log, prep, cfg.plant, cfg.input_delay_free,
                               DirectionalCoordinates(cfg.plant.params, cfg.free)));
  }
  return out;
}

LogSettings SettingsOf(const IdentifyConfig& cfg, const InverseDynamicsOptions& prep,
                       const LogData& log, const PreparedLog& prepared, bool validation,
                       const std::vector<Segment>& segs, std::size_t index) {
  LogSettings s;
  s.file = log.file;
  s.validation = validation;
  s.samples = log.size();
  s.sample_rate = 1.0 / log.dt;
  s.cutoff = prep.CutoffFor(s.sample_rate);
  s.order = prep.order;
  if (cfg.method == IdMethod::kInverseDynamics) {
    s.decimation = prep.DecimationFor(s.sample_rate);
    s.edge_samples = Trim(log, prep);
    s.rows = FreeRows(cfg.plant, cfg.free);
    s.sliding_margin = prep.SlidingMarginFor(s.sample_rate);
    const std::vector<IdSample> samples = IdSamples(prepared, s.rows, prep, cfg.plant);
    for (int c : s.rows) {
      s.min_speed.push_back(MinSpeed(prepared, c, prep, cfg.plant));
      s.sliding.push_back(static_cast<std::size_t>(std::count_if(
          samples.begin(), samples.end(), [c](const IdSample& x) { return x.row == c; })));
    }
    s.residuals = samples.size();
  } else {
    s.decimation = 1;
    s.substeps = Substeps(cfg, log.dt);
    for (const Segment& g : segs) {
      if (g.log != index) continue;
      ++s.segments;
      s.residuals += (g.k1 - g.k0 + 1) * static_cast<std::size_t>(log.n);
    }
  }
  return s;
}

// Why a log gives few residuals, and which setting changes that.
std::string Shortage(const IdentifyConfig& cfg, const LogSettings& s) {
  std::string m =
      s.file + " (" + Num(s.sample_rate, 4) + " Hz, " + std::to_string(s.samples) + " samples): ";
  if (cfg.method == IdMethod::kOutputError) {
    return m + std::to_string(s.segments) + " segment(s) of output_error.segment_duration " +
           Num(cfg.output_error.segment_duration, 4) + " s";
  }
  m += std::to_string(s.edge_samples) + " dropped at each edge by the filter (2 periods of the " +
       Num(s.cutoff, 4) + " Hz cut-off: raise inverse_dynamics.cutoff to drop fewer), every " +
       std::to_string(s.decimation) +
       "th of the rest kept (inverse_dynamics.decimation: lower it to keep more)";
  for (std::size_t r = 0; r < s.rows.size(); ++r) {
    m += ", " + std::to_string(s.sliding[r]) + " of " +
         cfg.plant.coordinates[static_cast<std::size_t>(s.rows[r])] +
         " sliding at |qdot| >= " + Num(s.min_speed[r], 4) + " " + cfg.plant.VelocityUnit() +
         " for +-" + Num(s.sliding_margin, 4) +
         " s (inverse_dynamics.min_speed: lower it to keep slower samples; "
         "inverse_dynamics.sliding_margin: lower it to keep samples nearer a stop)";
  }
  return m;
}

// The fits of theta on every log (estimation logs first): force residuals (inverse dynamics) or
// the simulation of every segment from `states` (estimation) and from its filtered initial state
// (validation).
std::vector<LogFit> Fits(const IdentifyConfig& cfg, const std::vector<double>& theta,
                         const std::vector<LogData>& estimation,
                         const std::vector<LogData>& validation,
                         const std::vector<PreparedLog>& prepared,
                         const std::vector<PreparedLog>& prepared_val,
                         const std::vector<Segment>& segs, const SegmentStates& states) {
  std::vector<LogFit> fits;
  if (cfg.method == IdMethod::kInverseDynamics) {
    for (std::size_t j = 0; j < prepared.size(); ++j)
      fits.push_back(IdFit(cfg, prepared[j], theta, false, estimation[j].file));
    for (std::size_t j = 0; j < prepared_val.size(); ++j)
      fits.push_back(IdFit(cfg, prepared_val[j], theta, true, validation[j].file));
  } else {
    for (std::size_t j = 0; j < estimation.size(); ++j)
      fits.push_back(OeFit(cfg, estimation[j], segs, j, theta, states, false));
    // Validation: every segment started from the filtered data, not fitted.
    const std::vector<Segment> vsegs = Segments(validation, cfg.output_error.segment_duration);
    const SegmentStates vstates = SegmentStarts(validation, vsegs, PreparationOf(cfg));
    for (std::size_t j = 0; j < validation.size(); ++j)
      fits.push_back(OeFit(cfg, validation[j], vsegs, j, theta, vstates, true));
  }
  return fits;
}

}  // namespace

void SplitViscous(PlantParams<double>& p, int c) {
  DryFriction<double>& f = p.friction[c];
  const double common = std::min(f.viscous, f.asymmetric ? f.negative.viscous : f.viscous);
  p.damping(c, c) += common;
  f.viscous -= common;
  if (f.asymmetric) f.negative.viscous -= common;
}

LogData DelayInputs(const LogData& log, double delay) {
  if (!(delay > 0.0)) return log;
  LogData out = log;
  for (std::size_t k = 0; k < log.size(); ++k)
    DelayedInput(log, k, delay, out.u.data() + k * static_cast<std::size_t>(log.m));
  return out;
}

namespace {
// The logs with their inputs delayed (DelayInputs), in `storage`; without a delay the logs
// themselves (no copy: a log is the largest thing identify holds).
const std::vector<LogData>& Delayed(const std::vector<LogData>& logs, double delay,
                                    std::vector<LogData>& storage) {
  if (!(delay > 0.0)) return logs;
  storage.clear();
  for (const LogData& l : logs) storage.push_back(DelayInputs(l, delay));
  return storage;
}

// ---- The steps of Identify ---------------------------------------------------------------------

// IdentifyConfig::Validate, its InvalidParameter turned into an InputError naming the config.
void ValidateConfig(const IdentifyConfig& cfg) {
  try {
    cfg.Validate();
  } catch (const InvalidParameter& e) {
    throw InputError(cfg.label + ": " + e.key() + ": " + e.what());
  }
}

// The solves in the result: every one's record, the iterations over all, the last one's message,
// the warnings of those that stopped without converging (usable() and message).
void RecordSolves(const std::vector<SolveRecord>& solves, const std::string& termination,
                  const std::vector<std::string>& warnings, IdentifyResult& res) {
  res.iterations = 0;
  for (const SolveRecord& s : solves) res.iterations += s.iterations;
  res.termination = termination;
  res.solves = solves;
  res.warnings = warnings;
  res.converged = warnings.empty();
  res.message = warnings.empty() ? "converged" : warnings.front();
}

// Output error starts from the inverse dynamic estimate on the same (delayed) logs: theta and its
// solves on success, a note (and the config's values) when it fails.
void StartFromInverseDynamics(const IdentifyConfig& cfg, const std::vector<LogData>& estimation,
                              const IdentifyProgress& progress, std::vector<double>& theta,
                              std::vector<SolveRecord>& solves, std::vector<std::string>& notes) {
  IdentifyConfig id = cfg;
  id.method = IdMethod::kInverseDynamics;
  id.input_delay_free = false;     // the logs come delayed by its initial value
  id.require_convergence = false;  // judged below with the other solves
  try {
    IdentifyProgress inner;
    if (progress) {
      inner = [&progress](IdentifyIteration it) {
        it.stage = "inverse dynamic start, " + it.stage;
        progress(it);
      };
    }
    const IdentifyResult start = Identify(id, estimation, {}, inner);
    theta = start.estimate;
    for (SolveRecord s : start.solves) {
      s.stage = "inverse dynamic start, " + s.stage;
      solves.push_back(s);
    }
  } catch (const Error& e) {
    notes.push_back(
        std::string("output error started from the config's values: the inverse dynamic "
                    "start failed: ") +
        e.what());
  }
}

// At least two residuals per free parameter (plus the segments' initial states); otherwise an
// InputError naming the logs and, per log, why residuals are few.
void CheckEnoughResiduals(const IdentifyConfig& cfg, const Built& b,
                          const std::vector<LogData>& estimation,
                          const std::vector<LogSettings>& settings, std::size_t nuisance) {
  const int p = static_cast<int>(cfg.free.size());
  const std::size_t needed = static_cast<std::size_t>(2 * p) + nuisance;
  if (b.residuals >= needed) return;
  std::string files, why;
  for (const auto& log : estimation) files += (files.empty() ? "" : ", ") + log.file;
  for (const LogSettings& st : settings) why += "; " + Shortage(cfg, st);
  throw InputError(files + ": " + std::to_string(b.residuals) +
                   " usable residuals (samples away from the filter "
                   "edges, sliding); " +
                   std::to_string(needed) + " are needed for " + std::to_string(p) +
                   " free parameters" + (nuisance ? " and the segments' initial states" : "") +
                   why + " (or longer logs, more motion, fewer free parameters)");
}

// First pass: equal weights; then each coordinate's residuals weighted by 1 / RMS (in `weight`,
// which the residuals of b read). Records both solves; returns Ceres' message of the last.
std::string SolveTwoPasses(Built& b, const IdentifyConfig& cfg, const IdentifyProgress& progress,
                           int n, std::vector<double>& weight, std::vector<SolveRecord>& solves) {
  const auto record = [&solves](const std::string& stage, const ceres::Solver::Summary& sm) {
    solves.push_back(
        {stage, sm.num_successful_steps + sm.num_unsuccessful_steps,
         sm.termination_type == ceres::CONVERGENCE || sm.termination_type == ceres::USER_SUCCESS,
         sm.message});
  };
  ceres::Solver::Summary summary = Solve(b, cfg, progress, "first pass (equal weights)");
  record("first pass (equal weights)", summary);
  if (!summary.IsSolutionUsable()) {
    throw NumericalError("identify: the least-squares solve (first pass) failed: " +
                         summary.message);
  }
  std::vector<double> r;
  Evaluate(b, r);
  const std::vector<double> rms = GroupRms(b, r, weight);
  double floor = 0.0;
  for (double x : rms) floor = std::max(floor, x);
  for (int i = 0; i < n; ++i) weight[i] = 1.0 / std::max(rms[i], 1e-9 * floor + 1e-300);
  summary = Solve(b, cfg, progress, "final pass (weighted)");
  record("final pass (weighted)", summary);
  if (!summary.IsSolutionUsable()) {
    throw NumericalError("identify: the least-squares solve failed: " + summary.message);
  }
  return summary.message;
}

// A warning per solve that stopped without converging; a NumericalError with require_convergence.
std::vector<std::string> ConvergenceWarnings(const IdentifyConfig& cfg,
                                             const std::vector<SolveRecord>& solves) {
  std::vector<std::string> warnings;
  for (const SolveRecord& s : solves) {
    if (s.converged) continue;
    const std::string w = "the " + s.stage + " solve stopped without converging after " +
                          std::to_string(s.iterations) + " iterations (max_iterations " +
                          std::to_string(cfg.max_iterations) + "): " + s.termination +
                          "; raise max_iterations, or start closer (initial values)";
    if (cfg.require_convergence)
      throw NumericalError("identify: " + w + " (require_convergence is set)");
    warnings.push_back(w);
  }
  return warnings;
}

// At the estimate: the weighted residuals r, s^2 = |r|^2 over the degrees of freedom (residuals
// minus free parameters and segment states), the parameters' scales and the scaled information A;
// for output error also the sum of the segments' reduced score products (ThetaInformation's meat).
struct AtEstimate {
  std::vector<double> r;
  double s2{0.0};
  std::vector<double> scale;
  Eigen::MatrixXd A;
  Eigen::MatrixXd meat;  // empty for inverse dynamics
};

AtEstimate EvaluateAtEstimate(Built& b, const IdentifyConfig& cfg, std::size_t nuisance) {
  const int p = b.block_sizes[0];  // the free parameters, and a free input delay
  AtEstimate at;
  at.scale.resize(static_cast<std::size_t>(p));
  for (int j = 0; j < p; ++j) {
    at.scale[j] =
        j < static_cast<int>(cfg.free.size()) ? cfg.free[j].Scale() : DelayParameter(cfg).Scale();
  }
  const bool segments = b.blocks.size() > 1;
  at.A = ThetaInformation(b, at.scale, false, &at.r, segments ? &at.meat : nullptr);
  double ssr = 0.0;
  for (double x : at.r) ssr += x * x;
  const double dof = static_cast<double>(b.residuals) - static_cast<double>(p + nuisance);
  at.s2 = ssr / dof;
  return at;
}

// The nominal plant with the estimates and their standard deviations.
Plant IdentifiedPlant(const IdentifyConfig& cfg, const std::vector<double>& theta,
                      const std::vector<double>& std_dev) {
  Plant plant = cfg.plant;
  plant.params = Model<double>(cfg.plant.params, cfg.free, theta.data());
  for (const FreeParameter& f : cfg.free) {
    if (f.id.kind == ParamKind::kViscous && f.id.direction != 0)
      SplitViscous(plant.params, f.id.coordinate);
  }
  plant.uncertainty.clear();
  for (std::size_t j = 0; j < cfg.free.size(); ++j)
    plant.uncertainty.push_back({cfg.free[j].id, std_dev[j]});
  return plant;
}

// The covariance from the reduced information matrix A already built (segment states
// eliminated, theta scaled): (J^T J)^-1 restricted to theta = S A^-1 S. Memory and time are
// linear in the log (no dense Jacobian). With a robust loss, the Jacobian is the one Ceres
// solves with (the loss's corrections applied), as ceres::Covariance did. Sets the result's
// correlation time, standard deviations and correlation matrix.
//
// Inverse dynamics: s^2 tau S A^-1 S (decimated residuals, nearly white). Output error, given
// `meat` (the segments' reduced scores): the segment-wise sandwich S A^-1 B A^-1 S K / (K - p)
// over K segments. Within a segment the residuals are strongly correlated (the logged input's
// noise, integrated twice by the plant, and the quantisation of a slow motion), so the white
// formula with tau was about half the scatter of the estimates over noise seeds; segments share
// no noise, so their scores are independent, and K / (K - p) corrects for the p directions in
// which they sum to zero at the estimate.
void Covariance(Built& b, const Eigen::MatrixXd& A, const Eigen::MatrixXd& meat,
                const std::vector<double>& r, const std::vector<double>& scale, double s2, int n,
                IdentifyResult& res) {
  const int p = static_cast<int>(scale.size());
  Eigen::MatrixXd Acov = A;
  if (b.loss) Acov = ThetaInformation(b, scale, true);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Acov);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  if (!(lambda.minCoeff() > 1e-14 * lambda.maxCoeff())) {
    throw NumericalError(
        "identify: the covariance failed: the Jacobian is rank-deficient at the estimate");
  }
  Eigen::MatrixXd C =
      eig.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  res.correlation_time = CorrelationTime(b, r, n);
  const auto segments = static_cast<double>(b.blocks.size() - 1);
  res.segment_sandwich = meat.size() > 0 && segments > p;
  // (J^T J)^-1 is for unit-variance, uncorrelated residuals.
  const Eigen::MatrixXd white = C * (s2 * res.correlation_time);
  if (res.segment_sandwich) {
    C = (C * meat * C).eval() * (segments / (segments - p));
    // A sandwich over few segments is noisy itself: where it is below the white formula (a
    // parameter informed by few segments), the white formula's variance is kept.
    for (int j = 0; j < p; ++j) {
      const double grow = std::sqrt(std::max(white(j, j), 0.0) / std::max(C(j, j), 1e-300));
      if (grow > 1.0) C.row(j) *= grow, C.col(j) *= grow;
    }
  } else {
    C = white;
  }
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < p; ++j) C(i, j) *= scale[i] * scale[j];
  }
  res.std_dev.resize(static_cast<std::size_t>(p));
  res.correlation = Eigen::MatrixXd(p, p);
  for (int j = 0; j < p; ++j) res.std_dev[j] = std::sqrt(std::max(C(j, j), 0.0));
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < p; ++j) {
      res.correlation(i, j) = C(i, j) / std::sqrt(std::max(C(i, i) * C(j, j), 1e-300));
    }
  }
}

// A note per estimate at one of its bounds.
void AddBoundNotes(const IdentifyConfig& cfg, const std::vector<double>& theta,
                   std::vector<std::string>& notes) {
  for (std::size_t j = 0; j < cfg.free.size(); ++j) {
    const FreeParameter& f = cfg.free[j];
    const double at = theta[j];
    if (at <= f.lower + 1e-12 * f.Scale() || at >= f.upper - 1e-12 * f.Scale()) {
      notes.push_back(
          cfg.plant.ParameterName(f.id) + " is at its " +
          (at <= f.lower + 1e-12 * f.Scale() ? "lower" : "upper") + " bound " + Num(at, 6) + " " +
          cfg.plant.ParameterUnit(f.id) +
          ": the optimum may lie beyond it and its standard deviation is not meaningful");
    }
  }
}

// A note per log whose fit is poor (relative error above kPoorFitPercent).
void AddPoorFitNotes(const std::vector<LogFit>& fits, std::vector<std::string>& notes) {
  for (const LogFit& fit : fits) {
    if (fit.relative_error > kPoorFitPercent) {
      notes.push_back(
          "the fit of " + fit.file + (fit.validation ? " (validation)" : "") + " is poor: " +
          Num(fit.relative_error, 3) + " % relative error (above " + Num(kPoorFitPercent, 3) +
          " %); the model does not explain this log (a missing friction term, unmodelled "
          "dynamics, a wrong column or scale): treat the estimates with care");
    }
  }
}

// The identified plant must satisfy the plant's own rules (bounds too loose otherwise), and every
// link with a free inertial parameter be a body (chain_parameters.hpp).
void CheckIdentifiedPlant(const Plant& plant) {
  try {
    plant.Validate();
  } catch (const InvalidParameter& e) {
    throw NumericalError(std::string("identify: the estimates make an invalid plant: ") + e.what() +
                         " (tighten the bounds of the free parameters)");
  }
  std::vector<ParameterId> fitted;  // the free parameters (IdentifiedPlant's uncertainty)
  for (const ParameterUncertainty& u : plant.uncertainty) fitted.push_back(u.id);
  CheckLinkInertials(plant, fitted);
}
// The resolved settings of each validation log (output error: its own segments).
void AppendValidationSettings(const IdentifyConfig& cfg, const InverseDynamicsOptions& prep,
                              const std::vector<LogData>& validation,
                              const std::vector<PreparedLog>& prepared_val,
                              std::vector<LogSettings>& settings) {
  const std::vector<Segment> vsegs = cfg.method == IdMethod::kInverseDynamics
                                         ? std::vector<Segment>{}
                                         : Segments(validation, cfg.output_error.segment_duration);
  for (std::size_t j = 0; j < validation.size(); ++j)
    settings.push_back(SettingsOf(cfg, prep, validation[j], prepared_val[j], true, vsegs, j));
}

// theta's start: each free parameter's initial value within its bounds.
std::vector<double> InitialTheta(const IdentifyConfig& cfg) {
  std::vector<double> theta;
  for (const FreeParameter& f : cfg.free) theta.push_back(std::clamp(f.initial, f.lower, f.upper));
  return theta;
}

// Output error's segments of the estimation logs, each started from the filtered data; returns
// the number of their states (the nuisance parameters).
std::size_t StartSegments(const IdentifyConfig& cfg, const std::vector<LogData>& estimation,
                          std::vector<Segment>& segs, SegmentStates& states) {
  segs = Segments(estimation, cfg.output_error.segment_duration);
  states = SegmentStarts(estimation, segs, PreparationOf(cfg));
  return segs.size() * static_cast<std::size_t>(2 * cfg.plant.n());
}

// A fitted input delay (theta's entry after the free parameters) moved out of the parameters'
// estimate, standard deviation and correlation into its own fields, with a note at a bound.
void TakeFittedDelay(const IdentifyConfig& config, const std::vector<double>& theta,
                     IdentifyResult& res) {
  const std::size_t p = config.free.size();
  res.input_delay_fitted = true;
  res.input_delay = theta[p];
  res.input_delay_std = res.std_dev[p];
  const FreeParameter d = DelayParameter(config);
  if (res.input_delay <= d.lower + 1e-12 * d.Scale() ||
      res.input_delay >= d.upper - 1e-12 * d.Scale()) {
    res.notes.push_back("input_delay is at a bound " + Num(res.input_delay, 6) +
                        " s: the optimum may lie beyond it");
  }
  const auto pi = static_cast<Eigen::Index>(p);
  res.estimate.resize(p);
  res.std_dev.resize(p);
  res.correlation = Eigen::MatrixXd(res.correlation.topLeftCorner(pi, pi));
}
}  // namespace

ProblemSize OutputErrorProblemSize(const IdentifyConfig& config,
                                   const std::vector<LogData>& estimation) {
  IdentifyConfig cfg = config;
  cfg.method = IdMethod::kOutputError;
  std::vector<double> theta = InitialTheta(cfg);
  const int delay_index = cfg.input_delay_free ? static_cast<int>(theta.size()) : -1;
  if (cfg.input_delay_free) theta.push_back(cfg.input_delay);
  std::vector<Segment> segs;
  SegmentStates states;
  StartSegments(cfg, estimation, segs, states);
  const std::vector<double> weight(static_cast<std::size_t>(cfg.plant.n()), 1.0);
  const Built b = BuildOutputError(cfg, estimation, segs, theta, states, weight, delay_index);
  ProblemSize size;
  for (const LogData& log : estimation) size.samples += log.size();
  size.residual_blocks = static_cast<std::size_t>(b.problem->NumResidualBlocks());
  size.parameter_blocks = static_cast<std::size_t>(b.problem->NumParameterBlocks());
  size.residuals = static_cast<std::size_t>(b.problem->NumResiduals());
  std::vector<ceres::ResidualBlockId> ids;
  b.problem->GetResidualBlocks(&ids);
  for (const ceres::ResidualBlockId id : ids) {
    const ceres::CostFunction* cost = b.problem->GetCostFunctionForResidualBlock(id);
    std::size_t width = 0;
    for (const int w : cost->parameter_block_sizes()) width += static_cast<std::size_t>(w);
    const auto rows = static_cast<std::size_t>(cost->num_residuals());
    size.jacobian_values += rows * width;
    size.largest_block = std::max(size.largest_block, rows);
  }
  return size;
}

IdentifyResult Validate(const IdentifyConfig& config, const Plant& plant,
                        const std::vector<LogData>& estimation_logs,
                        const std::vector<LogData>& validation_logs) {
  std::vector<LogData> delayed_estimation, delayed_validation;
  const std::vector<LogData>& estimation =
      Delayed(estimation_logs, config.input_delay, delayed_estimation);
  const std::vector<LogData>& validation =
      Delayed(validation_logs, config.input_delay, delayed_validation);
  if (plant.params.family != config.plant.params.family ||
      plant.coordinates != config.plant.coordinates) {
    throw InputError(plant.name +
                     ": the plant to validate must have the family and coordinates of " +
                     config.plant_label + " (the config's plant)");
  }
  IdentifyConfig cfg = config;
  cfg.plant = FittedNominal(plant, cfg.free);
  const std::size_t p = cfg.free.size();
  std::vector<double> theta(p);
  PlantParams<double> params = plant.params;
  for (std::size_t j = 0; j < p; ++j) theta[j] = ParameterValue(params, cfg.free[j].id);
  const bool id_method = cfg.method == IdMethod::kInverseDynamics;
  const InverseDynamicsOptions prep = PreparationOf(cfg);
  const std::vector<PreparedLog> prepared = PrepareLogs(cfg, estimation, prep);
  const std::vector<PreparedLog> prepared_val = PrepareLogs(cfg, validation, prep);
  // Output error: the estimation logs' segments start from the filtered data too (nothing is
  // fitted).
  const std::vector<Segment> segs =
      id_method ? std::vector<Segment>{} : Segments(estimation, cfg.output_error.segment_duration);
  const SegmentStates states = SegmentStarts(estimation, segs, prep);
  IdentifyResult res;
  res.method = cfg.method;
  res.fitted = false;
  res.message = "no fit";
  res.input_delay = config.input_delay;
  res.free = cfg.free;
  res.estimate = theta;
  res.plant = plant;
  for (std::size_t j = 0; j < p; ++j) {
    double sd = 0.0;
    for (const ParameterUncertainty& u : plant.uncertainty) {
      if (u.id == cfg.free[j].id) sd = u.std_dev;
    }
    res.std_dev.push_back(sd);
  }
  res.correlation = Eigen::MatrixXd::Identity(static_cast<int>(p), static_cast<int>(p));
  for (std::size_t j = 0; j < estimation.size(); ++j)
    res.settings.push_back(SettingsOf(cfg, prep, estimation[j], prepared[j], false, segs, j));
  AppendValidationSettings(cfg, prep, validation, prepared_val, res.settings);
  res.fits = Fits(cfg, theta, estimation, validation, prepared, prepared_val, segs, states);
  for (const LogFit& f : res.fits) res.residuals += f.validation ? 0 : f.residuals;
  if (plant.uncertainty.empty())
    res.notes.push_back("the plant file has no standard_deviation section: std dev 0 = not stated");
  return res;
}

IdentifyResult Identify(const IdentifyConfig& config, const std::vector<LogData>& estimation_logs,
                        const std::vector<LogData>& validation_logs,
                        const IdentifyProgress& progress) {
  // The input delay is applied once, here; the inverse dynamic start below sees delayed logs. A
  // free delay is applied inside either method's residuals instead (the logs stay as logged).
  IdentifyConfig cfg = config;
  cfg.plant = FittedNominal(config.plant, cfg.free);
  cfg.input_delay = 0.0;
  const bool delay_free = config.input_delay_free;
  const double applied = delay_free ? 0.0 : config.input_delay;
  std::vector<LogData> delayed_estimation, delayed_validation;
  const std::vector<LogData>& estimation = Delayed(estimation_logs, applied, delayed_estimation);
  const std::vector<LogData>& validation = Delayed(validation_logs, applied, delayed_validation);
  const int p = static_cast<int>(cfg.free.size());
  const int n = cfg.plant.n();
  if (p == 0) throw InputError(cfg.label + ": free: no free parameters");
  if (estimation.empty()) throw InputError(cfg.label + ": estimation: no estimation logs");
  ValidateConfig(config);
  CheckWork(cfg, estimation, validation);
  std::vector<double> theta = InitialTheta(cfg);
  std::vector<std::string> notes;
  std::vector<SolveRecord> solves;
  if (cfg.method == IdMethod::kOutputError && cfg.output_error.start_from_inverse_dynamics) {
    std::vector<LogData> delayed;
    StartFromInverseDynamics(
        cfg, delay_free ? Delayed(estimation_logs, config.input_delay, delayed) : estimation,
        progress, theta, solves, notes);
  }
  // The delay is the last entry of theta (SegmentResidual's and IdResidual's delay_index).
  const int delay_index = delay_free ? p : -1;
  if (delay_free)
    theta.push_back(
        std::clamp(config.input_delay, config.input_delay_lower, config.input_delay_upper));

  const bool id_method = cfg.method == IdMethod::kInverseDynamics;
  const InverseDynamicsOptions prep = PreparationOf(cfg);
  const std::vector<PreparedLog> prepared = PrepareLogs(cfg, estimation, prep);
  const std::vector<PreparedLog> prepared_val = PrepareLogs(cfg, validation, prep);

  std::vector<double> weight(static_cast<std::size_t>(n), 1.0);
  std::vector<Segment> segs;
  SegmentStates states;
  const std::size_t nuisance = id_method ? 0 : StartSegments(cfg, estimation, segs, states);
  Built b = id_method ? BuildInverseDynamics(cfg, prepared, theta, weight, delay_index)
                      : BuildOutputError(cfg, estimation, segs, theta, states, weight, delay_index);
  std::vector<LogSettings> settings;
  for (std::size_t j = 0; j < estimation.size(); ++j) {
    settings.push_back(SettingsOf(cfg, prep, estimation[j], prepared[j], false, segs, j));
  }
  CheckEnoughResiduals(cfg, b, estimation, settings, nuisance);
  const std::string termination = SolveTwoPasses(b, cfg, progress, n, weight, solves);
  const std::vector<std::string> warnings = ConvergenceWarnings(cfg, solves);

  const AtEstimate at = EvaluateAtEstimate(b, config, nuisance);
  const double s2 = at.s2;
  const Eigen::MatrixXd& A = at.A;

  IdentifyResult res;
  res.method = cfg.method;
  res.free = cfg.free;
  res.condition = CheckIdentifiable(A, s2, cfg.plant, cfg.free, cfg.identifiability);
  res.sigma2 = s2;
  res.residuals = b.residuals;
  RecordSolves(solves, termination, warnings, res);
  res.estimate = theta;
  res.notes = notes;

  Covariance(b, A, at.meat, at.r, at.scale, s2, n, res);
  AddBoundNotes(cfg, theta, res.notes);
  res.input_delay = config.input_delay;
  if (delay_free) TakeFittedDelay(config, theta, res);

  res.plant = IdentifiedPlant(cfg, theta, res.std_dev);
  AppendValidationSettings(cfg, prep, validation, prepared_val, settings);
  res.settings = settings;
  res.fits = Fits(cfg, theta, estimation, validation, prepared, prepared_val, segs, states);
  AddPoorFitNotes(res.fits, res.notes);
  CheckIdentifiedPlant(res.plant);
  return res;
}

}  // namespace pbtune
