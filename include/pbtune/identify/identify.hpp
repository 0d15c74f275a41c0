// Identification of plant parameters (friction first) from logged positions and inputs.
//
// Two methods, both Ceres least-squares problems in the free parameters theta:
//
// * Inverse dynamics (kInverseDynamics). Every position is low-pass filtered forward and
//   backward (zero phase, LowPass), velocity and acceleration follow by central differences;
//   the inputs pass through the same filter ("parallel filtering"), then every `decimation`-th
//   sample is kept. For every coordinate c with a free parameter and every sample with
//   |qdot_c| >= min_speed (sticking samples obey no sliding law), the residual is
//     r_c = [M(q) qddot + h(q, qdot) + grad V(q) + D qdot]_c + f_c(qdot_c) - [G u]_c,
//     f_c = offset_c + sign(qdot_c) (F_c + (F_s - F_c) exp(-(qdot_c / v_s)^2)),
//   or, for a coordinate whose friction has levels per direction, another Stribeck exponent or a
//   sliding viscous term, friction.hpp's law of the direction of qdot_c (PreparedLog's
//   per-direction regressors),
//   its terms filtered like the inputs (PreparedLog), and u_k taken as held over [t_k, t_k+1)
//   (InverseDynamicsOptions::zero_order_hold). Samples within Trim() of either end (filter edges)
//   are left out, and so are samples within sliding_margin of one that does not slide the same
//   way (their filtered terms would mix in static friction). For a model linear in theta (inertia,
//   viscous, Coulomb, offset) this is ordinary least squares.
//
// * Output error (kOutputError), multiple shooting. The log is cut into segments of
//   `segment_duration`; each segment has its own initial state (q, qdot) as extra unknowns,
//   started from the filtered data. The plant is simulated over each segment (RK4, `substeps`
//   per sample, the logged input held between samples) and the residual is
//   q_measured - q_simulated at every sample. Dry friction is made smooth for the gradients:
//     f = offset + tanh(qdot / smoothing_velocity) (F_c + (F_s - F_c) exp(-(qdot / v_s)^2)),
//   per direction: the two directions' sliding forces blended by w+- = (1 +- tanh(qdot / eps)) / 2.
//   Derivatives: ceres::Jet through the templated dynamics (plant.hpp).
//
// Both: a first solve gives every residual group (one per coordinate) its RMS; the final solve
// weights each group by 1 / RMS, so the weighted residuals have unit variance. The parameter
// covariance (inverse dynamics) is the inverse of the reduced information matrix times
// s^2 = sum r_w^2 / (N - p) and times the residuals' integrated autocorrelation time
// tau = 1 + 2 sum_k rho_k (summed while rho_k > 0; the largest over the coordinates): N correlated
// residuals inform like N / tau independent ones. Output error: the segment-wise sandwich
// A^-1 (sum_k g_k g_k^T) A^-1 K / (K - p) over the K segments' reduced gradients g_k, never below
// the white formula per parameter (IdentifyResult::segment_sandwich).
// Identifiability: on the Jacobian with every column scaled by its parameter's scale
// (|initial value|, else half its bound width, else 1), the information matrix of theta (the
// segments' initial states eliminated) is decomposed; the condition number is the ratio of its
// extreme eigenvalues and the relative standard deviation of its weakest direction is
// s / sqrt(lambda_min). Either above its limit is a rank-deficient problem: Identify throws
// NumericalError naming the parameters of that direction.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "pbtune/enum_names.hpp"
#include "pbtune/identify/chain_parameters.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune {

enum class IdMethod { kInverseDynamics, kOutputError };
inline constexpr EnumName<IdMethod> kIdMethodNames[] = {
    {IdMethod::kInverseDynamics, "inverse_dynamics"}, {IdMethod::kOutputError, "output_error"}};
const char* ToString(IdMethod method);
bool ParseIdMethod(const std::string& name, IdMethod& method);  // false for an unknown name

// A free parameter: id.direction +-1 for a level of one direction of motion (SetParameter's
// meaning); on a chain also the drives', the payload's and the links' inertial parameters
// (ChainHasParameter; chain_parameters.hpp).
struct FreeParameter {
  ParameterId id;
  double initial{0.0};  // the parameter's unit (Plant::ParameterUnit)
  double lower{-1e300}, upper{1e300};
  double Scale() const;  // |initial|, else (upper - lower) / 2 when finite, else 1
};

