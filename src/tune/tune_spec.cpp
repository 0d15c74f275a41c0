// Names and units of the cost metrics, the design variables of each family, and the rules of
// a tune spec's parts.
#include "pbtune/tune/tune_spec.hpp"

#include <cmath>

#include "format_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/model/equilibrium.hpp"

namespace pbtune {

const char* ToString(CostMetric metric) { return NameIn(kCostMetricNames, metric); }
bool ParseCostMetric(const std::string& name, CostMetric& metric) {
  return ValueIn(kCostMetricNames, name, metric);
}

const char* UnitOf(CostMetric metric) {
  switch (metric) {
    case CostMetric::kSteadyStateError: return "rad";
    case CostMetric::kOvershoot: return "%";
    case CostMetric::kSettlingTime: return "s";
    case CostMetric::kIae: return "rad s";
    case CostMetric::kSaturation: return "1";
    case CostMetric::kInputVariation: return "N m/s";
  }
  return "?";
}

std::vector<std::string> DesignVariableNames(ControllerType family) {
  switch (family) {
    case ControllerType::kLag: return {"K", "T", "alpha"};
    case ControllerType::kSaturatedLag:
      return {"K", "T", "alpha", "alpha_1", "alpha_2", "beta_1", "beta_2"};
    case ControllerType::kPid: return {"G_P", "G_D", "G_I", "derivative_cutoff"};
  }
  return {};
}

namespace {

using detail::Num;

// Runs fn(); an InvalidParameter it throws gets `prefix.` in front of its key.
template <typename Fn>
void Under(const std::string& prefix, Fn&& fn) {
  try {
    fn();
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(prefix + "." + e.key(), e.index(), e.what());
  }
}

bool Finite(double x) { return std::isfinite(x); }

}  // namespace

void DesignVariable::Validate() const {
  const bool alpha = name == "alpha";  // alpha > 1, everything else > 0
  const double floor = alpha ? 1.0 : 0.0;
  const std::string rule = alpha ? "> 1 (a lag)" : "> 0 (searched on a log scale)";
  if (fixed) {
    if (!(lower > floor) || !Finite(lower) || upper != lower || initial != lower) {
      throw InvalidParameter("fixed", joint, name + " must be " + rule + ", got " + Num(lower));
    }
    return;
  }
  if (!(lower > floor) || !Finite(lower)) {
    throw InvalidParameter("min", joint,
                           "min of " + name + " must be " + rule + ", got " + Num(lower));
  }
  if (!(upper >= lower) || !Finite(upper)) {
    throw InvalidParameter(
        "max", joint,
        "max of " + name + " is below its min (" + Num(upper) + " < " + Num(lower) + ")");
  }
  if (!(initial >= lower && initial <= upper)) {
    throw InvalidParameter("initial", joint,
                           "initial " + name + " must lie within [min, max], got " + Num(initial));
  }
}

void CostTerm::Validate(CostMetric metric) const {
  if (!(weight >= 0.0) || !Finite(weight)) {
    throw InvalidParameter("weight", -1, "weight must be >= 0, got " + Num(weight));
  }
  if (!(scale > 0.0) || !Finite(scale)) {
    throw InvalidParameter(
        "scale", -1,
        std::string("scale must be positive (") + UnitOf(metric) + "), got " + Num(scale));
  }
}

void Requirement::Validate() const {
  if (!(bound > 0.0) || !Finite(bound)) {
    throw InvalidParameter(ToString(metric), -1,
                           std::string("a requirement's bound must be positive (") +
                               UnitOf(metric) + "), got " + Num(bound));
  }
}

void TuneScenario::Validate() const {
  if (!(weight > 0.0) || !Finite(weight)) {
    throw InvalidParameter("weight", -1, "weight must be positive, got " + Num(weight));
  }
}

void PlantVariant::Validate() const {
  if (!(weight > 0.0) || !Finite(weight)) {
    throw InvalidParameter("weight", -1, "weight must be positive, got " + Num(weight));
  }
  plant.Validate();
}

void SearchOptions::Validate() const {
  if (max_evaluations < 10 || max_evaluations > 100000000) {
    throw InvalidParameter(
        "max_evaluations", -1,
        "max_evaluations must be >= 10 and <= 100000000, got " + std::to_string(max_evaluations));
  }
  if (!(max_time >= 0.0) || !Finite(max_time)) {
    throw InvalidParameter("max_time", -1,
                           "max_time must be >= 0 s (0 = no limit), got " + Num(max_time));
  }
  if (threads < 1 || threads > 256) {
    throw InvalidParameter("threads", -1,
                           "threads must be >= 1 and <= 256, got " + std::to_string(threads));
  }
  if (!(global_fraction >= 0.0 && global_fraction < 1.0)) {
    throw InvalidParameter("global_fraction", -1,
                           "global_fraction must lie in [0, 1), got " + Num(global_fraction));
  }
  if (!(xtol_rel > 0.0) || !Finite(xtol_rel)) {
    throw InvalidParameter("xtol_rel", -1, "xtol_rel must be positive, got " + Num(xtol_rel));
  }
}

void TuneSpec::Validate() const {
  plant.Validate();
  Under("simulation", [&] { simulation.Validate(); });
  Under("metrics", [&] { metrics.Validate(); });
  for (const DesignVariable& v : variables) Under("design." + v.name, [&] { v.Validate(); });
  if (scenarios.empty()) throw InvalidParameter("scenarios", -1, "a tune needs a scenario");
  for (const TuneScenario& ts : scenarios) {
    const std::string key = "scenarios." + ts.scenario.name;
    Under(key, [&] {
      ts.Validate();
      ts.scenario.Validate(plant);
      metrics.ValidateFor(ts.scenario);
    });
  }
  for (const Requirement& r : requirements) {
    if (r.scenario < 0 || r.scenario >= static_cast<int>(scenarios.size())) {
      throw InvalidParameter("scenarios", -1,
                             "a requirement names scenario " + std::to_string(r.scenario) +
                                 "; the spec has " + std::to_string(scenarios.size()));
    }
    Under("scenarios." + scenarios[r.scenario].scenario.name + ".requirements",
          [&] { r.Validate(); });
  }
  if (variants.empty()) throw InvalidParameter("variants", -1, "a tune needs the nominal plant");
  for (const PlantVariant& v : variants) Under("variants." + v.name, [&] { v.Validate(); });
  for (int i = 0; i < kCostMetrics; ++i) {
    const CostMetric metric = static_cast<CostMetric>(i);
    Under(std::string("cost.") + ToString(metric), [&] { terms[i].Validate(metric); });
  }
  for (int c : cost_coordinates) {
    if (c < 0 || c >= plant.n()) {
      throw InvalidParameter("cost.coordinates", -1,
                             "cost coordinate " + std::to_string(c) +
                                 " is not one of the plant's " + std::to_string(plant.n()));
    }
  }
  // Corollary 1 is strict (R_c > 1/D_a); the search's constraint R_c >= (1 + margin)/D_a is
  // not, so the margin must be positive for a feasible design to satisfy the corollary.
  if (!(corollary1_margin > 0.0) || !Finite(corollary1_margin)) {
    throw InvalidParameter("constraints.corollary1_margin", -1,
                           "corollary1_margin is " + Num(corollary1_margin) +
                               "; it must be > 0 (Corollary 1 is strict: R_c > 1/D_a)");
  }
  Under("search", [&] { search.Validate(); });
  if (family != ControllerType::kPid && !gravity_compensation) {
    // C2's gradient: grad H_d(xi*) = grad V(q*) - G u* vanishes only with u* added.
    for (const TuneScenario& ts : scenarios) {
      for (const Vec& qa : TargetsOf(ts.scenario)) {
        const Vec u_star = StaticInput(plant, plant.Equilibrium(qa));
        int worst = 0;
        u_star.cwiseAbs().maxCoeff(&worst);
        if (std::abs(u_star[worst]) > 1e-9) {
          throw InvalidParameter(
              "controller.gravity_compensation", -1,
              "scenario " + ts.scenario.name +
                  "'s target needs the static input u* = " + Num(u_star[worst]) + " " +
                  plant.ForceUnit() + " at " + plant.coordinates[plant.l() + worst] +
                  " to hold it; without it the loop does not rest at the target (C2 fails "
                  "for every gain): set gravity_compensation: true");
        }
      }
    }
  }
}

std::vector<Vec> TargetsOf(const Scenario& scenario) {
  std::vector<Vec> out;
  for (const auto& [time, qa] : scenario.set_points) out.push_back(qa);
  if (out.empty() || !(out.back() == scenario.target)) out.push_back(scenario.target);
  return out;
}

}  // namespace pbtune
