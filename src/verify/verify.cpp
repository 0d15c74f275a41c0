#include "pbtune/verify/verify.hpp"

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
#include "pbtune/sim/loop_stability.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {

using detail::Num;

const char* ToString(CheckStatus status) { return NameIn(kCheckStatusNames, status); }

const std::vector<std::string>& CheckIds() {
  static const std::vector<std::string> ids = {"positive",
                                               "lag",
                                               "corollary1",
                                               "input_bound",
                                               "linearised_lag",
                                               "C1",
                                               "assignable",
                                               "C2",
                                               "C3",
                                               "input_regime",
                                               "loop_stability",
                                               "energy_decrease",
                                               "derivative_filter",
                                               "equilibrium"};
  return ids;
}

void VerifyOptions::Validate() const {
  // Each state is a simulation of `duration`: the upper bound keeps a typo from running for hours.
  if (random_states < 0 || random_states > 10000) {
    throw InvalidParameter(
        "random_states", -1,
        "random_states is " + std::to_string(random_states) + "; it must lie in [0, 10000]");
  }
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw InvalidParameter("duration", -1,
                           "duration is " + Num(duration) + " s; it must be positive");
  }
  if (!(energy_rel_tolerance >= 0.0) || !std::isfinite(energy_rel_tolerance)) {
    throw InvalidParameter(
        "energy_rel_tolerance", -1,
        "energy_rel_tolerance is " + Num(energy_rel_tolerance) + "; it must be >= 0");
  }
  if (gravity_poses < 0 || gravity_poses > 1000000) {
    throw InvalidParameter(
        "gravity_poses", -1,
        "gravity_poses is " + std::to_string(gravity_poses) + "; it must lie in [0, 1000000]");
  }
  if (mode == SimMode::kSampled && (!(sample_rate > 0.0) || !std::isfinite(sample_rate))) {
    throw InvalidParameter("sample_rate", -1,
                           "sample_rate is " + Num(sample_rate) + " Hz; it must be positive");
  }
}

bool VerifyReport::passed() const { return failures() == 0; }

