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
#include "pbtune/sim/simulator.hpp"
#include "verify_internal.hpp"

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

using namespace verify_detail;

namespace {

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
