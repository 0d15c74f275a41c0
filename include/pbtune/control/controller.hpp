// Position-feedback controllers: the lag and saturated lag compensators (paper eqs. (10)-(11),
// Theorems 2 and 3) and the PID baseline of the paper's Experiment 2. A controller maps the
// measured actuated error e = q_a,measured - q_a* and its own state x_c to an input u (SI
// force); it never sees velocities. The simulator owns time, sampling and integration; a
// controller owns its law.
//
// Lag compensator, Theorem 2, eq. (22), (25), D~ = R_c:
//   u      = -K_P e - K_I (x_c - e)
//   xdot_c = -R_c K_I (x_c - e)
//   Hbar   = 1/2 ||e||^2_{K_P} + 1/2 ||x_c - e||^2_{K_I}
// Per joint U_i(s) = -G_i(s) E_i(s), G_i(s) = K_i (T_i s + 1) / (alpha_i T_i s + 1)  (24), with
//   K_P = K,  K_I = (alpha - 1)/alpha K,  R_c = 1 / ((alpha - 1) T K)                  (29).
//
// Saturated lag compensator, Theorem 3, eq. (30)-(33):
//   u_i      = -K_P,i a1_i tanh(b1_i e_i) - K_I,i a2_i tanh(b2_i (x_c,i - e_i))
//   xdot_c,i = -R_c,i K_I,i a2_i tanh(b2_i (x_c,i - e_i))
//   Hbar     = sum_i K_P,i a1_i/b1_i log cosh(b1_i e_i) + K_I,i a2_i/b2_i log cosh(b2_i (x_c,i -
//   e_i)) |u_i| <= K_P,i a1_i + K_I,i a2_i                                                    (32)
//   linearisation (34): K~_P = K_P a1 b1, K~_I = K_I a2 b2, same R_c.
//   tanh, sinh and asinh are pbtune's own (src/control/law_math.h, within 3 ulp), the text the
//   C export carries: the exported law is this one to the bit, whatever the target's libm.
//
// Static compensation (control/compensation.hpp): with gravity_compensation every law's u gets the
// constant u* = grad_{q_a} V(q*) added before the clamp; Output below is the law without it.
//
// PID baseline (Experiment 2): u = sat(-G_P e - G_D d/dt e - G_I int e dt), the derivative
// through a first-order filter w' = w_c (e - w), d/dt e ~ w_c (e - w) with cut-off w_c (rad/s),
// w(0) = e(0) (no derivative kick). Integrator: plain (the paper's), or with anti-windup by
// clamping (conditional integration) or back-calculation with tracking time T_t:
//   int' = e - g (sat(u) - u),  g = 1 / (G_I T_t)  (0 when G_I = 0).
// With gravity_compensation the input is u = sat(u* + v), v the PID's output, and the
// anti-windup acts on that saturation: back-calculation int' = e - g (sat(u* + v) - (u* + v)),
// clamping stops while u* + v is beyond the limit and integration pushes deeper. u* is given to
// Derivative and Advance (and SampledController::SetCompensation) by who knows the target: with
// u* exact the integral rests at 0 (the feedforward holds the potential, e = 0 needs no v).
// State layout: [integral (m), filter (m)].
//
// Units: e in rad (m), u in N m (N); K, K_P, K_I, G_P in N m/rad; T in s; alpha, a_l
// dimensionless; b_l in 1/rad; R_c in rad/(N m s); G_D in N m s/rad; G_I in N m/(rad s).
#pragma once

#include <Eigen/Core>
#include <string>

#include "pbtune/enum_names.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune {

enum class ControllerType { kLag, kSaturatedLag, kPid };
enum class AntiWindup { kNone, kClamping, kBackCalculation };

// The names of the families and anti-windup modes in files and messages (enum_names.hpp).
inline constexpr EnumName<ControllerType> kControllerTypeNames[] = {
    {ControllerType::kLag, "lag"},
    {ControllerType::kSaturatedLag, "saturated_lag"},
    {ControllerType::kPid, "pid"}};
inline constexpr EnumName<AntiWindup> kAntiWindupNames[] = {
    {AntiWindup::kNone, "none"},
    {AntiWindup::kClamping, "clamping"},
    {AntiWindup::kBackCalculation, "back_calculation"}};
const char* ToString(ControllerType type);
const char* ToString(AntiWindup mode);
// The value of a name in the table above; false for an unknown name.
bool ParseControllerType(const std::string& name, ControllerType& type);
bool ParseAntiWindup(const std::string& name, AntiWindup& mode);

// Per-joint frequency-domain gains of (24).
struct LagShape {
  Vec K;      // N m/rad, DC gain
  Vec T;      // s, zero at -1/T
  Vec alpha;  // > 1 for a lag; pole at -1/(alpha T)
};
// Per-joint gains of (22).
struct LagGains {
  Vec K_P;  // N m/rad
  Vec K_I;  // N m/rad
  Vec R_c;  // rad/(N m s)
};
// (29): shape -> gains. Throws InvalidParameter (keys K, T, alpha) unless K, T > 0, alpha > 1.
LagGains GainsFromShape(const LagShape& shape);
// (24): gains -> shape. Throws InvalidParameter (keys K_P, K_I, R_c) unless all > 0, K_P > K_I.
LagShape ShapeFromGains(const LagGains& gains);
// The same maps without the checks, for reporting on gains that break them (`verify`): the
// results may be negative or infinite (alpha = 1 gives R_c = inf).
LagGains GainsFromShapeUnchecked(const LagShape& shape);
LagShape ShapeFromGainsUnchecked(const LagGains& gains);