int VerifyReport::failures() const {
  int n = 0;
  for (const Check& c : checks) n += c.status == CheckStatus::kFail;
  return n;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGradientTolerance = 1e-9;  // force unit: |grad| below this is zero
constexpr double kOffsetTolerance = 1e-9;    // position unit
constexpr double kMarginal = kLoopMarginal;  // loop_stability: closer to the boundary is marginal

// A comparison check; non-finite values fail. Strict relations stay strict at margin 0.
Check Compare(std::string id, std::string joint, std::string quantity, double value,
              const std::string& relation, double bound, std::string unit,
              std::string bound_name = "") {
  Check c;
  c.id = std::move(id), c.joint = std::move(joint), c.quantity = std::move(quantity);
  c.value = value, c.relation = relation, c.bound = bound, c.bound_name = std::move(bound_name);
  c.unit = std::move(unit);
  const bool upper = relation[0] == '<';
  c.margin = upper ? bound - value : value - bound;
  const bool holds = relation == ">"    ? value > bound
                     : relation == ">=" ? value >= bound
                     : relation == "<"  ? value < bound
                                        : value <= bound;
  c.status = holds && std::isfinite(value) ? CheckStatus::kPass : CheckStatus::kFail;
  if (!std::isfinite(value)) c.note = "not finite";
  return c;
}

Check Skipped(std::string id, std::string joint, std::string quantity, std::string note) {
  Check c;
  c.id = std::move(id), c.joint = std::move(joint), c.quantity = std::move(quantity);
  c.status = CheckStatus::kSkipped;
  c.note = std::move(note);
  return c;
}

std::string VecText(const Vec& v) {
  std::ostringstream s;
  s << "(";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << Num(v[i]);
  s << ")";
  return s.str();
}

bool AllFinite(const Controller& c) {
  const LagGains& g = c.lag;
  for (const Vec* v : {&g.K_P, &g.K_I, &g.R_c}) {
    if (!v->allFinite()) return false;
  }
  return true;
}

bool AnyFailed(const std::vector<Check>& checks, const std::string& id) {
  for (const Check& k : checks) {
    if (k.id == id && k.status == CheckStatus::kFail) return true;
  }
  return false;
}

// ---- The closed loop's energy and its gradient ---------------------------------------------

// The plant's constant forces as a potential's gradient: offset_i on every coordinate with a
// dry-friction offset (f = offset + ... enters as -f). The single axis' load is inside V.
Vec OffsetGradient(const Plant& plant) {
  Vec g = Vec::Zero(plant.n());
  for (int i = 0; i < plant.n() && i < static_cast<int>(plant.params.friction.size()); ++i) {
    g[i] = plant.params.friction[i].offset;
  }
  return g;
}

// grad V_f(q) = grad V(q) + offsets.
Vec PotentialGradientF(const Plant& plant, const Vec& q) {
  return PotentialGradient(plant.params, q) + OffsetGradient(plant);
}

// What makes grad V_f - G u* non-zero on coordinate i, in words (`compensated`: the law adds u*,
// which balances the load and the springs on the actuated coordinates).
std::string ForceCauses(const Plant& plant, const Vec& q, int i, bool compensated) {
  std::vector<std::string> causes;
  const std::string fu = plant.ForceUnit();
  const bool balanced = compensated && i >= plant.l();
  if (!balanced && plant.params.family == PlantFamily::kSingleAxis &&
      plant.params.load_force != 0.0) {
    causes.push_back("load_force " + Num(plant.params.load_force) + " " + fu);
  }
  const double off = OffsetGradient(plant)[i];
  if (off != 0.0) causes.push_back("friction offset " + Num(off) + " " + fu);
  // The spring's force on the coordinate, -dV/dq_i without the load's part.
  const double spring =
      -PotentialGradient(plant.params, q)[i] -
      (plant.params.family == PlantFamily::kSingleAxis ? plant.params.load_force : 0.0);
  if (!balanced && std::abs(spring) > kGradientTolerance) {
    const char* what =
        plant.params.family == PlantFamily::kChain ? "gravity and spring force " : "spring force ";
    causes.push_back(what + Num(spring) + " " + fu + " at q*");
  }
  std::string s;
  for (const std::string& c : causes) s += (s.empty() ? "" : ", ") + c;
  return s.empty() ? "a potential" : s;
}

// grad V_f(q) - G u*: the plant's static forces with the law's compensation u* (zeros without).
Vec ShapedGradient(const Plant& plant, const Vec& q, const Vec& u_star) {
  Vec g = PotentialGradientF(plant, q);
  g.tail(plant.m()) -= u_star;
  return g;
}

// "link1: spring force 4.7 N m at q*; motor1: ..." for every one of the first `count`
// coordinates on which grad V_f(q*) - G u* does not vanish.
std::string UnbalancedForces(const Plant& plant, const Controller& c, const Vec& qa_star,
                             const Vec& q_star, int count) {
  const Vec g = ShapedGradient(plant, q_star, CompensationAt(c, plant, qa_star));
  std::string s;
  for (int i = 0; i < count; ++i) {
    if (std::abs(g[i]) > kGradientTolerance) {
      s += (s.empty() ? "" : "; ") + plant.coordinates[i] + ": " +
           ForceCauses(plant, q_star, i, c.gravity_compensation);
    }
  }
  return s;
}

// Without compensation: "u* = 2 N m is needed at motor1; the law supplies 0 (...)" for every
// actuated coordinate where grad_{q_a} V(q*) (the static input, compensation.hpp) is not zero.
std::string MissingCompensation(const Plant& plant, const Controller& c, const Vec& q_star) {
  if (c.gravity_compensation) return "";
  const Vec grad = PotentialGradient(plant.params, q_star);
  std::string s;
  for (int i = 0; i < plant.m(); ++i) {
    const double need = grad[plant.l() + i];
    if (std::abs(need) > kGradientTolerance) {
      s += (s.empty() ? "" : "; ") + std::string("u* = ") + Num(need) + " " + plant.ForceUnit() +
           " is needed at " + plant.coordinates[plant.l() + i] + "; the law supplies 0";
    }
  }
  if (!s.empty()) s += " (gravity_compensation: false)";
  return s;
}

// dHbar/de and dHbar/dx_c of (22) / (30) per joint.
void StorageGradient(const Controller& c, const double* xc, const double* e, double* ge,
                     double* gx) {
  for (int i = 0; i < c.m(); ++i) {
    const double z = xc[i] - e[i];
    if (c.type == ControllerType::kLag) {
      gx[i] = c.lag.K_I[i] * z;
      ge[i] = c.lag.K_P[i] * e[i] - gx[i];
    } else {
      gx[i] = c.lag.K_I[i] * c.alpha_2[i] * std::tanh(c.beta_2[i] * z);
      ge[i] = c.lag.K_P[i] * c.alpha_1[i] * std::tanh(c.beta_1[i] * e[i]) - gx[i];
    }
  }
}

// The static part of grad H_d (p = 0): (grad_q H_d, grad_{x_c} H_d) at (q, x_c), n + m entries.
Eigen::VectorXd StaticGradient(const Plant& plant, const Controller& c, const Vec& qa_star,
                               const Eigen::VectorXd& z) {
  const int n = plant.n(), m = plant.m(), l = plant.l();
  const Vec q = z.head(n);
  double e[kMaxDof], xc[kMaxDof], ge[kMaxDof], gx[kMaxDof];
  for (int i = 0; i < m; ++i) e[i] = q[l + i] - qa_star[i], xc[i] = z[n + i];
  StorageGradient(c, xc, e, ge, gx);
  Eigen::VectorXd g(n + m);
  g.head(n) = ShapedGradient(plant, q, CompensationAt(c, plant, qa_star));
  for (int i = 0; i < m; ++i) g[l + i] += ge[i], g[n + i] = gx[i];
  return g;
}

// A root of f near z by damped Newton's method with a central-difference Jacobian; false when
// none is found (which does not prove there is none).
bool NewtonRoot(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                Eigen::VectorXd& z) {
  const int N = static_cast<int>(z.size());
  Eigen::VectorXd g = f(z);
  for (int it = 0; it < 100 && g.norm() > 1e-13; ++it) {
    Eigen::MatrixXd J(N, N);
    for (int j = 0; j < N; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(z[j]));
      Eigen::VectorXd a = z, b = z;
      a[j] += h, b[j] -= h;
      J.col(j) = (f(a) - f(b)) / (2 * h);
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    if (!lu.isInvertible()) return false;
    const Eigen::VectorXd dz = lu.solve(-g);
    double step = 1.0;
    Eigen::VectorXd trial = z + dz, gt = f(trial);
    while (!(gt.norm() < g.norm()) && step > 1e-6) {
      step *= 0.5;
      trial = z + step * dz;
      gt = f(trial);
    }
    if (!(gt.norm() < g.norm())) return false;
    z = trial, g = gt;
  }
  return g.norm() <= 1e-10 && z.allFinite();
}

// The critical point (q, x_c) of H_d with p = 0 nearest xi*: the frictionless loop's equilibrium.
bool CriticalPoint(const Plant& plant, const Controller& c, const Vec& q_star, const Vec& qa_star,
                   Eigen::VectorXd& z) {
  z = Eigen::VectorXd::Zero(plant.n() + plant.m());
  z.head(plant.n()) = q_star;
  return NewtonRoot([&](const Eigen::VectorXd& x) { return StaticGradient(plant, c, qa_star, x); },
                    z);
}

// H_d(q, p, x_c) = 1/2 p^T M(q)^{-1} p + V(q) + Hbar'(q_a - q_a*, x_c), Hbar' = Hbar - u*^T e
// (compensation.hpp; u* = 0 without compensation).
double ClosedLoopEnergy(const Plant& plant, const Controller& c, const Vec& qa_star,
                        const Eigen::VectorXd& xi) {
  const int n = plant.n(), m = plant.m();
  const Vec q = xi.head(n), p = xi.segment(n, n);
  const Vec zero = Vec::Zero(n);
  const Vec v = MassMatrix(plant.params, q).ldlt().solve(p);
  const Vec u_star = CompensationAt(c, plant, qa_star);
  double e[kMaxDof], xc[kMaxDof], linear = 0.0;
  for (int i = 0; i < m; ++i) {
    e[i] = q[plant.l() + i] - qa_star[i], xc[i] = xi[2 * n + i];
    linear += u_star[i] * e[i];
  }
  return 0.5 * p.dot(v) + Energy(plant.params, q, zero) + c.Storage(xc, e) - linear;
}

// Central second differences of H_d at xi* (step h in every coordinate). The constant forces
// are linear in q and do not change it.
Eigen::MatrixXd EnergyHessian(const Plant& plant, const Controller& c, const Vec& q_star,
                              const Vec& qa_star) {
  const int n = plant.n(), m = plant.m(), N = 2 * n + m;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(N);
  x0.head(n) = q_star;
  const double h = 1e-4;
  Eigen::MatrixXd H(N, N);
  auto f = [&](int i, double di, int j, double dj) {
    Eigen::VectorXd x = x0;
    x[i] += di;
    x[j] += dj;
    return ClosedLoopEnergy(plant, c, qa_star, x);
  };
  for (int i = 0; i < N; ++i) {
    for (int j = i; j < N; ++j) {
      H(i, j) = H(j, i) =
          (f(i, h, j, h) - f(i, h, j, -h) - f(i, -h, j, h) + f(i, -h, j, -h)) / (4 * h * h);
    }
  }
  return H;
}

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

// A chain plant's bound on gravity's stiffness (model/gravity_bound.hpp), computed once per
// verify, with the largest ||Hess V_g|| of sampled poses to show its margin.
struct GravityInfo {
  bool chain{false};
  GravityBound bound;
  int poses{0};
  double sampled{0.0};
};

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

// ---- loop_stability --------------------------------------------------------------------------

// The closed loop linearised at xi*, sampled with the zero-order hold or continuous.
Check LoopStability(const Plant& plant, const Controller& c, const Vec& qa_star,
                    const VerifyOptions& opt) {
  const std::string at = "q_a*=" + VecText(qa_star);
  const bool sampled = opt.mode == SimMode::kSampled;
  const double period = sampled ? 1.0 / opt.sample_rate : 0.0;
  // Shared with the tuner's constraint (sim/loop_stability.hpp).
  const Eigen::MatrixXd L =
      LoopMatrix(LoopPlantAt(plant, c, qa_star, sampled, period), c, sampled, period);
  const std::string quantity = sampled ? "1 - spectral radius" : "-max Re(eigenvalue)";
  if (!L.allFinite()) {
    Check f = Compare("loop_stability", at, quantity, -kInf, ">", kMarginal, sampled ? "1" : "1/s");
    f.note = "the linearisation is not finite";
    return f;
  }
  // The controller's Jacobians are central differences with errors of about 1e-10 (the plant's
  // are automatic derivatives, linearise.hpp): a mode closer than that to the stability
  // boundary (a PD without position gain, G_P = 0) is marginal, not stable.
  if (sampled) {
    const double rho = LoopGrowth(L, true), rate = -std::log(rho) * opt.sample_rate;
    Check s = Compare("loop_stability", at, "1 - spectral radius", 1.0 - rho, ">", kMarginal, "1");
    s.note =
        "spectral radius " + Num(rho, 10) + ", sampled at " + Num(opt.sample_rate) +
        " Hz with the zero-order hold (exact; the simulator's RK4 approximates it), linearised at "
        "xi*; slowest mode " +
        (rate > 0 ? "decays at " + Num(rate) : "grows at " + Num(-rate)) + " 1/s";
    if (s.status == CheckStatus::kFail && rho < 1.0)
      s.note += "; marginal within numerical precision";
    return s;
  }
  const double re = LoopGrowth(L, false);
  Check s = Compare("loop_stability", at, "-max Re(eigenvalue)", -re, ">", kMarginal, "1/s");
  s.note = "continuous controller, linearised at xi*";
  if (s.status == CheckStatus::kFail && re < 0.0) s.note += "; marginal within numerical precision";
  return s;
}

// A per-target check at every target: the line of the one with the least margin.
Check LeastMargin(const std::vector<VerifyTarget>& targets,
                  const std::function<Check(const VerifyTarget&)>& check) {
  Check worst;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const Check s = check(targets[k]);
    if (k == 0 || s.status == CheckStatus::kSkipped || !(s.margin >= worst.margin)) worst = s;
    if (s.status == CheckStatus::kSkipped) break;
  }
  if (targets.size() > 1)
    worst.note += "; the least margin of " + std::to_string(targets.size()) + " targets";
  return worst;
}

