// Names and units of the cost metrics, and the design variables of each family.
#include "pbtune/tune/tune_spec.hpp"

namespace pbtune {

const char* ToString(CostMetric metric) {
  switch (metric) {
    case CostMetric::kSteadyStateError: return "steady_state_error";
    case CostMetric::kOvershoot: return "overshoot";
    case CostMetric::kSettlingTime: return "settling_time";
    case CostMetric::kIae: return "iae";
    case CostMetric::kSaturation: return "saturation";
    case CostMetric::kInputVariation: return "input_variation";
  }
  return "?";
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

}  // namespace pbtune
