#include <openssl/evp.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/robot_plant.hpp"
#include "pbtune/io/tune_output.hpp"

namespace pbtune {
namespace {

using detail::Exact;
using detail::Today;

std::string Short(double x, int precision = 4) { return detail::Num(x, precision); }

void EmitVec(YAML::Emitter& out, const std::string& key, const Vec& v, const std::string& unit) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < v.size(); ++i) out << Exact(v[i]);
  out << YAML::EndSeq;
  if (!unit.empty()) out << YAML::Comment(unit);
}

const char* MetricHeader(CostMetric m) {
  switch (m) {
    case CostMetric::kSteadyStateError: return "e_ss[rad]";
    case CostMetric::kOvershoot: return "overshoot[%]";
    case CostMetric::kSettlingTime: return "settling[s]";
    case CostMetric::kIae: return "IAE[rad s]";
    case CostMetric::kSaturation: return "at_limit[1]";
    case CostMetric::kInputVariation: return "du[N m/s]";
  }
  return "?";
}

}  // namespace

std::string CostTable(const Evaluation& e) {
  std::ostringstream s;
  s << std::left << std::setw(10) << "scenario" << std::setw(12) << "variant" << std::right
    << std::setw(7) << "weight";
  for (int k = 0; k < kCostMetrics; ++k)
    s << std::setw(14) << MetricHeader(static_cast<CostMetric>(k));
  s << std::setw(10) << "cost"
    << "\n";
  for (const ScenarioCost& p : e.parts) {
    s << std::left << std::setw(10) << p.scenario << std::setw(12) << p.variant << std::right
      << std::setw(7) << Short(p.weight, 3);
    for (int k = 0; k < kCostMetrics; ++k) s << std::setw(14) << Short(p.values[k], 4);
    s << std::setw(10) << Short(p.total, 4) << "\n";
  }
  s << "total cost " << Short(e.cost, 6) << "\n";
  return s.str();
}

nlohmann::json CostJson(const Evaluation& e, const TuneSpec& spec) {
  nlohmann::json parts = nlohmann::json::array();
  for (const ScenarioCost& p : e.parts) {
    nlohmann::json metrics = nlohmann::json::object();
    for (int k = 0; k < kCostMetrics; ++k) {
      const CostMetric m = static_cast<CostMetric>(k);
      metrics[ToString(m)] = {{"value", p.values[k]}, {"unit", UnitOf(m)}, {"term", p.terms[k]}};
    }
    parts.push_back({{"scenario", p.scenario},
                     {"variant", p.variant},
                     {"weight", p.weight},
                     {"cost", p.total},
                     {"metrics", metrics}});
  }
  nlohmann::json req = nlohmann::json::array();
  for (std::size_t r = 0; r < spec.requirements.size(); ++r) {
    const Requirement& q = spec.requirements[r];
    req.push_back({{"scenario", spec.scenarios[q.scenario].scenario.name},
                   {"metric", ToString(q.metric)},
                   {"bound", q.bound},
                   {"unit", UnitOf(q.metric)},
                   {"value_over_bound_minus_1", e.requirement_values[r]},
                   {"holds", e.requirement_values[r] <= 0.0}});
  }
  return {{"cost", e.cost}, {"parts", parts}, {"requirements", req}};
}

namespace {

// The sections of a tuned gain file, in file order (TunedGainFile).

// plant (the path relative to the output file), target and sample_rate.
void EmitPlantAndTarget(YAML::Emitter& out, const TuneSpecFile& file,
                        const std::string& output_path) {
  const TuneSpec& spec = file.spec;
  const Plant& plant = spec.plant;
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  // The plant as the spec uses it, the path relative to this file.
  const std::string plant_rel = detail::PathFromFile(file.plant_path, output_path);
  out << YAML::Key << "plant" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "file"
      << YAML::Value << plant_rel;
  bool finite_limits = true;
  for (int i = 0; i < plant.m(); ++i)
    finite_limits = finite_limits && std::isfinite(plant.actuator.limit[i]);
  if (finite_limits) {
    out << YAML::Key << "actuator_limit" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < plant.m(); ++i) out << Exact(plant.actuator.limit[i]);
    out << YAML::EndSeq;
  }
  out << YAML::EndMap << YAML::Comment("actuator limits in " + fu);
  EmitVec(out, "target", spec.scenarios.front().scenario.target, pu + ", q_a* for verify");
  if (spec.simulation.mode == SimMode::kSampled) {
    out << YAML::Key << "sample_rate" << YAML::Value << Exact(spec.simulation.sample_rate)
        << YAML::Comment("Hz, the controller rate the gains were tuned at");
  }
}