// ---- energy_decrease -------------------------------------------------------------------------

void CheckEnergy(const Plant& plant, const Controller& c, const std::vector<Vec>& targets,
                 const VerifyOptions& opt, std::vector<Check>& out) {
  const std::string quantity = "max rise of H_d above its running minimum";
  // Theorem 1 needs positive gains (not alpha > 1, nor C1: violating C1 is what it may expose).
  if (AnyFailed(out, "positive")) {
    out.push_back(
        Skipped("energy_decrease", "all", quantity, "not simulated: a gain is not positive"));
    return;
  }
  const Plant ideal = plant.Ideal();
  SimOptions sim;
  sim.mode = SimMode::kContinuous;
  std::vector<Scenario> runs;
  for (const Vec& t : targets) {
    Scenario s;
    s.name = "step to " + VecText(t);
    s.target = t;
    s.duration = opt.duration;
    runs.push_back(s);
  }
  std::mt19937 rng(opt.seed);
  std::uniform_real_distribution<double> dq(-1.0, 1.0), dv(-1.0, 1.0);
  for (int k = 0; k < opt.random_states; ++k) {
    Scenario s = runs.front();
    s.name = "random state " + std::to_string(k + 1) + " (seed " + std::to_string(opt.seed) + ")";
    s.initial_q = plant.Equilibrium(s.target);
    s.initial_v = Vec::Zero(plant.n());
    for (int i = 0; i < plant.n(); ++i) s.initial_q[i] += dq(rng), s.initial_v[i] = dv(rng);
    runs.push_back(s);
  }
  // The run whose rise exceeds its own tolerance most.
  double worst_excess = -kInf, worst = 0.0, tol = 0.0;
  std::string worst_run;
  SimResult r;
  for (const Scenario& s : runs) {
    Simulate(ideal, c, s, sim, r);
    if (!r.summary.usable()) {
      Check fail = Compare("energy_decrease", "all", quantity, kInf, "<=", 0.0, "J", "tol");
      fail.note = s.name + ": " + r.summary.message;
      out.push_back(fail);
      return;
    }
    const std::vector<double>& Hd = r.trajectory.Hd;
    double rise = 0.0, running_min = kInf, scale = 0.0;
    for (double h : Hd) {
      running_min = std::min(running_min, h);
      rise = std::max(rise, h - running_min);
      scale = std::max(scale, std::abs(h));
    }
    const double t = opt.energy_rel_tolerance * scale + 1e-12;
    if (rise - t > worst_excess) worst_excess = rise - t, worst = rise, tol = t, worst_run = s.name;
  }
  Check cert = Compare("energy_decrease", "all", quantity, worst, "<=", tol, "J", "tol");
  std::ostringstream note;
  note << "falsification test, not a proof: " << runs.size() << " runs of " << Num(opt.duration)
       << " s on the ideal model (continuous RK4); worst: " << worst_run;
  cert.note = note.str();
  out.push_back(cert);
}

