#include "verify_internal.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/control/compensation.hpp"
#include "pbtune/error.hpp"
#include "pbtune/model/equilibrium.hpp"
#include "pbtune/model/gravity_bound.hpp"
#include "pbtune/sim/linearise.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {
namespace verify_detail {

using detail::Num;

// ---- input_regime --------------------------------------------------------------------------

// H_d at the start of a scenario on the ideal model, relative to V(q*) (with compensation H_d's
// Hbar' = Hbar - u*^T e, compensation.hpp).
double InitialEnergy(const Plant& plant, const Controller& c, const Scenario& s) {
  const int n = plant.n(), m = plant.m(), l = plant.l();
  const Vec q0 = s.initial_q.size() ? s.initial_q : Vec(Vec::Zero(n));
  const Vec v0 = s.initial_v.size() ? s.initial_v : Vec(Vec::Zero(n));
  const Vec qa0 = s.type == ScenarioType::kSetPoints ? s.set_points.front().second : s.target;
  const Vec q_star = plant.Equilibrium(qa0);
  Vec e(m);
  for (int i = 0; i < m; ++i) e[i] = q0[l + i] - qa0[i];
  const Vec xc0 = c.InitialState(e);
  const Vec zero = Vec::Zero(n);
  const Vec u_star = CompensationAt(c, plant, qa0);
  return Energy(plant.params, q0, v0) - Energy(plant.params, q_star, zero) +
         c.Storage(xc0.data(), e.data()) - u_star.dot(e);
}

// ---- input_regime on a chain whose gravity has curvature -------------------------------------
//
// With C1, H_d never rises along the ideal loop while u is (11), so the loop stays in the
// sublevel set {H_d - V(q*) <= c} of its start (c = InitialEnergy); the check asks that every
// state of that set have |u_i| <= U_max,i. For the lag (22), z = x_c - e and u = u* - K_P e -
// K_I z (25). Split K_P = theta K_P + (1 - theta) K_P, 0 <= theta < 1:
//   H_d - V(q*) = 1/2 p^T M^{-1} p + W_theta(q) + 1/2 (1 - theta) ||e||^2_{K_P}
//                 + 1/2 ||z||^2_{K_I},
//   W_theta(q)  = V(q) - V(q*) - u*^T e + 1/2 theta ||e||^2_{K_P}.
// W_theta is the C3 function W with the stiffness theta K_P: by gravity_bound.hpp's
// ConvexityMargin it is convex on all of R^n when lambda_min(diag(s) - B) > 0 for s from
// theta K_P (Hess V_g >= -B entrywise in |x|; the springs and theta K_P in series on a flexible
// joint). Its gradient at q* is grad V(q*) - G u* = 0: q* is assignable (grad_{q_u} V(q*) = 0,
// the solution of (5)) and u* = grad_{q_a} V(q*) with compensation (without it, the check
// above asks grad_{q_a} V(q*) = 0), so convexity gives W_theta(q) >= W_theta(q*) = 0 for every
// q. The kinetic energy is >= 0, so every state of the set has
//   1/2 (1 - theta) ||e||^2_{K_P} + 1/2 ||z||^2_{K_I} <= c,
// and per joint, by Cauchy-Schwarz with the weights (1 - theta) K_P,i and K_I,i,
//   (K_P,i e_i + K_I,i z_i)^2 <= (K_P,i / (1 - theta) + K_I,i) ((1 - theta) K_P,i e_i^2 +
//                                K_I,i z_i^2) <= 2 c (K_P,i / (1 - theta) + K_I,i),
// so |u_i| <= |u*_i| + sqrt(2 c w_i), w_i = K_P,i / (1 - theta) + K_I,i, and u stays within the
// limits if c <= c_max = min_i (U_max,i - |u*_i|)^2 / (2 w_i). c_max is largest for the least
// theta: ConvexityMargin grows with each s_j and s_j with theta, so the least theta is found by
// bisection (50 halvings of [0, 1], the upper end kept, where the margin is above 1e-12 k_g_bar,
// which covers the eigensolver's rounding and that of B's entries). theta = 0 is V convex (the
// families' bound); where even theta = 1 (C3's condition) fails, W is not shown convex and the
// check is skipped. The argument fixes q*: a set-point change moves W's minimum and is skipped.

// The least fraction theta of K_P found as above, and the line's text; 1 (with the reason in
// `text`) when C3's condition lambda_min(diag(s) - B) > 0 fails at K_P itself.
double ChainRegimeShape(const Plant& plant, const Controller& c, const GravityInfo& g,
                        std::string& text) {
  const double tol = 1e-12 * g.bound.k_g_bar;
  double least = 0.0;
  int joint = -1;
  auto margin = [&](double theta) {
    return ConvexityMargin(plant.params.chain, g.bound, Eigen::VectorXd(theta * c.lag.K_P), least,
                           joint);
  };
  const std::string unit = std::string(plant.ForceUnit()) + "/" + plant.PositionUnit();
  const double at_one = margin(1.0);
  if (!(at_one > tol)) {
    text = "not established for a chain plant whose gravity has curvature (k_g_bar = " +
           Num(g.bound.k_g_bar) + " " + unit + "): lambda_min(diag(s) - B) = " + Num(at_one) + " " +
           unit +
           " <= 0 for s from K_P (C3's condition), so W = V - u*^T e + phi_1 is not shown convex "
           "and H_d - V(q*) is not shown to bound Hbar";
    return 1.0;
  }
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (margin(mid) > tol ? hi : lo) = mid;
  }
  text = "H_d - V(q*) >= 1/2 (1 - theta) ||e||^2_{K_P} + 1/2 ||x_c - e||^2_{K_I} with theta = " +
         Num(hi) +
         ", the least fraction of K_P that keeps V - u*^T e + theta/2 ||e||^2_{K_P} convex " +
         "(lambda_min(diag(s) - B) = " + Num(margin(hi)) + " " + unit +
         " > 0 for s from theta K_P, k_g_bar = " + Num(g.bound.k_g_bar) + " " + unit +
         ", model/gravity_bound.hpp)";
  return hi;
}