struct Controller {
  // RK4 pieces of Advance where no closed form exists (PID with anti-windup).
  static constexpr int kAdvanceSubsteps = 4;
  ControllerType type{ControllerType::kLag};
  // Lag and saturated lag.
  LagGains lag;
  Vec alpha_1, alpha_2, beta_1, beta_2;  // saturated lag only
  // PID.
  Vec G_P, G_D, G_I;      // N m/rad, N m s/rad, N m/(rad s)
  Vec derivative_cutoff;  // rad/s
  AntiWindup anti_windup{AntiWindup::kNone};
  Vec tracking_time;  // s, back-calculation T_t
  Vec limit;          // N m, the saturation the PID knows about (actuator limit)
  // u = u* + (the law's output) with u* = grad_{q_a} V(q*) of the target in force, computed from
  // the plant (control/compensation.hpp: the extended Hbar and why); off: u* = 0, the law alone.
  bool gravity_compensation{false};

  int m() const;
  int StateSize() const { return type == ControllerType::kPid ? 2 * m() : m(); }
  bool IsPassive() const { return type != ControllerType::kPid; }

  // Initial controller state for the initial measured error e0 (x_c = 0 for the lag laws,
  // as at xi*; PID integral 0, filter at e0).
  Vec InitialState(const Vec& e0) const;
  // u (before the actuator clamp) for state xc and measured error e. Hot path: no allocation.
  void Output(const double* xc, const double* e, double* u) const;
  // xdot_c for state xc and measured error e; u_star (m entries, or null for none) is the
  // compensation the input adds, which the PID's anti-windup tests with v (see above).
  void Derivative(const double* xc, const double* e, double* xc_dot,
                  const double* u_star = nullptr) const;
  // The state after dt seconds with the error held at e (zero-order hold on the measurement):
  // the exact solution where one exists (lag: x_c - e decays as exp(-R_c K_I dt); saturated lag:
  // sinh(b2 (x_c - e)) decays as exp(-R_c K_I a2 b2 dt); PID without anti-windup: integral + e dt,
  // filter toward e as exp(-w_c dt)), otherwise RK4 over `substeps` pieces. This is the
  // discretisation a sampled implementation of the law runs.
  // u_star as Derivative.
  void Advance(double* xc, const double* e, double dt, int substeps = kAdvanceSubsteps,
               const double* u_star = nullptr) const;
  // Hbar(e, x_c) of (22) / (30), J. Only for the passive laws.
  double Storage(const double* xc, const double* e) const;

  // The input bound (32) K_P a1 + K_I a2 per joint (saturated lag), N m.
  Vec SaturationBound() const;
  // Linearised gains (34) of the saturated law (the plain gains for the lag law).
  LagGains Linearised() const;

  // Throws InvalidParameter naming the joint and the rule.
  void Validate() const;

 private:
  // Advance's RK4 for the PID with back-calculation, in the exported C's operation order.
  void AdvanceBackCalculation(double* xc, const double* e, double dt, int substeps,
                              const double* u_star) const;
};

// The law as a sampled implementation runs it at a fixed period dt (the simulator's sampled
// mode, once per sample): Controller::Output and Controller::Advance(xc, e, dt), with what depends
// on dt alone (the decay factors of the exact update) computed once, and the saturated law's
// tanh(b1 e) reused while the quantised error of a joint is unchanged, and the expm1 of
// z = b2 (x_c - e) that Output computes for tanh(z) reused by the update of the same x_c and e
// (Advance, its sinh(z)). The gains are read from the object's arrays, not the Controller's
// vectors. The results are bit for bit the Controller's (tested). Keeps a reference to the
// controller; not thread-safe (one per run).
class SampledController {
 public:
  SampledController(const Controller& controller, double dt);
  void Output(const double* xc, const double* e, double* u);
  void Advance(double* xc, const double* e);
  // The compensation u* the input adds (m entries; null: none), which a PID's anti-windup tests
  // with its output (Controller::Advance's u_star); kept until the next call.
  void SetCompensation(const double* u_star);

 private:
  const Controller& c_;
  double dt_;
  int m_;
  bool exact_{true};  // a closed-form update exists (all but the PID with anti-windup)
  double decay_[2 * kMaxDof] = {};
  double gain_[kMaxDof] = {};  // lag: -K_P, K_I; saturated law: -K_P a1, K_I a2
  double gain_i_[kMaxDof] = {};
  double beta_1_[kMaxDof] = {}, beta_2_[kMaxDof] = {};  // saturated law, 1/rad
  // The z = b2 (x_c - e) of the last Output and its expm1(|z|) (NaN: none yet).
  double z_seen_[kMaxDof];
  double expm1_z_[kMaxDof] = {};
  double e_seen_[kMaxDof] = {};  // the error of the cached tanh(b1 e)
  double tanh_e_[kMaxDof] = {};
  bool cached_[kMaxDof] = {};
  bool compensated_{false};
  double u_star_[kMaxDof] = {};
};

Controller MakeLag(const LagGains& gains);
Controller MakeSaturatedLag(const LagGains& gains, const Vec& alpha_1, const Vec& alpha_2,
                            const Vec& beta_1, const Vec& beta_2);
Controller MakePid(const Vec& G_P, const Vec& G_D, const Vec& G_I, const Vec& cutoff,
                   const Vec& limit, AntiWindup mode = AntiWindup::kNone);

}  // namespace pbtune