void EmitController(YAML::Emitter& out, const TuneSpec& spec, const TuneResult& r) {
  const Controller& c = r.controller;
  const Plant& plant = spec.plant;
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  out << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "type" << YAML::Value << ToString(c.type);
  if (c.gravity_compensation) {
    out << YAML::Key << "gravity_compensation" << YAML::Value << true
        << YAML::Comment("u = u* + law, u* = grad_{q_a} V(q*) in " + fu);
  }
  if (c.type == ControllerType::kPid) {
    EmitVec(out, "G_P", c.G_P, fu + "/" + pu);
    EmitVec(out, "G_D", c.G_D, fu + " s/" + pu);
    EmitVec(out, "G_I", c.G_I, fu + "/(" + pu + " s)");
    EmitVec(out, "derivative_cutoff", c.derivative_cutoff, "rad/s");
    out << YAML::Key << "anti_windup" << YAML::Value << ToString(c.anti_windup);
  } else {
    const LagShape s = ShapeFromGains(c.lag);
    // The design values themselves (K, T, alpha as searched), not the round trip through (29).
    auto design = [&](const std::string& name) {
      Vec v(plant.m());
      for (std::size_t i = 0; i < r.values.size(); ++i) {
        if (spec.variables[i].name == name) v[spec.variables[i].joint] = r.values[i];
      }
      return v;
    };
    EmitVec(out, "K", design("K"), fu + "/" + pu);
    EmitVec(out, "T", design("T"), "s");
    EmitVec(out, "alpha", design("alpha"), "1, > 1");
    if (c.type == ControllerType::kSaturatedLag) {
      EmitVec(out, "alpha_1", c.alpha_1, "1");
      EmitVec(out, "alpha_2", c.alpha_2, "1");
      EmitVec(out, "beta_1", c.beta_1, "1/" + pu);
      EmitVec(out, "beta_2", c.beta_2, "1/" + pu);
    }
    (void)s;
  }
  out << YAML::EndMap;
}

// The gains the lag laws derive from the design values (eq. (29); saturated: (32), (34)).
void EmitDerived(YAML::Emitter& out, const Plant& plant, const Controller& c) {
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  if (c.type != ControllerType::kPid) {
    out << YAML::Key << "derived" << YAML::Value << YAML::BeginMap;
    EmitVec(out, "K_P", c.lag.K_P, fu + "/" + pu + ", (29)");
    EmitVec(out, "K_I", c.lag.K_I, fu + "/" + pu);
    EmitVec(out, "R_c", c.lag.R_c, pu + "/(" + fu + " s)");
    if (c.type == ControllerType::kSaturatedLag) {
      const LagShape lin = ShapeFromGainsUnchecked(c.Linearised());
      out << YAML::Key << "linearised" << YAML::Value << YAML::BeginMap;
      EmitVec(out, "K", lin.K, fu + "/" + pu + ", (34): K_P alpha_1 beta_1");
      EmitVec(out, "T", lin.T, "s");
      EmitVec(out, "alpha", lin.alpha, "1");
      out << YAML::EndMap;
      EmitVec(out, "input_bound", c.SaturationBound(), fu + ", (32): K_P alpha_1 + K_I alpha_2");
    }
    out << YAML::EndMap;
  }
}