// The largest |u*_i| over the targets `qa`, per joint.
Vec LargestCompensationOf(const Plant& plant, const Controller& c, const std::vector<Vec>& qa) {
  Vec room = Vec::Zero(plant.m());
  for (const Vec& t : qa) room = room.cwiseMax(CompensationAt(c, plant, t).cwiseAbs());
  return room;
}

// "|u| <= |u*| + sqrt(2 c w) along the run: 12 N m at shoulder, ..." for the scenario's targets.
std::string InputBoundText(const Plant& plant, const Controller& c, const std::vector<Vec>& qa,
                           double level, const Vec& w) {
  std::string s = "|u| <= |u*| + sqrt(2 c (K_P/(1 - theta) + K_I)) along the run:";
  const Vec room = LargestCompensationOf(plant, c, qa);
  for (int i = 0; i < plant.m(); ++i) {
    s += std::string(i ? "," : "") + " " +
         Num(room[i] + std::sqrt(2.0 * std::max(level, 0.0) * w[i])) + " " + plant.ForceUnit() +
         " at " + plant.coordinates[plant.l() + i] + " (U_max " + Num(plant.actuator.limit[i]) +
         ")";
  }
  return s;
}

void CheckLagRegime(const Plant& plant, const Controller& c, const std::vector<Scenario>& scenarios,
                    const GravityInfo& gravity, const std::vector<Check>& so_far,
                    std::vector<Check>& out) {
  const int m = plant.m();
  const std::string quantity = "bound on H_d along the run";
  if (!plant.actuator.limit.allFinite()) {
    out.push_back(Skipped("input_regime", "all", quantity, "the plant has no actuator limits"));
    return;
  }
  if (AnyFailed(so_far, "positive") || AnyFailed(so_far, "C1")) {
    out.push_back(Skipped("input_regime", "all", quantity,
                          "needs positive gains and C1 (H_d must not rise along the loop)"));
    return;
  }
  // With u* the bound rests on V(q) - u*^T e >= V(q*), which holds for a convex V (u* = the
  // actuated part of grad V(q*)); for the families of PotentialConvex the excess V(q) - V(q*) -
  // u*^T e (0 for the single axis' linear V, the spring energy for the 2DSFJ, whose u* is 0) does
  // not depend on the target, so a set-point change raises only Hbar, as below.
  if (OffsetGradient(plant).cwiseAbs().maxCoeff() > 0.0 ||
      (!c.gravity_compensation && plant.params.family == PlantFamily::kSingleAxis &&
       plant.params.load_force != 0.0)) {
    out.push_back(Skipped("input_regime", "all", quantity,
                          "with the plant's uncompensated constant forces V(q) >= V(q*) fails, "
                          "and with it the bound H_d >= Hbar this check rests on (see C2)"));
    return;
  }
  // A chain without u* needs grad_{q_a} V(q*) = 0 (else a constant force is left, as above).
  if (gravity.chain && !c.gravity_compensation) {
    for (const Scenario& s : scenarios) {
      const Vec qa = s.type == ScenarioType::kSetPoints ? s.set_points.front().second : s.target;
      if (qa.size() != m) continue;
      if (StaticInput(plant, plant.Equilibrium(qa)).cwiseAbs().maxCoeff() > kGradientTolerance) {
        out.push_back(Skipped("input_regime", "all", quantity,
                              "with the plant's uncompensated constant forces V(q) >= V(q*) "
                              "fails, and with it the bound H_d >= Hbar this check rests on (see "
                              "C2)"));
        return;
      }
    }
  }
  // A chain whose gravity has curvature: V is not convex, and the bound below takes the fraction
  // theta of K_P that ChainRegimeShape finds (theta = 0 otherwise: V convex as the families').
  const bool curved = gravity.chain && !ChainPotentialConvex(gravity);
  double theta = 0.0;
  std::string shape;
  if (curved) {
    theta = ChainRegimeShape(plant, c, gravity, shape);
    if (!(theta < 1.0)) {
      out.push_back(Skipped("input_regime", "all", quantity, shape));
      return;
    }
  }
  // w_i = K_P,i / (1 - theta) + K_I,i: |u_i - u*_i| <= sqrt(2 c w_i) where H_d - V(q*) <= c
  // (theta = 0: K_P + K_I, bit for bit).
  Vec KPI(m);
  for (int i = 0; i < m; ++i) KPI[i] = c.lag.K_P[i] / (1.0 - theta) + c.lag.K_I[i];
  // c_max = min_i (U_max,i - |u*_i|)^2 / (2 w_i) for the largest |u*_i| of `qa`s.
  auto level = [&](const std::vector<Vec>& qa, std::string& short_joint) {
    double c_max = kInf;
    const Vec room = LargestCompensationOf(plant, c, qa);
    for (int i = 0; i < m; ++i) {
      const double U = plant.actuator.limit[i] - room[i];
      if (!(U > 0.0)) short_joint = plant.coordinates[plant.l() + i];
      c_max = std::min(c_max, U > 0.0 ? U * U / (2.0 * KPI[i]) : 0.0);
    }
    return c_max;
  };
  std::string none;
  std::vector<Vec> all_targets;
  for (const Scenario& s : scenarios) {
    if (s.type == ScenarioType::kSetPoints) {
      for (const auto& sp : s.set_points) all_targets.push_back(sp.second);
    } else {
      all_targets.push_back(s.target);
    }
  }
  const double c_all = level(all_targets, none);
  std::string largest = "the largest step from rest on one joint alone that this bound certifies:";
  for (int i = 0; i < m; ++i) {
    largest += " " + plant.coordinates[plant.l() + i] + " " + Num(std::sqrt(2.0 * c_all / KPI[i])) +
               " " + plant.PositionUnit();
  }
  for (const Scenario& s : scenarios) {
    if (s.type == ScenarioType::kForceStep) {
      out.push_back(Skipped("input_regime", s.name, quantity,
                            "an external force step is outside the theorem's model"));
      continue;
    }
    std::vector<Vec> qa;
    if (s.type == ScenarioType::kSetPoints) {
      for (const auto& sp : s.set_points) qa.push_back(sp.second);
    } else {
      qa.push_back(s.target);
    }
    if (curved && s.type == ScenarioType::kSetPoints && s.set_points.size() > 1) {
      out.push_back(Skipped(
          "input_regime", s.name, quantity,
          "not established for a set-point change on a chain whose gravity has curvature: the "
          "shaped potential W = V - V(q*) - u*^T e + phi_1 changes with q* in a way this bound "
          "does not control (on the families it does not: only Hbar jumps)"));
      continue;
    }
    std::string short_joint;
    const double c_max = level(qa, short_joint);
    double bound = InitialEnergy(plant, c, s);
    if (s.type == ScenarioType::kSetPoints) {
      for (std::size_t k = 1; k < s.set_points.size(); ++k) {
        const Vec delta = s.set_points[k].second - s.set_points[k - 1].second;
        double jump = 0.0;
        for (int i = 0; i < m; ++i) jump += 0.5 * KPI[i] * delta[i] * delta[i];
        bound = std::pow(std::sqrt(bound) + std::sqrt(jump), 2);
      }
    }
    Check r = Compare("input_regime", s.name, quantity, bound, "<=", c_max, "J",
                      curved ? "c_max = min (U_max - |u*|)^2/(2 (K_P/(1 - theta) + K_I))"
                      : c.gravity_compensation ? "c_max = min (U_max - |u*|)^2/(2 (K_P + K_I))"
                                               : "c_max = min U_max^2/(2 (K_P + K_I))");
    if (!short_joint.empty()) r.status = CheckStatus::kFail;
    const std::string why =
        curved ? shape + "; " + InputBoundText(plant, c, qa, bound, KPI) : largest;
    r.note = r.status == CheckStatus::kPass
                 ? "u stays exactly (11) on the continuous ideal loop; " + why
                 : "the theorem's input (11) is not established: the clamp may act; " + why;
    if (!short_joint.empty())
      r.note += "; |u*| at " + short_joint + " reaches U_max: no room is left for the law";
    out.push_back(r);
  }
}