// A log in SI, uniformly sampled.
struct LogData {
  // The log's name in messages and in the result (LogFit, LogSettings); the caller fills it (the
  // log reader: the file's path). The algorithms open no file.
  std::string file;
  int n{0}, m{0};
  std::vector<double> t;  // s
  std::vector<double> q;  // n per sample
  std::vector<double> u;  // m per sample
  double dt{0.0};         // s, median sample interval
  std::size_t size() const { return t.size(); }
};

// The robust loss of inverse dynamics (on the weighted residual), by its name in configs.
enum class Loss { kNone, kHuber, kCauchy, kSoftL1 };
inline constexpr EnumName<Loss> kLossNames[] = {{Loss::kNone, "none"},
                                                {Loss::kHuber, "huber"},
                                                {Loss::kCauchy, "cauchy"},
                                                {Loss::kSoftL1, "soft_l1"}};
const char* ToString(Loss loss);
bool ParseLoss(const std::string& name, Loss& loss);  // false for an unknown name

struct InverseDynamicsOptions {
  double cutoff{0.0};  // Hz, 0 = default: sample rate / 100 (10 Hz at 1 kHz)
  int order{4};        // Butterworth order of each pass
  // Keep every k-th filtered sample; 0 = default: floor(sample rate / (4 cut-off)), 25 at the
  // defaults, so that the kept residuals are nearly uncorrelated and the covariance is honest.
  int decimation{0};
  bool filter_inputs{true};
  // The logged u_k is held over [t_k, t_k+1) (a digital controller; pbtune simulate's logs): the
  // central differences at t_k then see the input of t_k - dt/2, which is what is used.
  bool zero_order_hold{true};
  // rad/s (m/s); < 0 = default: the larger of 2% of the log's max |qdot_c| and 2 pi f_c times the
  // encoder resolution (slower, the encoder moves less than a count per filter time constant).
  double min_speed{-1.0};
  // s; a sample is used only when its coordinate slides the same way (|qdot| >= min_speed, one
  // sign) at every kept sample within +-sliding_margin of it. The filtered friction regressors
  // (and inputs) of a sample near a stop mix in samples that stick, whose friction is the static
  // one and not the sliding law: without the margin, Coulomb levels came out 1.5 % (2 standard
  // deviations) low on closed-loop logs (docs/identify.md). < 0 = default: one period of the
  // cut-off, 1 / f_c (0.1 s at 10 Hz); 0 = the sample alone.
  double sliding_margin{-1.0};
  Loss loss{Loss::kNone};  // on the weighted residual
  double loss_scale{3.0};  // in units of the residual's RMS (the weighting makes it 1)
  // Throws InvalidParameter naming the key ("cutoff", "order", ...) unless cutoff >= 0 (0 = the
  // default), 1 <= order <= 16, decimation >= 0 (0 = the default), min_speed is not NaN and
  // loss_scale is positive, each finite.
  void Validate() const;

  double CutoffFor(double sample_rate) const { return cutoff > 0.0 ? cutoff : sample_rate / 100.0; }
  double SlidingMarginFor(double sample_rate) const {
    return sliding_margin >= 0.0 ? sliding_margin : 1.0 / CutoffFor(sample_rate);
  }
  int DecimationFor(double sample_rate) const {
    if (decimation > 0) return decimation;
    // The relative 1e-9 keeps a rate computed as 1 / dt (999.99999999 Hz for 1 ms) on its integer.
    return std::max(1, static_cast<int>(std::floor(sample_rate / (4.0 * CutoffFor(sample_rate)) *
                                                   (1.0 + 1e-9))));
  }
};

struct OutputErrorOptions {
  double segment_duration{1.0};      // s
  double smoothing_velocity{0.001};  // rad/s (m/s): tanh regularisation of sign(qdot)
  // RK4 steps per sample interval; 0 = default: the fewest with h F_s / (eps M_ii) <= 1 on every
  // coordinate (the smooth friction's slope F_s / eps acts like a stiff damper; RK4 needs
  // h lambda < 2.78), F_s the larger of the nominal and initial breakaway and Coulomb levels.
  int substeps{0};
  // Start from the inverse dynamic estimate (output error has local minima far from the truth);
  // false, or when that estimate fails, from the config's initial values.
  bool start_from_inverse_dynamics{true};
  // Throws InvalidParameter naming the key unless segment_duration and smoothing_velocity are
  // positive and finite and substeps >= 0.
  void Validate() const;
};

struct IdentifiabilityOptions {
  double max_condition{1e8};     // of the scaled information matrix
  double max_relative_std{1.0};  // of its weakest direction
  // Throws InvalidParameter naming the key unless max_condition > 1 and max_relative_std > 0.
  void Validate() const;
};