// ---- PID -------------------------------------------------------------------------------------

void CheckPidGains(const Plant& plant, const Controller& c, const VerifyOptions& opt,
                   std::vector<Check>& out) {
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  for (int i = 0; i < plant.m(); ++i) {
    const std::string joint = plant.coordinates[plant.l() + i];
    out.push_back(Compare("positive", joint, "G_P", c.G_P[i], ">=", 0.0, fu + "/" + pu));
    out.push_back(Compare("positive", joint, "G_D", c.G_D[i], ">=", 0.0, fu + " s/" + pu));
    out.push_back(Compare("positive", joint, "G_I", c.G_I[i], ">=", 0.0, fu + "/(" + pu + " s)"));
    out.push_back(
        Compare("positive", joint, "derivative_cutoff", c.derivative_cutoff[i], ">", 0.0, "rad/s"));
    if (opt.mode == SimMode::kSampled) {
      out.push_back(Compare("derivative_filter", joint, "cut-off", c.derivative_cutoff[i], "<",
                            M_PI * opt.sample_rate, "rad/s", "Nyquist pi f_s"));
    } else {
      out.push_back(Skipped("derivative_filter", joint, "cut-off",
                            "a continuous controller has no Nyquist limit"));
    }
  }
}

// The PID's static balance without dry friction: links at rest (grad_{q_u} V_f = 0), and per
// motor e_i = 0 where the integral acts (G_I > 0), else grad_{q_a,i} V_f = -G_P,i e_i.
Check PidEquilibrium(const Plant& plant, const Controller& c, const VerifyTarget& t) {
  const int n = plant.n(), l = plant.l();
  const Vec q_star = FullTarget(plant, t);
  const std::string at = "q_a*=" + VecText(t.q_a), pu = plant.PositionUnit();
  const Vec u_star = CompensationAt(c, plant, t.q_a);
  auto balance = [&](const Eigen::VectorXd& x) {
    const Vec q = x;
    const Vec g = ShapedGradient(plant, q, u_star);
    Eigen::VectorXd r(n);
    r.head(l) = g.head(l);
    for (int i = 0; i < plant.m(); ++i) {
      const double e = q[l + i] - t.q_a[i];
      r[l + i] = c.G_I[i] > 0.0 ? e : g[l + i] + c.G_P[i] * e;
    }
    return r;
  };
  Eigen::VectorXd z = q_star;
  const bool found = NewtonRoot(balance, z);
  const double offset = found ? (z - Eigen::VectorXd(q_star)).cwiseAbs().maxCoeff() : kInf;
  Check k = Compare("equilibrium", at, "|q_eq - q*| without dry friction", offset,
                    "<=", kOffsetTolerance, pu);
  if (!found) {
    k.note = "Newton's method found no static balance near q*";
  } else if (k.status == CheckStatus::kFail) {
    k.note = "the loop settles at q - q* = " + VecText(Vec(z - Eigen::VectorXd(q_star))) + " " +
             pu + " (" + UnbalancedForces(plant, c, t.q_a, q_star, n) +
             "; no integral action where G_I = 0)";
  } else {
    k.note = c.gravity_compensation ? "u* compensates the potential, or integral action"
                                    : "integral action or no constant force";
  }
  return k;
}

