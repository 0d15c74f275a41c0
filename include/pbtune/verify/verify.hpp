// The theory's conditions for a controller on a plant, check by check, each with a margin.
//
// Notation (paper eqs. (1)-(11)): xi = (q, p, x_c), xi* = (q*, 0, 0), e = q_a - q_a*,
// H_d = H + Hbar. "Constant forces" are the plant's load_force and dry-friction offsets: the
// theory's model (1) has none, but each is the gradient of a linear potential, so they enter
// V_f(q) = V(q) + sum_i offset_i q_i (the single axis' V already holds -load_force q).
// With Controller::gravity_compensation the law adds u* = grad_{q_a} V(q*) of each target
// (control/compensation.hpp: the extended Hbar' = Hbar - u*^T e, its C2 condition and why), and
// every check below is of H_d = H + Hbar'; friction offsets stay uncompensated constant forces.
//
// Per actuated joint (lag and saturated lag):
//   positive        K_P, K_I, R_c > 0 (saturated: also alpha_1, alpha_2, beta_1, beta_2 > 0)
//   lag             alpha = K_P/(K_P - K_I) > 1, i.e. K_P > K_I                      (Theorem 2)
//   corollary1      R_c,i > 1/D_a,i, for a diagonal D (else skipped: C1 is the test) (Corollary 1)
//   input_bound     K_P alpha_1 + K_I alpha_2 <= U_max (saturated law); with compensation
//                   K_P alpha_1 + K_I alpha_2 + |u*_i| <= U_max, the largest |u*_i| of the targets
//                   (32)
//   linearised_lag  K_P alpha_1 beta_1 - K_I alpha_2 beta_2 > 0  (saturated law)           (34)
// For the closed loop:
//   C1              lambda_min([[D, G], [G^T, R_c]]) > 0 (Theorem 1) for the plant's whole D
//                   (any symmetric D, off-diagonal couplings and unactuated rows included; the
//                   Cholesky factorisation decides): equivalently (Schur complement in x_c)
//                   D - G diag(1/R_c) G^T > 0, i.e. D_uu > 0, and the actuated block D_aa -
//                   diag(1/R_c) larger than the couplings D_au D_uu^{-1} D_ua; Corollary 1's
//                   per-joint form is its special case for a diagonal D. A link without damping
//                   (D_uu singular) fails it whatever R_c. u* does not enter (the linear term
//                   dissipates nothing).
//   assignable      per target: |grad_{q_u} V_f(q*)| <= 1e-9 (force unit): q* is in the set (5).
//                   A target given in full (q*, n entries) is checked as given; one given as
//                   q_a* (m entries) gets q_u* from the family's solution of (5) (2DSFJ:
//                   q_u* = q_a*), which a link's constant force moves off the set.
//   C2              per target, an isolated minimum of H_d at xi*: (a) |grad H_d(xi*)| <= 1e-9
//                   (it is grad V_f(q*) - G u*: Hbar has zero gradient at e = 0, x_c = 0); when
//                   it fails, the line gives the offset the loop holds instead (the critical point
//                   of H_d, by Newton's method) and its cause, and without compensation the u*
//                   each joint needs ("u* = ... N m is needed at motor1; the law supplies 0");
//                   (b) lambda_min(Hess H_d(xi*)) > 0, Hess V(q*) included (gravity's negative
//                   stiffness: below it the line names the stiffness and xi* is a saddle)
//                   (central second differences, step 1e-4; below their error bound, 1e-7 (1 +
//                   |H_d(xi*)|) + 1e-9 max|Hess|, it counts as 0). (a) and (b) make xi* a strict,
//                   hence isolated, local minimum.
//   C3              per target, (16) by the argument of the paper's Corollary 1: where
//                   Hdot_d = 0 under C1, p = 0 and grad_{x_c} H_d = 0 (x_c = e), and pdot = 0
//                   leaves grad W(q) = 0 for W(q) = V_f(q) + phi_1(q_a - q_a*) (phi_1 = 1/2
//                   ||e||^2_{K_P} for (22), the log cosh term of (30)). For pbtune's families
//                   W is strictly convex (V_f quadratic with K_s > 0, or linear; phi_1 strictly
//                   convex iff K_P > 0, and alpha_1 beta_1 > 0 for (30)), so it has at most one
//                   critical point: C3 holds if W is strictly convex and that point is q* (the
//                   margin is its distance from q*); it fails when the point is elsewhere (the
//                   invariant set is not xi*) and is not established when W is not convex. With
//                   u*, W = V_f - u*^T e + phi_1: the linear term keeps the convexity. A chain
//                   with gravity's curvature (model/gravity_bound.hpp's k_g_bar > 0; else V is
//                   convex as the families'): for the lag (22) W is strictly convex on the whole
//                   space when ConvexityMargin(K_P) = lambda_min(diag(s) - B) > 0 (s = K_P rigid,
//                   K K_P/(K + K_P) flexible), then as above and xi* is the global minimum of
//                   H_d; at margin <= 0 the line fails with it (not established). For the
//                   saturated lag (30) it is skipped: phi_1'' -> 0, only C2's local statement
//                   is made; the line gives the same margin for K~_P = K_P a1 b1. C2 (b)'s line
//                   gives k_g_bar and the largest ||Hess V_g|| of 10 000 sampled poses.
//   input_regime    per scenario, whether the input stays exactly (11) (no clamp acts), which
//                   Theorems 1-2 assume. Lag: with C1 and V_f(q) >= V_f(q*), H_d(t) <= c along
//                   the ideal loop and |u_i| <= sqrt(2 c (K_P,i + K_I,i)), so every state with
//                   H_d <= c_max = min_i U_max,i^2 / (2 (K_P,i + K_I,i)) keeps u inside the
//                   limits, on the continuous ideal loop (a sufficient condition); with u*,
//                   c_max = min_i (U_max,i - |u*_i|)^2 / (2 (K_P,i + K_I,i)) (V convex, so that
//                   V(q) - u*^T e >= V(q*)). A chain whose gravity has curvature (k_g_bar > 0):
//                   K_P,i / (1 - theta) + K_I,i for K_P,i + K_I,i, theta the least fraction of
//                   K_P with lambda_min(diag(s) - B) > 0 for s from theta K_P (then V - u*^T e +
//                   theta/2 ||e||^2_{K_P} >= V(q*), src/verify/verify_regime.cpp); skipped where
//                   theta = 1 fails (C3's condition) and for a set-point change. c is H_d at
//                   the start (a clamp only lowers it); at a set-point change by delta, c grows
//                   to (sqrt(c) + sqrt(1/2 sum (K_P + K_I) delta^2))^2. PID: the peak commanded
//                   |u| / U_max of the scenario simulated (every sample recorded) without limits
//                   and friction. The saturated law is bounded by construction ((32),
//                   input_bound). Skipped without actuator limits.
//   loop_stability  the closed loop linearised at xi* (without dry friction and quantisation,
//                   which are not differentiable) as the simulator runs it: sampled at the
//                   controller rate with the input held (zero-order hold: the plant's exact
//                   discretisation, the controller's Advance): 1 - spectral radius > 1e-10 (closer
//                   is marginal within the precision of the controller's central-difference
//                   Jacobians; the plant's are automatic derivatives, linearise.hpp); in
//                   continuous mode -max Re(eigenvalue) > 1e-10. Every family; a controller state
//                   that reaches neither u nor another state (a PID's integral, G_I = 0) is left
//                   out.
//   equilibrium     PID, per target: the static balance without dry friction (links at rest,
//                   e_i = 0 where G_I,i > 0, else grad_{q_a,i} V_f - u*_i = -G_P,i e_i) is q*.
//   energy_decrease a falsification test, not a proof: on the ideal model (continuous RK4, no
//                   dry friction, no clamp), a step to each target and seeded random initial
//                   states; H_d never rises above its running minimum by more than
//                   tol = energy_rel_tolerance * max_t |H_d| + 1e-12 J.
// PID: positive (G >= 0, cut-off > 0), derivative_filter (cut-off below the Nyquist frequency
// pi f_s), assignable, equilibrium, input_regime, loop_stability; energy_decrease is skipped.
#pragma once