// Ceres' stopping rules of every solve (the ceres::Solver::Options of the same names); a solve
// stops when any is met (CONVERGENCE) or after IdentifyConfig::max_iterations (NO_CONVERGENCE).
struct SolverOptions {
  double function_tolerance{1e-12};   // 1, |cost change| / cost
  double parameter_tolerance{1e-12};  // 1, |step| / (|parameters| + parameter_tolerance)
  double gradient_tolerance{1e-14};   // 1, max-norm of the projected gradient (scaled problem)
  // Throws InvalidParameter (key "function_tolerance", ...) unless every tolerance is positive
  // and finite.
  void Validate() const;
};

struct IdentifyConfig {
  // Labels for messages only, filled by the caller (the config loader: the config file's path and
  // the nominal plant's provenance); the algorithms open no file.
  std::string label;
  std::string plant_label;
  Plant plant;  // nominal
  IdMethod method{IdMethod::kInverseDynamics};
  std::vector<FreeParameter> free;
  InverseDynamicsOptions inverse_dynamics;
  OutputErrorOptions output_error;
  IdentifiabilityOptions identifiability;
  int max_iterations{100};  // per solve
  SolverOptions solver;
  // A solve that stops without converging (max_iterations reached, Ceres' NO_CONVERGENCE) is a
  // warning in the report; with this set it is a NumericalError (exit 3) instead.
  bool require_convergence{false};
  // s, >= 0: the force that acts at t is the logged input of t - input_delay (a controller's
  // computation and transport delay); the logs' inputs are shifted by it before either method
  // (linear interpolation between samples, the first logged value before the log starts).
  double input_delay{0.0};
  // The delay as a free parameter (either method): input_delay is its initial value, and the fit
  // keeps it within [input_delay_lower, input_delay_upper] s. The logs' inputs are then delayed
  // inside the residuals (the mean force of each sample interval, as DelayInputs), with the
  // delay's derivative: output error delays the logged inputs, inverse dynamics its filtered
  // inputs at the raw samples (PreparedLog::raw_u; filtering and the zero-order hold commute
  // with the delay), so the delay need not be a whole number of decimated samples. The estimate
  // and its standard deviation (from the parameters' covariance, like theirs) are in
  // IdentifyResult; the other parameters' standard deviations include its uncertainty.
  bool input_delay_free{false};
  double input_delay_lower{0.0}, input_delay_upper{0.0};  // s
  // Bound on the work of one residual evaluation: output error's RK4 steps over every log
  // (samples x substeps); more is an InputError that names this limit (CLI: --max-steps).
  double max_steps{2e8};
  // Throws InvalidParameter naming the key as a config names it ("inverse_dynamics.order",
  // "free.axis.coulomb", "max_iterations", ...) when a rule of the options above breaks: each
  // section's Validate, at least one free parameter, each with lower < upper and its initial
  // value within them, max_iterations >= 1, input_delay >= 0 and finite, max_steps > 0.
  void Validate() const;
};

// A log prepared for the inverse dynamic model: filtered positions, their derivatives and the
// (filtered) inputs, decimated; `first`..`last` (inclusive) are the samples away from the edges.
//
// Parallel filtering of the friction (when the inputs are filtered): u_f = filter(... + f(qdot)),
// so the friction terms are filtered too, with the filtered velocity's sign as the best estimate
// of the true one: sgn_c = filter(sign(qdot_c)), dip_c = filter(sign(qdot_c) exp(-(qdot_c/v_s)^2))
// with the nominal Stribeck velocity v_s, and f_c = offset + F_c sgn_c + (F_s - F_c) dip_c. Linear
// in the friction levels; when v_s itself is free the unfiltered law is used instead.
struct PreparedLog {
  int n{0}, m{0};
  double dt{0.0};                     // s, after decimation
  double raw_dt{0.0};                 // s, the log's
  std::vector<double> t, q, v, a, u;  // per sample: n, n, n, m entries
  std::vector<double> sgn, dip;       // per sample: n entries (filtered friction regressors)
  // Coordinates with both directions' laws (the `directional` argument of PrepareLog): sgn and dip
  // are then the positive side's, filter(1[v > 0]) and filter(1[v > 0] exp(-|v / v_s+|^delta+)),
  // and these hold the negative side's, filter(-1[v < 0]) and filter(-1[v < 0]
  // exp(-|v / v_s-|^delta-)), and the sliding viscous regressors filter(v 1[v > 0]) and
  // filter(v 1[v < 0]): f = offset + F_c+ sgn + (F_s+ - F_c+) dip + F_c- sgn_neg + (F_s- - F_c-)
  // dip_neg + d_f+ vis_pos + d_f- vis_neg. Empty when no coordinate is directional.
  std::vector<bool> directional;                           // per coordinate
  std::vector<double> sgn_neg, dip_neg, vis_pos, vis_neg;  // per sample: n entries
  bool filtered_friction{false};
  std::size_t first{0}, last{0};
  std::size_t decimation{1};  // raw samples per kept sample
  std::vector<double> raw_u;  // with keep_raw_inputs: m per RAW sample, the inputs as u above
                              // (filtered, zero-order hold), before decimation
  std::size_t size() const { return t.size(); }
};
// keep_raw_inputs: also fill raw_u (for a free input delay, which inverse dynamics applies there).
// directional (per coordinate, may be empty): the coordinates whose friction is fitted with both
// directions' laws (the directional regressors above, from the plant's levels of each side).
PreparedLog PrepareLog(const LogData& log, const InverseDynamicsOptions& options,
                       const Plant& plant, bool keep_raw_inputs = false,
                       const std::vector<bool>& directional = {});
