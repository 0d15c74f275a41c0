#include "pbtune/tune/tuner.hpp"

#include <nlopt.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>

#include "pbtune/error.hpp"
#include "pbtune/model/equilibrium.hpp"
#include "pbtune/sim/loop_stability.hpp"

namespace pbtune {

namespace {

// Hess V(q) by central differences of the analytic gradient (gravity plus springs; the constant
// forces are linear and have none), symmetrised.
Mat PotentialHessian(const Plant& plant, const Vec& q) {
  const int n = plant.n();
  Mat H(n, n);
  for (int k = 0; k < n; ++k) {
    const double h = 1e-6 * (1.0 + std::abs(q[k]));
    Vec a = q, b = q;
    a[k] += h, b[k] -= h;
    H.col(k) = (PotentialGradient(plant.params, a) - PotentialGradient(plant.params, b)) / (2 * h);
  }
  return 0.5 * (H + H.transpose());
}

}  // namespace

DesignSpace::DesignSpace(const TuneSpec& spec) : spec_(spec) {
  for (int i = 0; i < static_cast<int>(spec.variables.size()); ++i) {
    if (!spec.variables[i].fixed) free_.push_back(i);
  }
  const Plant& p = spec.plant;
  room_ = Vec::Zero(p.m());
  const bool lag_laws = spec.family != ControllerType::kPid;
  const bool chain = p.params.family == PlantFamily::kChain;
  const bool sampled = spec.simulation.mode == SimMode::kSampled;
  // Only gravity_compensation of the controller enters the loop's plant part (u*).
  Controller compensation;
  compensation.gravity_compensation = spec.gravity_compensation;
  for (const TuneScenario& ts : spec.scenarios) {
    const std::vector<Vec> targets = TargetsOf(ts.scenario);
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const std::string at =
          ts.scenario.name +
          (targets.size() > 1 ? " set point " + std::to_string(k + 1) : std::string());
      if (sampled) {
        loops_.push_back({"loop_stability " + at, LoopPlantAt(p, compensation, targets[k], true,
                                                              1.0 / spec.simulation.sample_rate)});
      }
      if (!lag_laws) continue;
      const Vec q_star = p.Equilibrium(targets[k]);
      if (spec.gravity_compensation) { room_ = room_.cwiseMax(StaticInput(p, q_star).cwiseAbs()); }
      if (chain) {
        curvature_.push_back(
            {"C2 " + at, PotentialHessian(p, q_star), PotentialEnergy(p.params, q_star)});
      }
    }
  }
  if (!lag_laws || !chain) return;
  // C3 where verify decides it (verify.cpp): gravity with curvature (k_g_bar > 0; else V is
  // convex and C3 holds for every positive gain).
  GravityBound bound = BoundGravityStiffness(p.params.chain.chain);
  if (!(bound.k_g_bar > 0.0)) return;
  if (spec.family == ControllerType::kLag) {
    c3_ = std::move(bound);
  } else {
    notes_.push_back(
        "no C3 constraint: for the saturated lag (30) verify makes only C2's local statement "
        "(C3 SKIP), since phi_1'' = K_P a1 b1 sech^2(b1 e) -> 0 for large errors leaves W not "
        "convex where gravity's Hessian is negative; the design's minimum at xi* is strict "
        "(C2), not shown global");
  }
}

namespace {

// y = log(value), alpha: y = log(alpha - 1).
double ToSearch(const DesignVariable& v, double value) {
  return v.name == "alpha" ? std::log(value - 1.0) : std::log(value);
}
double FromSearch(const DesignVariable& v, double y) {
  return v.name == "alpha" ? 1.0 + std::exp(y) : std::exp(y);
}

}  // namespace

std::vector<double> DesignSpace::Lower() const {
  std::vector<double> y;
  for (int i : free_) y.push_back(ToSearch(spec_.variables[i], spec_.variables[i].lower));
  return y;
}
std::vector<double> DesignSpace::Upper() const {
  std::vector<double> y;
  for (int i : free_) y.push_back(ToSearch(spec_.variables[i], spec_.variables[i].upper));
  return y;
}
std::vector<double> DesignSpace::Initial() const {
  std::vector<double> y;
  for (int i : free_) y.push_back(ToSearch(spec_.variables[i], spec_.variables[i].initial));
  return y;
}

