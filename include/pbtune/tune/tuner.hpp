// The gain search (NLopt). Design vector y: the free variables on a log scale (alpha as
// log(alpha - 1)). Constraints, all as g(y) <= 0 (verify's checks, verify.hpp, with margins):
//   corollary1  log((1 + margin) / (R_c,i D_a,i))            per joint, diagonal D (linear in y)
//   C1          -lambda_min(S) / max_i D_ii < 0, S = D - (1 + margin) G diag(1/R_c) G^T, when D
//               is not diagonal (a flexible joint's spring damping couples link and motor).
//               S is the Schur complement of the R_c / (1 + margin) block of [[D, G], [G^T,
//               R_c / (1 + margin)]], so S > 0 iff that matrix is positive definite: C1 (Theorem
//               1) with R_c shrunk by 1 + margin, and for a diagonal D exactly Corollary 1's
//               R_c,i >= (1 + margin) / D_a,i. lambda_min(S) is in N m s/rad (N s/m).
//   input_bound log((K_P a1 + K_I a2 + |u*_i|) / U_max)       per joint, saturated law; |u*_i| the
//               largest static compensation over the scenarios' targets and set points (0
//               without gravity_compensation): (32) with the room u* takes
//   linearised_lag log(K_I a2 b2 / (K_P a1 b1)) < 0           per joint, saturated law
//   C2 <scenario> (bound - lambda_min(H)) / max|H| < 0         per target of a chain plant (lag
//               laws): H = Hess_{(q, x_c)} H_d(xi*) = blkdiag(Hess V(q*), 0) + the law's Hessian
//               [[G (K~_P + K~_I) G^T, -G K~_I], [-K~_I G^T, K~_I]] (K~ = K for (22), (34) for
//               (30); the linear term of u* has none, control/compensation.hpp). bound = 1e-6 (1 +
//               |V(q*)|) + 1e-8 max|H| (N m/rad) is ten times the error verify's central
//               differences allow, so that verify resolves the minimum. Hess V(q*) (gravity plus
//               springs) by central differences of the analytic grad V, once per target.
//               The 2DSFJ's and the single axis' V are convex (springs, a linear load): there H
//               is positive definite for every positive gain and no C2 constraint is added.
//   C3          -lambda_min(diag(s) - B) / k_g_bar < 0      lag (22) on a chain whose gravity has
//               curvature (k_g_bar > 0): verify's C3 condition, ConvexityMargin of
//               model/gravity_bound.hpp with k = K_P (s = K_P on a rigid joint, K K_P/(K + K_P) on
//               a flexible one, B the proven bound on gravity's Hessian), the same quantity and
//               margin (> 0) verify prints; it makes H_d's minimum at xi* global for every target.
//               No C3 constraint for the saturated lag (30): verify makes only C2's local
//               statement there (phi_1'' -> 0 for large errors, so W is not convex where
//               gravity's Hessian is negative) and reports C3 as SKIP; Notes() says so.
//   loop_stability <scenario>  (rho - 1 + 1e-10) f_s < 0       per target, when the scenarios run
//               the sampled controller: verify's loop_stability (sim/loop_stability.hpp), rho the
//               spectral radius of the loop linearised at xi* with the zero-order hold at the
//               spec's sample rate f_s (Hz) on the nominal plant; quantity 1 - rho > 1e-10. The
//               value is about minus the slowest mode's decay rate (1/s). The plant's part is
//               linearised once per target (it does not depend on the gains).
//   requirements   metric / bound - 1                         per requirement
// Stage 1 (global): NLopt GN_ISRES over the bounds for global_fraction of the evaluations.
// Stage 2 (local): NLopt LN_COBYLA from the best distinct feasible points of stage 1 in turn
// (up to 8, best first), while evaluations remain.
// Only designs that satisfy every constraint (checked by pbtune, not trusted to NLopt) can be
// returned.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pbtune/model/gravity_bound.hpp"
#include "pbtune/sim/linearise.hpp"
#include "pbtune/tune/cost.hpp"
#include "pbtune/tune/tune_spec.hpp"