// Samples dropped at each end: two periods of the cut-off, ceil(2 f_s / f_c).
std::size_t Trim(const LogData& log, const InverseDynamicsOptions& options);
// The minimum speed of coordinate c on a prepared log (InverseDynamicsOptions::min_speed resolved).
double MinSpeed(const PreparedLog& log, int c, const InverseDynamicsOptions& options,
                const Plant& plant);

struct LogFit {
  std::string file;
  bool validation{false};
  std::string quantity;  // "force" (inverse dynamics) or "position" (output error)
  std::string unit;
  std::size_t residuals{0};
  double relative_error{0.0};  // %, 100 ||e|| / ||y||
  double rms{0.0};             // the quantity's unit
  // The series behind the figures, one entry per residual, in the residuals' order: the
  // sample's time (s), its coordinate, the measured value y and the model's prediction, with
  // e = y - predicted (so rms = sqrt(mean(e^2))). Inverse dynamics: y the input G u after the
  // same zero-phase filter (0 on an unactuated coordinate), the prediction the model's force
  // [M qddot + h + grad V + D qdot]_c + f_c; output error: y the logged position, the prediction
  // the simulation of its segment.
  std::vector<double> t;
  std::vector<int> coordinate;
  std::vector<double> measured, predicted;
};

// A fit whose relative error 100 ||e|| / ||y|| exceeds this (%) adds a note to the result.
constexpr double kPoorFitPercent = 30.0;

// One Ceres solve of an identification: the inverse dynamic start of output error, the first
// (equal weights) and the final (weighted) pass.
struct SolveRecord {
  std::string stage;
  int iterations{0};        // Ceres' steps (successful and unsuccessful)
  bool converged{false};    // Ceres' CONVERGENCE (a tolerance reached)
  std::string termination;  // Ceres' message
};

// The settings resolved on one log (defaults turned into the values used).
struct LogSettings {
  std::string file;
  bool validation{false};
  std::size_t samples{0};
  double sample_rate{0.0};  // Hz
  double cutoff{
      0.0};  // Hz, the zero-phase low-pass (inverse dynamics; output error's segment starts)
  int order{0};
  int decimation{1};  // inverse dynamics; 1 for output error
  std::size_t edge_samples{
      0};                 // raw samples dropped at each end (inverse dynamics), 0 for output error
  std::vector<int> rows;  // coordinates whose equations are fitted (inverse dynamics)
  std::vector<double> min_speed;  // per row, the velocity unit
  double sliding_margin{0.0};     // s (inverse dynamics)
  std::vector<std::size_t>
      sliding;  // per row: residuals kept (away from the edges, decimated, |qdot| >= min_speed)
  std::size_t segments{0};  // output error
  int substeps{0};          // output error, RK4 steps per sample
  std::size_t residuals{0};
};