std::vector<double> DesignSpace::Values(const std::vector<double>& y) const {
  std::vector<double> values;
  for (const DesignVariable& v : spec_.variables) values.push_back(v.initial);
  for (std::size_t k = 0; k < free_.size(); ++k) {
    const DesignVariable& v = spec_.variables[free_[k]];
    // Clamp to the bounds: NLopt may step a rounding error outside them.
    values[free_[k]] = std::clamp(FromSearch(v, y[k]), v.lower, v.upper);
  }
  return values;
}

Controller DesignSpace::ToController(const std::vector<double>& y) const {
  const std::vector<double> values = Values(y);
  const int m = spec_.plant.m();
  auto get = [&](const std::string& name) {
    Vec out(m);
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (spec_.variables[i].name == name) out[spec_.variables[i].joint] = values[i];
    }
    return out;
  };
  Controller c;
  if (spec_.family == ControllerType::kPid) {
    c = MakePid(get("G_P"), get("G_D"), get("G_I"), get("derivative_cutoff"),
                spec_.plant.actuator.limit, spec_.anti_windup);
  } else {
    const LagGains g = GainsFromShape({get("K"), get("T"), get("alpha")});
    c = spec_.family == ControllerType::kLag
            ? MakeLag(g)
            : MakeSaturatedLag(g, get("alpha_1"), get("alpha_2"), get("beta_1"), get("beta_2"));
  }
  c.gravity_compensation = spec_.gravity_compensation;
  return c;
}