void EmitMargins(YAML::Emitter& out, const TuneSpec& spec, const TuneResult& r) {
  out << YAML::Key << "margins" << YAML::Value
      << YAML::Comment(
             "every constraint of the search: value, relation, bound, margin (positive holds), "
             "unit; "
             "corollary1 includes the spec's margin " +
             Short(spec.corollary1_margin));
  out << YAML::BeginMap;
  for (const Constraint& k : r.constraints) {
    const double margin = k.relation[0] == '<' ? k.bound - k.quantity : k.quantity - k.bound;
    out << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "value" << YAML::Value << Exact(k.quantity) << YAML::Key << "relation" << YAML::Value
        << YAML::DoubleQuoted << k.relation << YAML::Key << "bound" << YAML::Value << Exact(k.bound)
        << YAML::Key << "margin" << YAML::Value << Exact(margin) << YAML::EndMap
        << YAML::Comment(k.unit);
  }
  out << YAML::EndMap;
}

void EmitCost(YAML::Emitter& out, const TuneResult& r) {
  out << YAML::Key << "cost" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "total" << YAML::Value << Exact(r.evaluation.cost) << YAML::Comment("1");
  out << YAML::Key << "parts" << YAML::Value << YAML::BeginSeq;
  for (const ScenarioCost& p : r.evaluation.parts) {
    out << YAML::BeginMap;
    out << YAML::Key << "scenario" << YAML::Value << p.scenario;
    out << YAML::Key << "variant" << YAML::Value << p.variant;
    out << YAML::Key << "weight" << YAML::Value << Exact(p.weight);
    out << YAML::Key << "cost" << YAML::Value << Exact(p.total);
    for (int k = 0; k < kCostMetrics; ++k) {
      const CostMetric m = static_cast<CostMetric>(k);
      out << YAML::Key << ToString(m) << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
          << "value" << YAML::Value << Exact(p.values[k]) << YAML::Key << "term" << YAML::Value
          << Exact(p.terms[k]) << YAML::EndMap << YAML::Comment(UnitOf(m));
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

void EmitProvenance(YAML::Emitter& out, const TuneSpecFile& file, const TuneResult& r) {
  out << YAML::Key << "provenance" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "pbtune_version" << YAML::Value << PBTUNE_VERSION;
  out << YAML::Key << "spec" << YAML::Value << file.path;
  out << YAML::Key << "spec_sha256" << YAML::Value << Sha256OfFile(file.path);
  out << YAML::Key << "plant_file" << YAML::Value << file.plant_path;
  // An overlay's hash covers its URDF too (PlantSha256).
  out << YAML::Key << "plant_sha256" << YAML::Value << PlantSha256(file.plant_path);
  out << YAML::Key << "seed" << YAML::Value << std::to_string(file.spec.search.seed);
  out << YAML::Key << "algorithm" << YAML::Value << r.algorithm;
  out << YAML::Key << "evaluations" << YAML::Value << std::to_string(r.evaluations);
  out << YAML::Key << "global_evaluations" << YAML::Value << std::to_string(r.global_evaluations);
  out << YAML::Key << "date" << YAML::Value << Today() << YAML::Comment("UTC");
  out << YAML::EndMap;
}

}  // namespace

std::string TunedGainFile(const TuneSpecFile& file, const TuneResult& r,
                          const std::string& output_path) {
  const TuneSpec& spec = file.spec;
  const Controller& c = r.controller;
  YAML::Emitter out;
  out << YAML::Comment("pbtune gain file: " + std::string(ToString(c.type)) + " tuned by pbtune " +
                       PBTUNE_VERSION + " from " + file.path + "\n" +
                       "Units: SI. Each number's unit is in the comment beside it; cost terms are "
                       "dimensionless (value / scale).");
  out << YAML::BeginMap;
  out << YAML::Key << "description" << YAML::Value << "tuned by pbtune tune " + file.path;
  EmitPlantAndTarget(out, file, output_path);
  EmitController(out, spec, r);
  EmitDerived(out, spec.plant, c);
  EmitMargins(out, spec, r);
  EmitCost(out, r);
  EmitProvenance(out, file, r);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace pbtune
