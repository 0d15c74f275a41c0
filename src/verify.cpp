#include "pbtune/verify.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <sstream>

#include "pbtune/error.hpp"
#include "pbtune/metrics.hpp"
#include "pbtune/simulator.hpp"

namespace pbtune {

const char* ToString(CheckStatus status) {
  switch (status) {
    case CheckStatus::kPass: return "PASS";
    case CheckStatus::kFail: return "FAIL";
    case CheckStatus::kSkipped: return "SKIP";
  }
  return "?";
}

bool VerifyReport::passed() const { return failures() == 0; }

int VerifyReport::failures() const {
  int n = 0;
  for (const Check& c : checks) n += c.status == CheckStatus::kFail;
  return n;
}

namespace {

// A comparison check; non-finite values fail.
Check Compare(std::string id, std::string joint, std::string quantity, double value,
              const std::string& relation, double bound, std::string unit) {
  Check c{std::move(id), std::move(joint), std::move(quantity), value, relation, bound, 0.0,
          std::move(unit), CheckStatus::kPass, ""};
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
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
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

// H_d(q, p, x_c) = 1/2 p^T M(q)^{-1} p + V(q) + Hbar(q_a - q_a*, x_c).
double ClosedLoopEnergy(const Plant& plant, const Controller& c, const Vec& qa_star,
                        const Eigen::VectorXd& xi) {
  const int n = plant.n(), m = plant.m();
  const Vec q = xi.head(n), p = xi.segment(n, n);
  const Vec zero = Vec::Zero(n);
  const Vec v = MassMatrix(plant.params, q).ldlt().solve(p);
  double e[kMaxDof], xc[kMaxDof];
  for (int i = 0; i < m; ++i) e[i] = q[plant.l() + i] - qa_star[i], xc[i] = xi[2 * n + i];
  return 0.5 * p.dot(v) + Energy(plant.params, q, zero) + c.Storage(xc, e);
}

// Central second differences of H_d at xi* (step h in every coordinate).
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

void CheckGains(const Plant& plant, const Controller& c, std::vector<Check>& out) {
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
    if (!(c.lag.K_P[i] > c.lag.K_I[i])) lag.status = CheckStatus::kFail;  // alpha < 0 or inf
    out.push_back(lag);
  }
  // Corollary 1 needs D diagonal.
  const Mat& D = plant.params.damping;
  const bool diagonal = (D - Mat(D.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  for (int i = 0; i < m; ++i) {
    const std::string joint = plant.coordinates[plant.l() + i];
    const double da = D(plant.l() + i, plant.l() + i);
    if (diagonal) {
      out.push_back(Compare("corollary1", joint, "R_c vs 1/D_a", c.lag.R_c[i], ">",
                            da > 0 ? 1.0 / da : std::numeric_limits<double>::infinity(), rc_unit));
    } else {
      out.push_back(Skipped("corollary1", joint, "R_c vs 1/D_a",
                            "D is not diagonal: condition C1 below is the test"));
    }
  }
  if (c.type == ControllerType::kSaturatedLag) {
    const Vec bound = c.SaturationBound();
    const LagGains lin = c.Linearised();
    for (int i = 0; i < m; ++i) {
      const std::string joint = plant.coordinates[plant.l() + i];
      const double limit = plant.actuator.limit[i];
      if (std::isfinite(limit)) {
        out.push_back(Compare("input_bound", joint, "K_P alpha_1 + K_I alpha_2", bound[i], "<=",
                              limit, fu));
      } else {
        out.push_back(Skipped("input_bound", joint, "K_P alpha_1 + K_I alpha_2",
                              "the plant has no actuator limit for " + joint));
      }
      out.push_back(Compare("linearised_lag", joint, "K_P a1 b1 - K_I a2 b2",
                            lin.K_P[i] - lin.K_I[i], ">", 0.0, gain_unit));
    }
  }
  // C1 on the whole damping structure: [[D, G], [G^T, R_c]].
  const int n = plant.n();
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(n + m, n + m);
  C1.topLeftCorner(n, n) = D;
  for (int i = 0; i < m; ++i) {
    C1(plant.l() + i, n + i) = C1(n + i, plant.l() + i) = 1.0;
    C1(n + i, n + i) = c.lag.R_c[i];
  }
  if (C1.allFinite()) {
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C1).eigenvalues().minCoeff();
    Check c1 = Compare("C1", "all", "lambda_min([[D, G], [G^T, R_c]])", lmin, ">", 0.0, "mixed");
    // The Cholesky factorisation is the test; the eigenvalue is the margin.
    if (C1.llt().info() != Eigen::Success) c1.status = CheckStatus::kFail;
    out.push_back(c1);
  } else {
    Check c1 = Compare("C1", "all", "lambda_min([[D, G], [G^T, R_c]])",
                       std::numeric_limits<double>::quiet_NaN(), ">", 0.0, "mixed");
    c1.note = "R_c is not finite";
    out.push_back(c1);
  }
}

void CheckEquilibria(const Plant& plant, const Controller& c, const std::vector<Vec>& targets,
                     std::vector<Check>& out) {
  for (const Vec& target : targets) {
    const std::string at = "at q_a* = " + VecText(target);
    const Vec q_star = plant.Equilibrium(target);
    const Vec grad = PotentialGradient(plant.params, q_star);
    out.push_back(Compare("assignable", "all", "|grad_{q_u} V(q*)| " + at,
                          plant.l() > 0 ? grad.head(plant.l()).norm() : 0.0, "<=", 1e-9,
                          plant.ForceUnit()));
    if (!AllFinite(c)) {
      out.push_back(Skipped("C2", "all", "lambda_min(Hess H_d) " + at, "gains are not finite"));
      continue;
    }
    const Eigen::MatrixXd H = EnergyHessian(plant, c, q_star, target);
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff();
    out.push_back(Compare("C2", "all", "lambda_min(Hess H_d) " + at, lmin, ">", 0.0, "mixed"));
  }
}

void CheckEnergy(const Plant& plant, const Controller& c, const std::vector<Vec>& targets,
                 const VerifyOptions& opt, std::vector<Check>& out) {
  const std::string quantity = "max rise of H_d above its running minimum";
  // Theorem 1 needs positive gains (not alpha > 1, nor C1: violating C1 is what it may expose).
  for (const Check& k : out) {
    if (k.id == "positive" && k.status == CheckStatus::kFail) {
      out.push_back(Skipped("energy_certificate", "all", quantity,
                            "not simulated: a gain is not positive"));
      return;
    }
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
  double worst_excess = -std::numeric_limits<double>::infinity(), worst = 0.0, tol = 0.0;
  std::string worst_run;
  SimResult r;
  for (const Scenario& s : runs) {
    Simulate(ideal, c, s, sim, r);
    if (!r.summary.usable()) {
      Check fail = Compare("energy_certificate", "all", quantity,
                           std::numeric_limits<double>::infinity(), "<=", 0.0, "J");
      fail.note = s.name + ": " + r.summary.message;
      out.push_back(fail);
      return;
    }
    const Metrics m = ComputeMetrics(ideal, s, r, MetricOptions{std::min(1.0, opt.duration), 0.02});
    const double t = opt.energy_rel_tolerance * m.energy_initial + 1e-12;
    if (m.energy_max_increase - t > worst_excess) {
      worst_excess = m.energy_max_increase - t;
      worst = m.energy_max_increase, tol = t, worst_run = s.name;
    }
  }
  Check cert = Compare("energy_certificate", "all", quantity, worst, "<=", tol, "J");
  std::ostringstream note;
  note << runs.size() << " runs of " << opt.duration << " s on the ideal model; worst: " << worst_run;
  cert.note = note.str();
  out.push_back(cert);
}

void CheckPid(const Plant& plant, const Controller& c, const VerifyOptions& opt,
              std::vector<Check>& out) {
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  for (int i = 0; i < plant.m(); ++i) {
    const std::string joint = plant.coordinates[plant.l() + i];
    out.push_back(Compare("positive", joint, "G_P", c.G_P[i], ">=", 0.0, fu + "/" + pu));
    out.push_back(Compare("positive", joint, "G_D", c.G_D[i], ">=", 0.0, fu + " s/" + pu));
    out.push_back(Compare("positive", joint, "G_I", c.G_I[i], ">=", 0.0, fu + "/(" + pu + " s)"));
    out.push_back(Compare("positive", joint, "derivative_cutoff", c.derivative_cutoff[i], ">", 0.0,
                          "rad/s"));
    out.push_back(Compare("derivative_filter", joint, "cut-off vs Nyquist pi f_s",
                          c.derivative_cutoff[i], "<", M_PI * opt.sample_rate, "rad/s"));
  }
  out.push_back(Skipped("energy_certificate", "all", "H_d",
                        "no passivity certificate exists for a PID (Theorem 1 does not apply)"));
}

}  // namespace

VerifyReport Verify(const Plant& plant, const Controller& controller, const std::vector<Vec>& targets,
                    const VerifyOptions& options) {
  if (targets.empty()) throw InputError("verify needs at least one target");
  if (controller.m() != plant.m()) {
    throw InputError("the controller has " + std::to_string(controller.m()) +
                     " joints; the plant has " + std::to_string(plant.m()) + " inputs");
  }
  VerifyReport report;
  if (controller.type == ControllerType::kPid) {
    CheckPid(plant, controller, options, report.checks);
    return report;
  }
  CheckGains(plant, controller, report.checks);
  CheckEquilibria(plant, controller, targets, report.checks);
  CheckEnergy(plant, controller, targets, options, report.checks);
  return report;
}

}  // namespace pbtune