void CheckPidRegime(const Plant& plant, const Controller& c, const std::vector<Scenario>& scenarios,
                    const VerifyOptions& opt, std::vector<Check>& out) {
  const std::string quantity = "peak commanded |u|/U_max without limits";
  if (!plant.actuator.limit.allFinite()) {
    out.push_back(Skipped("input_regime", "all", quantity, "the plant has no actuator limits"));
    return;
  }
  const Plant free = plant.Ideal();
  SimOptions sim;
  sim.mode = opt.mode;
  sim.sample_rate = opt.sample_rate;
  sim.record_interval = sim.Step();  // every sample: a peak between records would be missed
  SimResult r;
  for (const Scenario& s : scenarios) {
    Simulate(free, c, s, sim, r);
    if (!r.summary.usable()) {
      Check f = Compare("input_regime", s.name, quantity, kInf, "<=", 1.0, "1");
      f.note = r.summary.message;
      out.push_back(f);
      continue;
    }
    double peak = 0.0;
    const Trajectory& tr = r.trajectory;
    for (std::size_t k = 0; k < tr.size(); ++k) {
      for (int i = 0; i < plant.m(); ++i)
        peak = std::max(peak, std::abs(tr.U(k, i)) / plant.actuator.limit[i]);
    }
    Check chk = Compare("input_regime", s.name, quantity, peak, "<=", 1.0, "1");
    chk.note = chk.status == CheckStatus::kPass
                   ? "no friction, no clamp: the loop stays linear in u"
                   : "the actuator limit would act: loop_stability's linear analysis does not "
                     "cover this run";
    out.push_back(chk);
  }
}

}  // namespace verify_detail
}  // namespace pbtune
