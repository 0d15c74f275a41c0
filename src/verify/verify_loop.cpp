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
#include "pbtune/sim/loop_stability.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {
namespace verify_detail {

using detail::Num;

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

}  // namespace verify_detail
}  // namespace pbtune
