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
  // A chain: with gravity's curvature V is not shown convex (with or without u*); without it V is
  // its springs' quadratic energy plus a linear term, as the families', and needs u* = 0 or the
  // compensation.
  if (gravity.chain && !ChainPotentialConvex(gravity)) {
    out.push_back(Skipped(
        "input_regime", "all", quantity,
        "not established for a chain plant whose gravity has curvature (k_g_bar = " +
            Num(gravity.bound.k_g_bar) + " " + plant.ForceUnit() + "/" + plant.PositionUnit() +
            "): V(q) - u*^T e >= V(q*), which the bound H_d >= Hbar rests on, needs V convex, "
            "which pbtune does not establish for it"));
    return;
  }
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
  Vec KPI(m);
  for (int i = 0; i < m; ++i) KPI[i] = c.lag.K_P[i] + c.lag.K_I[i];
  // c_max = min_i (U_max,i - |u*_i|)^2 / (2 (K_P,i + K_I,i)) for the largest |u*_i| of `qa`s.
  auto level = [&](const std::vector<Vec>& qa, std::string& short_joint) {
    double c_max = kInf;
    for (int i = 0; i < m; ++i) {
      double room = 0.0;
      for (const Vec& t : qa) room = std::max(room, std::abs(CompensationAt(c, plant, t)[i]));
      const double U = plant.actuator.limit[i] - room;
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
                      c.gravity_compensation ? "c_max = min (U_max - |u*|)^2/(2 (K_P + K_I))"
                                             : "c_max = min U_max^2/(2 (K_P + K_I))");
    if (!short_joint.empty()) r.status = CheckStatus::kFail;
    r.note = r.status == CheckStatus::kPass
                 ? "u stays exactly (11) on the continuous ideal loop; " + largest
                 : "the theorem's input (11) is not established: the clamp may act; " + largest;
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