namespace pbtune {

struct Constraint {
  std::string name;   // "corollary1 motor1", ...
  double value{0.0};  // g, <= 0 holds (< 0 for the strict ones)
  bool strict{false};
  // The same condition in physical terms: quantity `relation` bound, in `unit`.
  double quantity{0.0};
  std::string relation;
  double bound{0.0};
  std::string unit;
  bool holds() const { return strict ? value < 0.0 : value <= 0.0; }
};

// Maps design vectors to controllers and evaluates the analytic constraints.
class DesignSpace {
 public:
  explicit DesignSpace(const TuneSpec& spec);
  int size() const { return static_cast<int>(free_.size()); }
  std::vector<double> Lower() const;
  std::vector<double> Upper() const;
  std::vector<double> Initial() const;
  // Physical value of every variable (fixed ones included), in spec order.
  std::vector<double> Values(const std::vector<double>& y) const;
  Controller ToController(const std::vector<double>& y) const;
  // The analytic constraints of a controller (requirements are the evaluator's).
  std::vector<Constraint> Constraints(const Controller& c) const;
  const std::vector<DesignVariable>& variables() const { return spec_.variables; }
  // The largest |u*_i| over the scenarios' targets (N m or N), zeros without compensation.
  const Vec& CompensationRoom() const { return room_; }
  // What the constraints leave out and why (the saturated lag's C3), one sentence each.
  const std::vector<std::string>& Notes() const { return notes_; }

 private:
  // A target at which C2's Hessian is constrained (chain plants).
  struct Curvature {
    std::string name;  // "C2 <scenario>" (with the set point's number when there are several)
    Mat hess_v;        // Hess V(q*), n x n, N m/rad
    double energy{0};  // V(q*), J
  };
  // A target at which the sampled loop's stability is constrained.
  struct SampledLoop {
    std::string name;  // "loop_stability <scenario>" (with the set point's number)
    StateSpace plant;  // LoopPlantAt: linearised at xi*, zero-order hold
  };
  // The loop_stability constraints (last in Constraints()).
  void AppendLoopStability(const Controller& c, std::vector<Constraint>& out) const;
  const TuneSpec& spec_;
  std::vector<int> free_;  // indices into spec.variables
  Vec room_;
  std::vector<Curvature> curvature_;
  std::vector<SampledLoop> loops_;
  std::optional<GravityBound> c3_;  // the lag (22) on a chain with k_g_bar > 0
  std::vector<std::string> notes_;
};

struct TuneProgress {
  int evaluations{0};
  int budget{0};
  const char* stage{"global"};
  bool feasible_found{false};
  double best_cost{0.0};  // best feasible cost so far
  double violation{0.0};  // largest constraint value of the last design (<= 0 feasible)
  double elapsed{0.0};    // s
};

struct EvaluationRecord {
  int index{0};
  const char* stage{"global"};
  std::vector<double> values;  // physical design values, spec order
  bool ok{true};
  double cost{0.0};
  std::vector<Constraint> constraints;  // analytic ones, then requirements
  bool feasible{false};
};

struct TuneCallbacks {
  std::function<void(const TuneProgress&)> progress;    // after every evaluation
  std::function<void(const EvaluationRecord&)> record;  // every evaluation (the --log file)
  // When set and it becomes true (a signal handler's flag), the search stops before its next
  // evaluation and returns kInterrupted with the best feasible design so far.
  const std::atomic<bool>* stop{nullptr};
};

// kInterrupted: `stop` ended the search; `controller` etc. hold the best feasible design so far
// when `feasible_found`.
enum class TuneStatus { kOk, kInfeasible, kInterrupted };

struct TuneResult {
  TuneStatus status{TuneStatus::kInfeasible};
  std::string message;
  Controller controller;       // the best feasible design
  std::vector<double> values;  // its physical design values, spec order
  Evaluation evaluation;       // its cost and breakdown
  std::vector<Constraint> constraints;
  int evaluations{0};
  int global_evaluations{0};
  double elapsed{0.0};             // s
  std::string algorithm;           // "GN_ISRES + LN_COBYLA"
  bool feasible_found{false};      // controller ... constraints hold a feasible design
  std::vector<std::string> notes;  // DesignSpace::Notes(): constraints that do not apply, why
  bool usable() const { return status == TuneStatus::kOk; }
};

// An exception thrown inside the search (by an evaluation or a callback) stops NLopt at once
// (force_stop) and is rethrown from Tune with its type and message; NLopt never swallows it.
TuneResult Tune(const TuneSpec& spec, const TuneCallbacks& callbacks = {});

}  // namespace pbtune