std::vector<Vec> QaTargets(const std::vector<VerifyTarget>& targets) {
  std::vector<Vec> out;
  for (const VerifyTarget& t : targets) out.push_back(t.q_a);
  return out;
}

}  // namespace

VerifyReport Verify(const Plant& plant, const Controller& controller,
                    const std::vector<VerifyTarget>& targets,
                    const std::vector<Scenario>& scenarios, const VerifyOptions& options) {
  options.Validate();
  if (targets.empty()) throw InputError("verify needs at least one target");
  if (controller.m() != plant.m()) {
    throw InputError("the controller has " + std::to_string(controller.m()) +
                     " joints; the plant has " + std::to_string(plant.m()) + " inputs");
  }
  for (const VerifyTarget& t : targets) {
    if (t.q_a.size() != plant.m() || (t.q.size() != 0 && t.q.size() != plant.n())) {
      throw InputError("a verify target needs " + std::to_string(plant.m()) +
                       " entries (q_a*) or " + std::to_string(plant.n()) + " (q*)");
    }
  }
  VerifyReport report;
  std::vector<Check>& out = report.checks;
  if (controller.type == ControllerType::kPid) {
    CheckPidGains(plant, controller, options, out);
    for (const VerifyTarget& t : targets)
      CheckAssignable(plant, controller, t, "q_a*=" + VecText(t.q_a), out);
    out.push_back(LeastMargin(
        targets, [&](const VerifyTarget& t) { return PidEquilibrium(plant, controller, t); }));
    CheckPidRegime(plant, controller, scenarios, options, out);
    out.push_back(LeastMargin(targets, [&](const VerifyTarget& t) {
      return LoopStability(plant, controller, t.q_a, options);
    }));
    out.push_back(
        Skipped("energy_decrease", "all", "H_d", "a PID has no H_d: Theorem 1 does not apply"));
    return report;
  }
  CheckGains(plant, controller, targets, out);
  CheckC1(plant, controller, out);
  const GravityInfo gravity = GravityInfoOf(plant, options.gravity_poses);
  for (const VerifyTarget& t : targets) {
    CheckAssignable(plant, controller, t, "q_a*=" + VecText(t.q_a), out);
    CheckTarget(plant, controller, t, gravity, out);
  }
  if (controller.type == ControllerType::kLag) {
    CheckLagRegime(plant, controller, scenarios, gravity, out, out);
  } else {
    out.push_back(
        Skipped("input_regime", "all", "|u|", "bounded by construction: (32), see input_bound"));
  }
  out.push_back(LeastMargin(targets, [&](const VerifyTarget& t) {
    return LoopStability(plant, controller, t.q_a, options);
  }));
  CheckEnergy(plant, controller, QaTargets(targets), options, out);
  return report;
}

VerifyReport Verify(const Plant& plant, const Controller& controller,
                    const std::vector<Vec>& targets, const VerifyOptions& options) {
  std::vector<VerifyTarget> t;
  std::vector<Scenario> steps;
  for (const Vec& qa : targets) {
    t.push_back({qa, Vec()});
    Scenario s;
    s.name = "step to " + VecText(qa);
    s.target = qa;
    steps.push_back(s);
  }
  return Verify(plant, controller, t, steps, options);
}

}  // namespace pbtune