struct IdentifyResult {
  IdMethod method{IdMethod::kInverseDynamics};
  Plant plant;  // nominal with the estimates and their standard deviations (plant.uncertainty)
  std::vector<FreeParameter> free;
  std::vector<double> estimate, std_dev;  // per free parameter, its unit
  Eigen::MatrixXd correlation;            // p x p
  double condition{0.0};
  double sigma2{0.0};            // s^2 of the weighted residuals
  double correlation_time{1.0};  // tau, samples: the covariance is s^2 tau (J^T J)^-1
  // Output error: the covariance is the segment-wise sandwich instead (tau not used); false when
  // there are no more segments than free parameters (then s^2 tau (J^T J)^-1).
  bool segment_sandwich{false};
  std::size_t residuals{0};
  int iterations{0};        // over every solve
  std::string termination;  // Ceres' message of the final solve
  std::vector<SolveRecord> solves;
  bool converged{true};               // every solve converged
  std::vector<std::string> warnings;  // a solve that did not converge
  std::vector<LogSettings> settings;  // per estimation log, then per validation log
  double input_delay{0.0};            // s, as configured, or the estimate when fitted
  bool input_delay_fitted{false};     // IdentifyConfig::input_delay_free
  double input_delay_std{0.0};        // s, its standard deviation when fitted
  bool fitted{true};                  // false: Validate (a given plant's figures, no fit)
  std::vector<LogFit> fits;
  std::vector<std::string> notes;  // e.g. an estimate at its bound, a poor fit
  // Whether the estimates can be used as they are, and why not (like Ceres'
  // Summary::IsSolutionUsable() and message): every solve converged. A failed solve, a
  // rank-deficient problem or an invalid identified plant never make a result (they throw).
  bool usable() const { return converged; }
  std::string message;  // "converged" (or "no fit" for Validate), else the first warning
};

// The log with its inputs shifted by `delay` s (IdentifyConfig::input_delay): each sample
// interval's input is the mean over it of the logged inputs (held between samples) delayed by
// `delay`, (1 - w) u_k0 + w u_k0+1 with k - delay / dt = k0 + w; the first logged value before the
// log starts.
LogData DelayInputs(const LogData& log, double delay);

// Runs the configured method; `progress`, when given, is called after every iteration of every
// solve (on the calling thread). Throws InputError for logs that do not fit the config (too few
// samples for the free parameters) and NumericalError for a rank-deficient problem, a failed
// solve or covariance, naming the parameters involved.
// One iteration of a least-squares solve, for a progress line.
struct IdentifyIteration {
  std::string stage;    // the solve, e.g. "first pass (equal weights)"
  int iteration{0};     // Ceres' iteration number within the solve
  double cost{0.0};     // 1/2 the sum of the squared weighted residuals
  double elapsed{0.0};  // s since the solve began
};
using IdentifyProgress = std::function<void(const IdentifyIteration&)>;

IdentifyResult Identify(const IdentifyConfig& config, const std::vector<LogData>& estimation,
                        const std::vector<LogData>& validation,
                        const IdentifyProgress& progress = {});

// The figures of a given plant on the config's logs, without fitting: the input (force) error
// for inverse dynamics, the position error of the simulation from each segment's filtered
// initial state for output error; the same settings as Identify. The estimates are the plant's
// values of the free parameters, the standard deviations its standard_deviation section's (0
// where it has none). Throws InputError when the plant does not have the config's coordinates.
IdentifyResult Validate(const IdentifyConfig& config, const Plant& plant,
                        const std::vector<LogData>& estimation,
                        const std::vector<LogData>& validation);

// The size of output error's least-squares problem on `estimation` (what Ceres holds of it: one
// residual block per segment, the segments' states and theta as parameter blocks, and in its
// Jacobian p + 2n values per residual, p counting a free input delay). Identify accumulates the
// covariance one residual block at a time, so no other per-sample storage grows with the log
// than the log itself, the residuals and this Jacobian. The same segments as Identify's.
struct ProblemSize {
  std::size_t samples{0};           // over the logs
  std::size_t residual_blocks{0};   // one per segment
  std::size_t parameter_blocks{0};  // theta, and one state per segment
  std::size_t residuals{0};         // n per sample
  std::size_t jacobian_values{0};   // sum over the residual blocks of residuals x block width
  std::size_t largest_block{0};     // residuals of the largest residual block
};
ProblemSize OutputErrorProblemSize(const IdentifyConfig& config,
                                   const std::vector<LogData>& estimation);

