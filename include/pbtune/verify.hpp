// The theory's conditions for a controller on a plant, check by check (issue: `pbtune verify`).
//
// Per actuated joint i (lag and saturated lag):
//   positive      K_P, K_I, R_c > 0 (saturated: also alpha_1, alpha_2, beta_1, beta_2 > 0)
//   lag           alpha_i > 1, i.e. K_P,i > K_I,i                                (Theorem 2)
//   corollary1    R_c,i > 1 / D_a,i, for a diagonal D                               (Corollary 1)
//   input_bound   K_P,i alpha_1,i + K_I,i alpha_2,i <= U_max,i  (saturated)            (32)
//   linearised_lag K_P alpha_1 beta_1 - K_I alpha_2 beta_2 > 0  (saturated)            (34)
// For the closed loop:
//   C1            lambda_min([[D, G], [G^T, R_c]]) > 0 (any D; Cholesky)            (Theorem 1)
//   C2            lambda_min(Hess H_d at xi* = (q*, 0, 0)) > 0: an isolated minimum, per target
//   assignable    |grad_{q_u} V(q*)| = 0: the target is an assignable equilibrium (5)
//   energy_certificate  on the ideal model (no dry friction, continuous controller, no clamp),
//                 from a step to each target and from seeded random initial states, H_d never
//                 rises above its running minimum by more than tol = rel_tol H_d(0) + 1e-12 J
// PID: positive (G_P, G_D, G_I >= 0, cut-off > 0), derivative_filter (cut-off below the
// Nyquist frequency pi f_s of the sampled loop), and energy_certificate reported as skipped:
// no passivity certificate exists for a PID.
#pragma once

#include <string>
#include <vector>

#include "pbtune/controller.hpp"
#include "pbtune/plant.hpp"

namespace pbtune {

struct VerifyOptions {
  int random_states{5};              // random initial states of the energy certificate
  unsigned seed{1};                  // their seed
  double duration{5.0};              // s, length of each certificate run
  double energy_rel_tolerance{1e-9}; // tolerance on H_d rises, relative to H_d(0)
  double sample_rate{1000.0};        // Hz, the loop rate the PID's filter must respect
};

enum class CheckStatus { kPass, kFail, kSkipped };
const char* ToString(CheckStatus status);

struct Check {
  std::string id;        // corollary1, input_bound, ...
  std::string joint;     // coordinate name, or "all"
  std::string quantity;  // what is compared, e.g. "R_c"
  double value{0.0};
  std::string relation;  // ">", ">=", "<="
  double bound{0.0};
  double margin{0.0};    // value - bound for > and >=, bound - value for <=: positive holds
  std::string unit;      // of value, bound and margin
  CheckStatus status{CheckStatus::kPass};
  std::string note;      // why skipped, or where a simulation failed
};

struct VerifyReport {
  std::vector<Check> checks;
  bool passed() const;  // no check failed
  int failures() const;
};

// Runs every check that applies to `controller`. `targets` are the q_a* at which C2, the
// assignable-equilibrium check and the certificate are evaluated (at least one). Gains that
// break a rule are reported, not thrown on; the controller may come from GainRules::kReport.
VerifyReport Verify(const Plant& plant, const Controller& controller, const std::vector<Vec>& targets,
                    const VerifyOptions& options);

}  // namespace pbtune