std::vector<Constraint> DesignSpace::Constraints(const Controller& c) const {
  std::vector<Constraint> out;
  if (c.type == ControllerType::kPid) {
    AppendLoopStability(c, out);
    return out;
  }
  const Plant& p = spec_.plant;
  const Mat& D = p.params.damping;
  const double margin = 1.0 + spec_.corollary1_margin;
  const bool diagonal = (D - Mat(D.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  for (int i = 0; i < p.m(); ++i) {
    const std::string joint = p.coordinates[p.l() + i];
    if (diagonal) {
      const double da = D(p.l() + i, p.l() + i);
      out.push_back({"corollary1 " + joint, std::log(margin / (c.lag.R_c[i] * da)), false,
                     c.lag.R_c[i], ">=", margin / da,
                     p.PositionUnit() + std::string("/(") + p.ForceUnit() + " s)"});
    }
  }
  if (!diagonal) {
    // The Schur complement of C1's R_c block (header): the same sign as its lambda_min, in D's
    // unit, scaled to O(1) for the search.
    Mat S = D;
    for (int i = 0; i < p.m(); ++i) S(p.l() + i, p.l() + i) -= margin / c.lag.R_c[i];
    const double lmin = Eigen::SelfAdjointEigenSolver<Mat>(S).eigenvalues().minCoeff();
    out.push_back({"C1", -lmin / D.diagonal().maxCoeff(), true, lmin, ">", 0.0,
                   p.ForceUnit() + std::string(" s/") + p.PositionUnit()});
  }
  if (c.type == ControllerType::kSaturatedLag) {
    const Vec bound = c.SaturationBound();
    const LagGains lin = c.Linearised();
    for (int i = 0; i < p.m(); ++i) {
      const std::string joint = p.coordinates[p.l() + i];
      if (std::isfinite(p.actuator.limit[i])) {
        // Without compensation the room is 0 and the value the plain (32), bit for bit.
        const double need = spec_.gravity_compensation ? bound[i] + room_[i] : bound[i];
        out.push_back({"input_bound " + joint, std::log(need / p.actuator.limit[i]), false, need,
                       "<=", p.actuator.limit[i], p.ForceUnit()});
      }
      out.push_back({"linearised_lag " + joint, std::log(lin.K_I[i] / lin.K_P[i]), true,
                     lin.K_P[i] - lin.K_I[i], ">", 0.0,
                     p.ForceUnit() + std::string("/") + p.PositionUnit()});
    }
  }
  if (c3_) {
    // verify's C3 for the lag (22): the same function, quantity and bound.
    double least = 0.0;
    int joint = -1;
    const double convexity =
        ConvexityMargin(p.params.chain, *c3_, Eigen::VectorXd(c.lag.K_P), least, joint);
    out.push_back({"C3", std::isfinite(convexity) ? -convexity / c3_->k_g_bar : 1e6, true,
                   convexity, ">", 0.0, p.ForceUnit() + std::string("/") + p.PositionUnit()});
  }
  if (!curvature_.empty()) {
    // The law's Hessian at e = 0, x_c = 0 (header), then Hess V(q*) per target.
    const int n = p.n(), m = p.m();
    const LagGains lin = c.Linearised();
    Eigen::MatrixXd law = Eigen::MatrixXd::Zero(n + m, n + m);
    for (int i = 0; i < m; ++i) {
      const int a = p.l() + i, x = n + i;
      law(a, a) = lin.K_P[i] + lin.K_I[i];
      law(a, x) = law(x, a) = -lin.K_I[i];
      law(x, x) = lin.K_I[i];
    }
    for (const Curvature& k : curvature_) {
      Eigen::MatrixXd H = law;
      H.topLeftCorner(n, n) += k.hess_v;
      const double scale = H.cwiseAbs().maxCoeff();
      const double floor = 1e-6 * (1.0 + std::abs(k.energy)) + 1e-8 * scale;
      const double lmin =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff();
      out.push_back({k.name, (floor - lmin) / scale, true, lmin, ">", floor,
                     p.ForceUnit() + std::string("/") + p.PositionUnit()});
    }
  }
  AppendLoopStability(c, out);
  return out;
}

void DesignSpace::AppendLoopStability(const Controller& c, std::vector<Constraint>& out) const {
  const double rate = spec_.simulation.sample_rate;
  for (const SampledLoop& k : loops_) {
    // verify's loop_stability (sim/loop_stability.hpp); the value is about minus the slowest
    // mode's decay rate in 1/s, finite (a non-finite loop counts as far outside).
    const double rho = LoopGrowth(LoopMatrix(k.plant, c, true, 1.0 / rate), true);
    const double g = std::isfinite(rho) ? (rho - 1.0 + kLoopMarginal) * rate : 1e6;
    out.push_back({k.name, g, true, 1.0 - rho, ">", kLoopMarginal, "1"});
  }
}

namespace {

using Clock = std::chrono::steady_clock;

// The search's state: every evaluation goes through Evaluate(), which checks the constraints
// itself, keeps the best feasible design and reports progress.
class Search {
 public:
  Search(const TuneSpec& spec, const TuneCallbacks& cb)
      : spec_(spec), space_(spec), evaluator_(spec, spec.search.threads), cb_(cb),
        start_(Clock::now()) {}

  struct Entry {
    std::vector<double> y;
    Evaluation eval;
    std::vector<Constraint> constraints;
    bool feasible{false};
    double violation{0.0};
  };

  const Entry& Evaluate(const std::vector<double>& y) {
    for (const Entry& e : cache_) {
      if (e.y == y) return e;
    }
    Entry e;
    e.y = y;
    const Controller c = space_.ToController(y);
    e.constraints = space_.Constraints(c);
    e.eval = evaluator_.Evaluate(c);
    for (std::size_t r = 0; r < spec_.requirements.size(); ++r) {
      const Requirement& q = spec_.requirements[r];
      const double value = (e.eval.requirement_values[r] + 1.0) * q.bound;
      e.constraints.push_back({std::string("requirement ") + ToString(q.metric) + " in " +
                                   spec_.scenarios[q.scenario].scenario.name,
                               e.eval.requirement_values[r], false, value, "<=", q.bound,
                               UnitOf(q.metric)});
    }
    e.feasible = e.eval.ok;
    e.violation = -std::numeric_limits<double>::infinity();
    for (const Constraint& k : e.constraints) {
      e.feasible = e.feasible && k.holds();
      e.violation = std::max(e.violation, k.value);
    }
    ++evaluations_;
    if (e.feasible && (!best_ || e.eval.cost < best_->eval.cost)) best_ = e;
    if (e.feasible && std::string(stage_) == "global") KeepElite(e);
    if (!e.feasible && e.eval.ok &&
        (!least_violating_ || e.violation < least_violating_->violation)) {
      least_violating_ = e;
    }
    if (cb_.record) {
      EvaluationRecord rec{evaluations_, stage_,        space_.Values(y), e.eval.ok,
                           e.eval.cost,  e.constraints, e.feasible};
      cb_.record(rec);
    }
    if (cb_.progress) {
      TuneProgress p;
      p.evaluations = evaluations_;
      p.budget = spec_.search.max_evaluations;
      p.stage = stage_;
      p.feasible_found = best_.has_value();
      p.best_cost = best_ ? best_->eval.cost : 0.0;
      p.violation = e.constraints.empty() ? 0.0 : e.violation;
      p.elapsed = Elapsed();
      cb_.progress(p);
    }
    cache_[next_slot_] = std::move(e);
    const Entry& stored = cache_[next_slot_];
    next_slot_ = (next_slot_ + 1) % cache_.size();
    return stored;
  }

  // NLopt's objective: the cost, or a large finite penalty for a diverged design.
  static double Objective(unsigned n, const double* x, double* /*grad*/, void* data) {
    Search& s = *static_cast<Search*>(data);
    double f = HUGE_VAL;
    s.Guarded([&] {
      const Entry& e = s.Evaluate(std::vector<double>(x, x + n));
      f = e.eval.ok ? e.eval.cost : 1e6;
    });
    return f;
  }
  static void Constraints(unsigned m, double* result, unsigned n, const double* x, double* /*grad*/,
                          void* data) {
    Search& s = *static_cast<Search*>(data);
    for (unsigned i = 0; i < m; ++i) result[i] = HUGE_VAL;
    s.Guarded([&] {
      const Entry& e = s.Evaluate(std::vector<double>(x, x + n));
      for (unsigned i = 0; i < m; ++i) {
        const Constraint& k = e.constraints[i];
        // A strict constraint must hold with room to spare: NLopt treats <= 0 as feasible.
        result[i] = std::isfinite(k.value) ? k.value + (k.strict ? 1e-9 : 0.0) : 1e6;
      }
    });
  }

  // Runs fn inside NLopt's callbacks. NLopt's C++ wrapper would turn an exception into a
  // generic failure code; instead the first one is kept, the search is forced to stop, and
  // RunStage rethrows it. A raised stop flag stops the search the same way, without an error.
  template <typename Fn>
  void Guarded(Fn&& fn) {
    if (error_ || interrupted_) return;
    if (cb_.stop && cb_.stop->load()) {
      interrupted_ = true;
      if (opt_) opt_->force_stop();
      return;
    }
    try {
      fn();
    } catch (...) {
      error_ = std::current_exception();
      if (opt_) opt_->force_stop();
    }
  }

  void RunStage(nlopt::algorithm algorithm, const char* stage, int budget, std::vector<double>& y,
                double time_left) {
    if (budget <= 0 || space_.size() == 0) return;
    stage_ = stage;
    nlopt::opt opt(algorithm, static_cast<unsigned>(space_.size()));
    opt.set_lower_bounds(space_.Lower());
    opt.set_upper_bounds(space_.Upper());
    opt.set_min_objective(&Search::Objective, this);
    const unsigned nc = static_cast<unsigned>(ConstraintCount());
    if (nc > 0)
      opt.add_inequality_mconstraint(&Search::Constraints, this, std::vector<double>(nc, 0.0));
    opt.set_maxeval(budget);
    if (time_left > 0.0) opt.set_maxtime(time_left);
    if (algorithm == nlopt::LN_COBYLA) {
      opt.set_xtol_rel(spec_.search.xtol_rel);
      std::vector<double> step;
      const auto lo = space_.Lower(), hi = space_.Upper();
      for (int i = 0; i < space_.size(); ++i) step.push_back(std::max(1e-3, 0.1 * (hi[i] - lo[i])));
      opt.set_initial_step(step);
    }
    double f = 0.0;
    opt_ = &opt;
    try {
      opt.optimize(y, f);
    } catch (const nlopt::roundoff_limited&) {
      // The best point so far stands.
    } catch (const nlopt::forced_stop&) {
      // Guarded() stopped it: an error (rethrown below) or the stop flag.
    } catch (const std::runtime_error&) {
      // NLopt's generic failure: the search keeps what it found.
    }
    opt_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

  // The best distinct feasible designs of the global stage: the local stage's starts. Two designs
  // are the same basin when every coordinate is within 5 % of its range.
  void KeepElite(const Entry& e) {
    const auto lo = space_.Lower(), hi = space_.Upper();
    for (Entry& x : elite_) {
      bool near = true;
      for (std::size_t i = 0; i < e.y.size() && near; ++i) {
        near = std::abs(e.y[i] - x.y[i]) <= 0.05 * (hi[i] - lo[i]);
      }
      if (near) {
        if (e.eval.cost < x.eval.cost) x = e;
        return;
      }
    }
    elite_.push_back(e);
    std::sort(elite_.begin(), elite_.end(),
              [](const Entry& a, const Entry& b) { return a.eval.cost < b.eval.cost; });
    if (elite_.size() > 8) elite_.pop_back();
  }

  int ConstraintCount() {
    return static_cast<int>(space_.Constraints(space_.ToController(space_.Initial())).size() +
                            spec_.requirements.size());
  }
  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  const TuneSpec& spec_;
  DesignSpace space_;
  Evaluator evaluator_;
  const TuneCallbacks& cb_;
  Clock::time_point start_;
  std::array<Entry, 4> cache_;
  std::size_t next_slot_{0};
  int evaluations_{0};
  const char* stage_{"global"};
  std::optional<Entry> best_;
  std::optional<Entry> least_violating_;
  std::vector<Entry> elite_;
  nlopt::opt* opt_{nullptr};  // the stage running, for force_stop
  std::exception_ptr error_;  // the first exception thrown inside NLopt's callbacks
  bool interrupted_{false};   // cb_.stop was seen
};

}  // namespace

TuneResult Tune(const TuneSpec& spec, const TuneCallbacks& callbacks) {
  Search search(spec, callbacks);
  const SearchOptions& o = spec.search;
  TuneResult result;
  result.notes = search.space_.Notes();
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  result.algorithm = "NLopt " + std::to_string(major) + "." + std::to_string(minor) + "." +
                     std::to_string(bugfix) + " GN_ISRES + LN_COBYLA";
  std::vector<double> y = search.space_.Initial();
  search.Evaluate(y);  // the user's start is always considered
  auto stopped = [&] { return search.interrupted_ || (callbacks.stop && callbacks.stop->load()); };
  const int global_budget = static_cast<int>(std::lround(o.global_fraction * o.max_evaluations));
  nlopt::srand(o.seed);
  auto time_left = [&] {
    return o.max_time > 0 ? std::max(1e-3, o.max_time - search.Elapsed()) : 0.0;
  };
  if (!stopped())
    search.RunStage(nlopt::GN_ISRES, "global", global_budget - search.evaluations_, y, time_left());
  result.global_evaluations = search.evaluations_;
  // Local refinement: COBYLA from the best distinct feasible designs in turn (the least
  // violating one when none is feasible yet), while evaluations remain.
  std::vector<std::vector<double>> starts;
  for (const auto& e : search.elite_) starts.push_back(e.y);
  if (starts.empty())
    starts.push_back(search.best_              ? search.best_->y
                     : search.least_violating_ ? search.least_violating_->y
                                               : y);
  for (std::vector<double>& start : starts) {
    const int left = o.max_evaluations - search.evaluations_;
    if (left < 2 * (search.space_.size() + 1)) break;  // too few for a simplex
    if (o.max_time > 0 && search.Elapsed() >= o.max_time) break;
    if (stopped()) break;
    search.RunStage(nlopt::LN_COBYLA, "local", left, start, time_left());
  }
  result.evaluations = search.evaluations_;
  result.elapsed = search.Elapsed();
  if (stopped()) {
    result.status = TuneStatus::kInterrupted;
    result.message = "interrupted after " + std::to_string(result.evaluations) + " evaluations" +
                     (search.best_ ? "" : "; no feasible design found yet");
    if (!search.best_) return result;
  } else if (!search.best_) {
    result.status = TuneStatus::kInfeasible;
    std::string worst;
    if (search.least_violating_) {
      for (const Constraint& k : search.least_violating_->constraints) {
        if (!k.holds()) worst += (worst.empty() ? "" : ", ") + k.name;
      }
    }
    result.message = "no feasible design found in " + std::to_string(result.evaluations) +
                     " evaluations" + (worst.empty() ? "" : "; the closest one breaks " + worst);
    return result;
  }
  if (result.status != TuneStatus::kInterrupted) result.status = TuneStatus::kOk;
  result.feasible_found = true;
  result.controller = search.space_.ToController(search.best_->y);
  result.values = search.space_.Values(search.best_->y);
  result.evaluation = search.best_->eval;
  result.constraints = search.best_->constraints;
  return result;
}

}  // namespace pbtune
