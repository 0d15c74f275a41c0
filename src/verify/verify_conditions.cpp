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

// ---- Per-joint gain checks -------------------------------------------------------------------

// The largest |u*_i| over the targets, per joint, and the target it belongs to.
Vec LargestCompensation(const Plant& plant, const Controller& c,
                        const std::vector<VerifyTarget>& targets, std::vector<Vec>& where) {
  Vec largest = Vec::Zero(plant.m());
  where.assign(plant.m(), Vec());
  for (const VerifyTarget& t : targets) {
    const Vec u_star = CompensationAt(c, plant, t.q_a);
    for (int i = 0; i < plant.m(); ++i) {
      if (where[i].size() == 0 || std::abs(u_star[i]) > largest[i]) {
        largest[i] = std::abs(u_star[i]), where[i] = t.q_a;
      }
    }
  }
  return largest;
}

void CheckGains(const Plant& plant, const Controller& c, const std::vector<VerifyTarget>& targets,
                std::vector<Check>& out) {
  const int m = plant.m();
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  const std::string gain_unit = fu + "/" + pu, rc_unit = pu + "/(" + fu + " s)";
  for (int i = 0; i < m; ++i) {
    const std::string joint = plant.coordinates[plant.l() + i];
    out.push_back(Compare("positive", joint, "K_P", c.lag.K_P[i], ">", 0.0, gain_unit));
    out.push_back(Compare("positive", joint, "K_I", c.lag.K_I[i], ">", 0.0, gain_unit));
    out.push_back(Compare("positive", joint, "R_c", c.lag.R_c[i], ">", 0.0, rc_unit));
    if (c.type == ControllerType::kSaturatedLag) {
      out.push_back(Compare("positive", joint, "alpha_1", c.alpha_1[i], ">", 0.0, "1"));
      out.push_back(Compare("positive", joint, "alpha_2", c.alpha_2[i], ">", 0.0, "1"));
      out.push_back(Compare("positive", joint, "beta_1", c.beta_1[i], ">", 0.0, "1/" + pu));
      out.push_back(Compare("positive", joint, "beta_2", c.beta_2[i], ">", 0.0, "1/" + pu));
    }
  }
  const LagShape shape = ShapeFromGainsUnchecked(c.lag);
  for (int i = 0; i < m; ++i) {
    const std::string joint = plant.coordinates[plant.l() + i];
    Check lag = Compare("lag", joint, "alpha = K_P/(K_P - K_I)", shape.alpha[i], ">", 1.0, "1");
    if (!(c.lag.K_P[i] > c.lag.K_I[i])) {  // alpha < 0 or inf: K_P <= K_I is the failure
      lag.status = CheckStatus::kFail;
      lag.note = "K_P = " + Num(c.lag.K_P[i]) + " is not > K_I = " + Num(c.lag.K_I[i]);
    }
    out.push_back(lag);
  }
  // Corollary 1 needs D diagonal.
  const Mat& D = plant.params.damping;
  const bool diagonal = (D - Mat(D.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  for (int i = 0; i < m; ++i) {
    const std::string joint = plant.coordinates[plant.l() + i];
    const double da = D(plant.l() + i, plant.l() + i);
    if (diagonal) {
      out.push_back(Compare("corollary1", joint, "R_c", c.lag.R_c[i], ">", da > 0 ? 1.0 / da : kInf,
                            rc_unit, "1/D_a"));
    } else {
      out.push_back(
          Skipped("corollary1", joint, "R_c", "D is not diagonal: condition C1 below is the test"));
    }
  }
  if (c.type == ControllerType::kSaturatedLag) {
    const Vec bound = c.SaturationBound();
    const LagGains lin = c.Linearised();
    std::vector<Vec> where;
    const Vec room = LargestCompensation(plant, c, targets, where);
    const std::string quantity =
        c.gravity_compensation ? "K_P alpha_1 + K_I alpha_2 + |u*|" : "K_P alpha_1 + K_I alpha_2";
    for (int i = 0; i < m; ++i) {
      const std::string joint = plant.coordinates[plant.l() + i];
      const double limit = plant.actuator.limit[i];
      if (std::isfinite(limit)) {
        // Without compensation room is 0 and the sum is the plain bound, bit for bit.
        Check b = Compare("input_bound", joint, quantity,
                          c.gravity_compensation ? bound[i] + room[i] : bound[i], "<=", limit, fu,
                          "U_max");
        if (c.gravity_compensation) {
          b.note = "|u*| = " + Num(room[i]) + " " + fu + " at q_a*=" + VecText(where[i]) +
                   " (the largest of the targets); (32) with the room u* takes";
        }
        out.push_back(b);
      } else {
        out.push_back(Skipped("input_bound", joint, quantity,
                              "the plant has no actuator limit for " + joint));
      }
      out.push_back(Compare("linearised_lag", joint, "K_P a1 b1 - K_I a2 b2",
                            lin.K_P[i] - lin.K_I[i], ">", 0.0, gain_unit));
    }
  }
}

// C1 on the whole damping structure: [[D, G], [G^T, R_c]].
void CheckC1(const Plant& plant, const Controller& c, std::vector<Check>& out) {
  const int n = plant.n(), m = plant.m();
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(n + m, n + m);
  C1.topLeftCorner(n, n) = plant.params.damping;
  for (int i = 0; i < m; ++i) {
    C1(plant.l() + i, n + i) = C1(n + i, plant.l() + i) = 1.0;
    C1(n + i, n + i) = c.lag.R_c[i];
  }
  const std::string q = "lambda_min([[D, G], [G^T, R_c]])";
  if (!C1.allFinite()) {
    Check c1 = Compare("C1", "all", q, std::numeric_limits<double>::quiet_NaN(), ">", 0.0, "mixed");
    c1.note = "R_c is not finite";
    out.push_back(c1);
    return;
  }
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C1).eigenvalues().minCoeff();
  Check c1 = Compare("C1", "all", q, lmin, ">", 0.0, "mixed");
  // The Cholesky factorisation is the test; the eigenvalue is the margin.
  if (C1.llt().info() != Eigen::Success) c1.status = CheckStatus::kFail;
  out.push_back(c1);
}

// ---- Targets: assignable, C2, C3 -------------------------------------------------------------

Vec FullTarget(const Plant& plant, const VerifyTarget& t) {
  return t.q.size() == plant.n() ? t.q : plant.Equilibrium(t.q_a);
}

void CheckAssignable(const Plant& plant, const Controller& c, const VerifyTarget& t,
                     const std::string& at, std::vector<Check>& out) {
  const Vec q_star = FullTarget(plant, t);
  const Vec grad = PotentialGradientF(plant, q_star);
  const int l = plant.l();
  const double r = l > 0 ? grad.head(l).cwiseAbs().maxCoeff() : 0.0;
  Check a = Compare("assignable", at, "max |grad_{q_u} V_f(q*)|", r, "<=", kGradientTolerance,
                    plant.ForceUnit());
  a.note = t.q.size() == plant.n() ? "q* = " + VecText(q_star) + " as given"
                                   : "q* = " + VecText(q_star) + " from (5) for the family";
  if (l == 0) a.note += "; no unactuated coordinates";
  if (a.status == CheckStatus::kFail)
    a.note += "; not at rest there: " + UnbalancedForces(plant, c, t.q_a, q_star, l);
  out.push_back(a);
}

// Whether the family's V is convex in q (compensation.hpp: then W = V_f - u*^T e + phi_1 is
// strictly convex whenever phi_1 is): the 2DSFJ's spring energy, the single axis' linear load.
bool PotentialConvex(const Plant& plant) {
  switch (plant.params.family) {
    case PlantFamily::kQuanser2Dsfj: return true;
    case PlantFamily::kSingleAxis: return true;
    case PlantFamily::kChain: return false;  // gravity: not convex in general
  }
  return false;
}

GravityInfo GravityInfoOf(const Plant& plant, int poses) {
  GravityInfo g;
  g.chain = plant.params.family == PlantFamily::kChain;
  if (!g.chain) return g;
  g.bound = BoundGravityStiffness(plant.params.chain.chain);
  g.poses = poses;
  if (poses > 0) g.sampled = SampledGravityStiffness(plant.params.chain.chain, poses, 1);
  return g;
}

// "k_g_bar = 12 N m/rad >= sup_q ||Hess V_g(q)||_2 (...)": the bound and what sampling reaches.
std::string GravityText(const Plant& plant, const GravityInfo& g) {
  const std::string unit = std::string(plant.ForceUnit()) + "/" + plant.PositionUnit();
  std::string s = "gravity stiffness k_g_bar = " + Num(g.bound.k_g_bar) + " " + unit +
                  " >= sup_q ||Hess V_g(q)||_2 (a proven bound, model/gravity_bound.hpp)";
  if (g.poses == 0) return s;
  s += "; the largest of " + std::to_string(g.poses) + " sampled poses is " + Num(g.sampled) + " " +
       unit;
  if (g.sampled > 0.0) s += " (bound/sampled " + Num(g.bound.k_g_bar / g.sampled, 4) + ")";
  return s;
}

// A chain whose gravity has no curvature anywhere (B = 0: every axis turns about gravity, or
// prismatic joints only): V is its springs' energy plus a linear term, convex as the families'.
bool ChainPotentialConvex(const GravityInfo& g) { return g.chain && g.bound.k_g_bar == 0.0; }

// lambda_min(diag(s) - B) of gravity_bound.hpp's ConvexityMargin for the stiffness `k` on the
// actuated coordinates, and "least series stiffness ... at joint" for the line.
double ChainConvexity(const Plant& plant, const GravityInfo& g, const Vec& k,
                      const std::string& k_name, std::string& text) {
  double least = 0.0;
  int joint = -1;
  const double margin =
      ConvexityMargin(plant.params.chain, g.bound, Eigen::VectorXd(k), least, joint);
  const std::string unit = std::string(plant.ForceUnit()) + "/" + plant.PositionUnit();
  text = "lambda_min(diag(s) - B) = " + Num(margin) + " " + unit + ", s = " + k_name +
         " on a rigid joint, K " + k_name + "/(K + " + k_name + ") (spring and " + k_name +
         " in series) on a flexible one; least s = " + Num(least) + " " + unit + " at " +
         (joint >= 0 ? plant.coordinates[plant.l() + joint] : std::string("-")) +
         " vs k_g_bar = " + Num(g.bound.k_g_bar) + " " + unit;
  return margin;
}

// lambda_min(Hess V(q)) by central differences of the exact gradient (step 1e-5).
double PotentialCurvature(const Plant& plant, const Vec& q) {
  const int n = plant.n();
  const double h = 1e-5;
  Eigen::MatrixXd H(n, n);
  for (int j = 0; j < n; ++j) {
    Vec a = q, b = q;
    a[j] += h, b[j] -= h;
    H.col(j) = (PotentialGradient(plant.params, a) - PotentialGradient(plant.params, b)) / (2 * h);
  }
  const Eigen::MatrixXd S = 0.5 * (H + H.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().minCoeff();
}

// The smallest curvature at e = 0 of phi_1's terms, K_P (22) or K_P alpha_1 beta_1 (30), and
// the joint it belongs to. phi_1 is strictly convex iff it is > 0 (sech^2 > 0 everywhere).
double Phi1Curvature(const Plant& plant, const Controller& c, std::string& joint) {
  double least = kInf;
  for (int i = 0; i < plant.m(); ++i) {
    double curvature = c.lag.K_P[i];
    if (c.type == ControllerType::kSaturatedLag) curvature *= c.alpha_1[i] * c.beta_1[i];
    if (!(curvature >= least)) least = curvature, joint = plant.coordinates[plant.l() + i];
  }
  return least;
}

void CheckTarget(const Plant& plant, const Controller& c, const VerifyTarget& t,
                 const GravityInfo& gravity, std::vector<Check>& out) {
  const std::string at = "q_a*=" + VecText(t.q_a);
  const Vec q_star = FullTarget(plant, t);
  const int n = plant.n();
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  if (!AllFinite(c) || !(c.lag.R_c.minCoeff() > 0.0) || !(c.lag.K_I.minCoeff() > 0.0)) {
    out.push_back(Skipped("C2", at, "|grad H_d(xi*)|", "gains are not positive and finite"));
    out.push_back(Skipped("C3", at, "critical point of W", "gains are not positive and finite"));
    return;
  }
  // C2 (a): the gradient. At xi* only grad_q V_f is left (Hbar's gradient vanishes at e = 0, x_c =
  // 0).
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(n + plant.m());
  z0.head(n) = q_star;
  const Eigen::VectorXd g = StaticGradient(plant, c, t.q_a, z0);
  Check grad =
      Compare("C2", at, "|grad H_d(xi*)|", g.cwiseAbs().maxCoeff(), "<=", kGradientTolerance, fu);
  Eigen::VectorXd crit;
  const bool found = CriticalPoint(plant, c, q_star, t.q_a, crit);
  if (grad.status == CheckStatus::kFail) {
    const std::string missing = MissingCompensation(plant, c, q_star);
    const std::string causes =
        UnbalancedForces(plant, c, t.q_a, q_star, n) + (missing.empty() ? "" : "; " + missing);
    if (found) {
      const Vec offset = crit.head(n) - q_star;
      grad.note = "xi* is not an equilibrium (" + causes +
                  "); without dry friction the loop settles at "
                  "q - q* = " +
                  VecText(offset) + " " + pu +
                  " instead (uncompensated; friction can hold it "
                  "anywhere within about F_s/K_P of that)";
    } else {
      grad.note = "xi* is not an equilibrium (" + causes +
                  ") and Newton's method found no critical point "
                  "of H_d near it: the law may not be able to hold the constant force";
    }
  }
  out.push_back(grad);
  // C2 (b): the Hessian.
  // Central differences of H_d with step h err by about eps |H_d| / h^2 (1e-8 |H_d| at h = 1e-4):
  // an eigenvalue below that bound is zero as far as this computation can tell.
  const Eigen::MatrixXd H = EnergyHessian(plant, c, q_star, t.q_a);
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff();
  Eigen::VectorXd xi_star = Eigen::VectorXd::Zero(2 * n + plant.m());
  xi_star.head(n) = q_star;
  const double fd_error = 1e-7 * (1.0 + std::abs(ClosedLoopEnergy(plant, c, t.q_a, xi_star))) +
                          1e-9 * H.cwiseAbs().maxCoeff();
  Check hess = Compare("C2", at, "lambda_min(Hess H_d(xi*))", lmin, ">", fd_error, "mixed",
                       "the finite-difference error");
  hess.note = "central differences, step 1e-4";
  if (gravity.chain) hess.note += "; " + GravityText(plant, gravity);
  if (hess.status == CheckStatus::kFail) {
    std::string joint_least;
    const double stiffness = -PotentialCurvature(plant, q_star);
    hess.note +=
        "; xi* is not a strict minimum (a saddle when negative): Hess V(q*) + Hess Hbar "
        "is not positive definite";
    if (stiffness > 0.0) {
      hess.note += "; the potential's negative stiffness " + Num(stiffness) + " " + fu + "/" + pu +
                   " (-lambda_min(Hess V(q*))) is not outweighed by K_P (least " +
                   Num(Phi1Curvature(plant, c, joint_least)) + " " + fu + "/" + pu + " at " +
                   joint_least + ")";
    }
  }
  out.push_back(hess);
  // C3 by Corollary 1's argument: W strictly convex, its one critical point must be q*.
  std::string joint;
  const double curvature = Phi1Curvature(plant, c, joint);
  // A chain with gravity: W is strictly convex on the whole space by gravity_bound.hpp's
  // sufficient condition for the lag (22); for (30) phi_1'' -> 0 and only C2's local statement
  // is made (compensation.hpp).
  std::string global;
  if (!PotentialConvex(plant) && !ChainPotentialConvex(gravity) && curvature > 0.0) {
    const bool lag = c.type == ControllerType::kLag;
    std::string condition;
    const double margin = ChainConvexity(plant, gravity, lag ? c.lag.K_P : c.Linearised().K_P,
                                         lag ? "K_P" : "K~_P", condition);
    if (!lag) {
      out.push_back(Skipped(
          "C3", at, "global minimum of H_d",
          "only the local statement (C2) is made for the saturated lag (30): phi_1'' = K_P a1 b1 "
          "sech^2(b1 e) -> 0 as |e| -> inf, so W = V_f - u*^T e + phi_1 is not convex for large "
          "errors where gravity's Hessian is negative, and the argument for (16) does not apply; "
          "the sufficient condition for the linearised gains K~_P = K_P a1 b1 at e = 0: " +
              condition + (margin > 0.0 ? " (holds at e = 0)" : " (fails at e = 0)")));
      return;
    }
    if (!(margin > 0.0)) {
      Check c3 = Compare("C3", at, "lambda_min(diag(s) - B)", margin, ">", 0.0, fu + "/" + pu);
      c3.note = condition +
                ": the sufficient condition for W = V_f - u*^T e + phi_1 to be strictly convex "
                "on the whole space does not hold, so this argument does not establish (16), "
                "which is not the same as (16) being false";
      out.push_back(c3);
      return;
    }
    global = "W = V_f - u*^T e + phi_1 strictly convex on the whole space (" + condition +
             ", model/gravity_bound.hpp), its one critical point by Newton";
  }
  if (!(curvature > 0.0)) {
    Check c3 = Compare("C3", at, "least curvature of phi_1 (" + joint + ")", curvature, ">", 0.0,
                       fu + "/" + pu);
    c3.note = "W = V + phi_1 is not strictly convex, so this argument does not establish (16)";
    out.push_back(c3);
    return;
  }
  if (!found) {
    Check c3 = Compare("C3", at, "|q_crit - q*| of W", kInf, "<=", kOffsetTolerance, pu);
    c3.note = "Newton's method found no critical point of W: (16) is not established";
    out.push_back(c3);
    return;
  }
  const double dist = (crit.head(n) - q_star).cwiseAbs().maxCoeff();
  Check c3 = Compare("C3", at, "|q_crit - q*| of W", dist, "<=", kOffsetTolerance, pu);
  c3.note = c.gravity_compensation
                ? "W = V_f - u*^T e + phi_1 strictly convex (the linear term keeps V's convexity), "
                  "its one critical point by Newton"
                : "W strictly convex, its one critical point by Newton";
  if (!global.empty()) {
    c3.note = global;
    if (c3.status == CheckStatus::kPass) c3.note += ": xi* is the global minimum of H_d";
  }
  if (c3.status == CheckStatus::kFail)
    c3.note += ": the largest invariant set with dH_d/dt = 0 is not xi*";
  out.push_back(c3);
}

}  // namespace verify_detail
}  // namespace pbtune
