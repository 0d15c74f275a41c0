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

Check Compare(std::string id, std::string joint, std::string quantity, double value,
              const std::string& relation, double bound, std::string unit, std::string bound_name) {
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

}  // namespace verify_detail
}  // namespace pbtune