#include <string>
#include <vector>

#include "pbtune/control/controller.hpp"
#include "pbtune/enum_names.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {

struct VerifyOptions {
  int random_states{5};               // random initial states of energy_decrease (0 ... 10000)
  unsigned seed{1};                   // their seed
  double duration{5.0};               // s, length of each energy_decrease run
  double energy_rel_tolerance{1e-9};  // tolerance on H_d rises, relative to max |H_d| of a run
  SimMode mode{SimMode::kSampled};    // the loop the design runs in (loop_stability, PID runs)
  double sample_rate{1000.0};         // Hz, the controller rate in sampled mode
  // Chain plants: poses sampled (seed 1) for the largest ||Hess V_g|| C2's line prints beside the
  // proven bound k_g_bar (0 ... 1000000; 0: none sampled). It decides no check.
  int gravity_poses{10000};

  // Throws InvalidParameter (keys random_states, duration, energy_rel_tolerance, sample_rate,
  // gravity_poses).
  void Validate() const;
};

enum class CheckStatus { kPass, kFail, kSkipped };
// The statuses' names in verify's table, JSON and report (enum_names.hpp); written, never read.
inline constexpr EnumName<CheckStatus> kCheckStatusNames[] = {
    {CheckStatus::kPass, "PASS"}, {CheckStatus::kFail, "FAIL"}, {CheckStatus::kSkipped, "SKIP"}};
const char* ToString(CheckStatus status);

// Every check id verify reports, in report order (the names `expected_failures` may use).
const std::vector<std::string>& CheckIds();

struct Check {
  std::string id;        // corollary1, input_bound, ...
  std::string joint;     // coordinate name, "all", or a scenario / target
  std::string quantity;  // what is compared, e.g. "R_c"
  double value{0.0};
  std::string relation;    // ">", ">=", "<", "<="
  std::string bound_name;  // what the bound is, e.g. "1/D_a"; empty for a plain number
  double bound{0.0};
  double margin{0.0};  // value - bound for > and >=, bound - value for < and <=: > 0 holds
  std::string unit;    // of value, bound and margin
  CheckStatus status{CheckStatus::kPass};
  std::string note;  // how it was computed, why skipped, or what a failure means
};

struct VerifyReport {
  std::vector<Check> checks;
  bool passed() const;  // no check failed
  int failures() const;
};

// A point at which C2, C3 and assignable are evaluated.
struct VerifyTarget {
  Vec q_a;  // q_a*, m entries
  Vec q;    // q* as the user gave it (n entries), or empty: q_u* from the family's (5)
};

// Runs every check that applies. `targets` (at least one) are where C2, C3 and assignable are
// evaluated; `scenarios` are the runs the design is meant for (input_regime), each valid for
// the plant. Gains that break a rule are reported, not thrown on (GainRules::kReport).
VerifyReport Verify(const Plant& plant, const Controller& controller,
                    const std::vector<VerifyTarget>& targets,
                    const std::vector<Scenario>& scenarios, const VerifyOptions& options);
// The same with q_a* targets, each also a step from rest at q = 0.
VerifyReport Verify(const Plant& plant, const Controller& controller,
                    const std::vector<Vec>& targets, const VerifyOptions& options);

}  // namespace pbtune