// The value of a parameter as identify fits it (the parameter's unit): ParameterOf's, but a level
// of one direction is the friction's level of that direction (Side(dir): the plain one of a
// symmetric friction), and the viscous coefficient of one direction the total D_cc + d_f there.
template <typename T>
T ParameterValue(const PlantParams<T>& p, const ParameterId& id) {
  if (id.direction != 0) {
    const FrictionSide<T> side = p.friction[id.coordinate].Side(id.direction);
    switch (id.kind) {
      case ParamKind::kCoulomb: return side.coulomb;
      case ParamKind::kBreakaway: return side.breakaway;
      case ParamKind::kStribeckVelocity: return side.stribeck_velocity;
      case ParamKind::kViscous: return p.damping(id.coordinate, id.coordinate) + side.viscous;
      default: break;
    }
  }
  if (id.kind == ParamKind::kSpringDamping) {
    const int j = id.coordinate - p.chain.l();
    return -p.damping(p.chain.LinkIndex(j), id.coordinate);  // D_lm = -d_s
  }
  if (IsLinkInertial(id.kind)) return LinkParameterValue(p.chain, id);  // without the payload
  PlantParams<T> copy = p;
  return ParameterOf(copy, id);
}

// Sets a parameter to `value` (ParameterValue's meaning). A parameter of both directions sets
// both of an asymmetric friction; a level of one direction makes the friction asymmetric first
// (its negative side a copy of the positive one); the viscous coefficient of one direction sets
// friction's d_f of that direction to value - D_cc (D is left alone: the split between D and d_f
// is the caller's, see SplitViscous).
template <typename T>
void SetParameter(PlantParams<T>& p, const ParameterId& id, const T& value) {
  if (id.kind == ParamKind::kSpringDamping) {
    // D_ll = d_l + d_s, D_mm = d_m + d_s, D_lm = D_ml = -d_s (plant.hpp): the spring's part moved.
    const int m = id.coordinate, l = p.chain.LinkIndex(m - p.chain.l());
    const T change = value + p.damping(l, m);
    p.damping(l, l) += change, p.damping(m, m) += change;
    p.damping(l, m) = p.damping(m, l) = -value;
    return;
  }
  if (IsLinkInertial(id.kind)) {
    SetLinkParameter(p.chain, id, value);  // chain_parameters.hpp
    return;
  }
  if (id.kind == ParamKind::kPayloadMass || id.kind == ParamKind::kPayloadComX ||
      id.kind == ParamKind::kPayloadComY || id.kind == ParamKind::kPayloadComZ) {
    // The tip body holds the payload: take the old point mass out, put the new one in.
    ChainBody<T>& tip = p.chain.chain.bodies.back();
    AddPointMass(tip, T(-p.chain.payload_mass), p.chain.payload_com);
    ParameterOf(p, id) = value;
    AddPointMass(tip, p.chain.payload_mass, p.chain.payload_com);
    return;
  }
  const bool friction_level = id.kind == ParamKind::kCoulomb || id.kind == ParamKind::kBreakaway ||
                              id.kind == ParamKind::kStribeckVelocity ||
                              (id.kind == ParamKind::kViscous && id.direction != 0);
  if (!friction_level) {
    ParameterOf(p, id) = value;
    return;
  }
  DryFriction<T>& f = p.friction[id.coordinate];
  if (id.direction != 0 && !f.asymmetric) {
    f.negative = f.Side(1);
    f.asymmetric = true;
  }
  if (id.kind == ParamKind::kViscous) {
    ParameterOf(p, id) = value - p.damping(id.coordinate, id.coordinate);
    return;
  }
  if (id.direction == 0 && f.asymmetric) {
    ParameterOf(p, ParameterId{id.coordinate, id.kind, -1}) = value;
  }
  ParameterOf(p, id) = value;
}

// The model with the free parameters set to theta (the plant's values elsewhere).
template <typename T>
PlantParams<T> WithParameters(const PlantParams<double>& nominal,
                              const std::vector<FreeParameter>& free, const T* theta) {
  PlantParams<T> p = nominal.template Cast<T>();
  // The springs' damping first: it moves D's diagonal, which a free viscous term then sets.
  for (std::size_t j = 0; j < free.size(); ++j) {
    if (free[j].id.kind == ParamKind::kSpringDamping) SetParameter(p, free[j].id, theta[j]);
  }
  for (std::size_t j = 0; j < free.size(); ++j) {
    if (free[j].id.kind != ParamKind::kSpringDamping) SetParameter(p, free[j].id, theta[j]);
  }
  return p;
}

// A plant whose friction of some coordinate has a viscous term of its own per direction d_f^+-:
// the smaller direction's total moved into D's diagonal and only the excess left in d_f, so that
// D holds the symmetric part (what Corollary 1 reads); the totals D_cc + d_f^+- are unchanged.
void SplitViscous(PlantParams<double>& p, int coordinate);

}  // namespace pbtune
