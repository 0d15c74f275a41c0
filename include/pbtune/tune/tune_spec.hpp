// What a user wants from a tune: plant, controller family, design variables with bounds,
// weighted scenarios and plant variants, the cost, requirements and the search's options.
// Schema in docs/formats.md ("Tune spec"); LoadTuneSpec (io/tune_spec_loader.hpp) loads it with
// the same checks as every pbtune file.
#pragma once

#include <string>
#include <vector>

#include "pbtune/control/controller.hpp"
#include "pbtune/enum_names.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {

// One design variable of one joint, in its physical unit. The search runs on
// y = log(value) (alpha: y = log(alpha - 1), so that alpha > 1 always holds).
struct DesignVariable {
  std::string
      name;  // K, T, alpha, alpha_1, alpha_2, beta_1, beta_2, G_P, G_D, G_I, derivative_cutoff
  int joint{0};
  double lower{0.0}, upper{0.0};  // bounds (equal when fixed)
  double initial{0.0};            // start of the search (the bounds' geometric middle by default)
  bool fixed{false};
  // Throws InvalidParameter (key fixed, or min, max and initial, as in the spec's design
  // section; index the joint) unless lower > 0 (alpha: > 1), upper >= lower and initial lies
  // in [lower, upper], all finite.
  void Validate() const;
};

// The metrics a cost is built from, each reduced over the cost's coordinates (or inputs):
//   steady_state_error  max e_ss (rad)          overshoot      max overshoot (%)
//   settling_time       max settling, the rest of the run when never settled (s)
//   iae                 sum of IAE (rad s)       saturation     max fraction of time at a limit (1)
//   input_variation     sum of final-window input variation (N m/s)
enum class CostMetric {
  kSteadyStateError,
  kOvershoot,
  kSettlingTime,
  kIae,
  kSaturation,
  kInputVariation
};
constexpr int kCostMetrics = 6;
// The metrics' names in tune specs, gain files, reports and messages (enum_names.hpp), in the
// enum's order.
inline constexpr EnumName<CostMetric> kCostMetricNames[kCostMetrics] = {
    {CostMetric::kSteadyStateError, "steady_state_error"},
    {CostMetric::kOvershoot, "overshoot"},
    {CostMetric::kSettlingTime, "settling_time"},
    {CostMetric::kIae, "iae"},
    {CostMetric::kSaturation, "saturation"},
    {CostMetric::kInputVariation, "input_variation"}};
const char* ToString(CostMetric metric);
bool ParseCostMetric(const std::string& name, CostMetric& metric);  // false for an unknown name
const char* UnitOf(CostMetric metric);

struct CostTerm {
  double weight{0.0};  // 1
  double scale{1.0};   // in the metric's unit: the term is weight * value / scale
  // Throws InvalidParameter (keys weight, scale) unless weight >= 0 and scale > 0, both finite.
  void Validate(CostMetric metric) const;
};

// metric <= bound in one scenario (every plant variant): an inequality constraint of the search.
struct Requirement {
  int scenario{0};
  CostMetric metric{CostMetric::kOvershoot};
  double bound{0.0};  // in the metric's unit
  // Throws InvalidParameter (key: the metric's name, as in a scenario's requirements) unless the
  // bound is positive and finite.
  void Validate() const;
};

struct TuneScenario {
  Scenario scenario;
  double weight{1.0};  // 1
  // Throws InvalidParameter (key weight) unless the weight is positive and finite.
  void Validate() const;
};

// A plant for robustness: the nominal one with friction levels scaled and parameters offset.
struct PlantVariant {
  std::string name{"nominal"};
  double weight{1.0};  // 1
  Plant plant;
  // Throws InvalidParameter: key weight unless it is positive and finite, else the plant's.
  void Validate() const;
};

struct SearchOptions {
  int max_evaluations{3000};    // designs evaluated, both stages together (10 ... 1e8)
  double max_time{0.0};         // s, 0 = no limit (a time limit makes a run machine-dependent)
  unsigned seed{1};             // NLopt's random seed (ISRES) and the start points
  int threads{2};               // scenario evaluations in parallel (1 ... 256)
  double global_fraction{0.5};  // share of the evaluations for the global stage (ISRES), [0, 1)
  double xtol_rel{1e-4};        // COBYLA's stopping tolerance on y, > 0
  // Throws InvalidParameter (keys max_evaluations, max_time, threads, global_fraction,
  // xtol_rel, as in the spec's search section).
  void Validate() const;
};

// The tune's input as plain data: no file paths (the loader's TuneSpecFile keeps where it came
// from, io/tune_spec_loader.hpp).
struct TuneSpec {
  Plant plant;
  ControllerType family{ControllerType::kSaturatedLag};
  // PID settings that are not design variables.
  AntiWindup anti_windup{AntiWindup::kNone};
  // The law adds the static compensation u* of each target (control/compensation.hpp;
  // Controller::gravity_compensation of every design). The lag laws need it wherever a target's
  // u* = grad_{q_a} V(q*) is not zero (gravity, a load): without it xi* is not an equilibrium
  // of the loop and C2 fails for every gain.
  bool gravity_compensation{false};
  std::vector<DesignVariable> variables;  // every variable of the family, joint by joint
  SimOptions simulation;
  MetricOptions metrics;
  std::vector<TuneScenario> scenarios;
  std::vector<PlantVariant> variants;  // the nominal plant first
  std::vector<int> cost_coordinates;   // indices into the plant's coordinates
  CostTerm terms[kCostMetrics];
  std::vector<Requirement> requirements;
  double corollary1_margin{0.1};  // R_c >= (1 + margin) / D_a, > 0
  SearchOptions search;

  // Throws InvalidParameter with the key path of the spec file (design.K.min, cost.iae.scale,
  // scenarios.<name>.weight, constraints.corollary1_margin, search.threads, ...): every part's
  // rule above, the plant's, the simulation's and metrics', indices in range, and a nominal plant
  // and at least one scenario; for the lag laws, controller.gravity_compensation when a
  // scenario's target (or set point) needs u* != 0 (|u*_i| > 1e-9 N m) and it is off.
  void Validate() const;
};

// The targets q_a* a scenario holds: its set points in order, then its target (once).
std::vector<Vec> TargetsOf(const Scenario& scenario);

// The design variables a family has, in file order.
std::vector<std::string> DesignVariableNames(ControllerType family);

}  // namespace pbtune
