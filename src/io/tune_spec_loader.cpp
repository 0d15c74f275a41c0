// The tune spec loader (LoadTuneSpec).
#include "pbtune/io/tune_spec_loader.hpp"

#include <cmath>

#include "config_internal.hpp"
#include "pbtune/error.hpp"

namespace pbtune {

namespace {

using detail::CoordinateIndex;
using detail::ParseMetricOptions;
using detail::ParseOptions;
using detail::ParsePlantEntry;
using detail::ParseScenario;

const char* VariableUnit(const std::string& name) {
  if (name == "K" || name == "G_P") return "N m/rad";
  if (name == "T") return "s";
  if (name == "beta_1" || name == "beta_2") return "1/rad";
  if (name == "G_D") return "N m s/rad";
  if (name == "G_I") return "N m/(rad s)";
  if (name == "derivative_cutoff") return "rad/s";
  return "1";
}

void ParseDesign(const YamlNode& node, TuneSpec& spec) {
  const std::vector<std::string> names = DesignVariableNames(spec.family);
  node.CheckKeys(names);
  const int m = spec.plant.m();
  for (const std::string& name : names) {
    const YamlNode v =
        node.Child(name, std::string("{min, max} or {fixed} per joint, ") + VariableUnit(name));
    v.CheckKeys({"min", "max", "initial", "fixed"});
    Vec lo, hi, init;
    if (auto f = v.Find("fixed")) {
      if (v.Has("min") || v.Has("max") || v.Has("initial"))
        v.Fail("give fixed, or min and max, not both");
      lo = hi = init = f->Vector(m, VariableUnit(name));
    } else {
      lo = v.Child("min", VariableUnit(name)).Vector(m, VariableUnit(name));
      hi = v.Child("max", VariableUnit(name)).Vector(m, VariableUnit(name));
      init = Vec(m);
      for (int i = 0; i < m; ++i) {
        // Geometric middle, on the scale the search uses (NaN for bounds Validate refuses).
        init[i] = name == "alpha" ? 1.0 + std::sqrt((lo[i] - 1.0) * (hi[i] - 1.0))
                                  : std::sqrt(lo[i] * hi[i]);
      }
      if (auto in = v.Find("initial")) init = in->Vector(m, VariableUnit(name));
    }
    for (int i = 0; i < m; ++i) {
      const DesignVariable dv{name, i, lo[i], hi[i], init[i], v.Has("fixed")};
      WithLocation(v, [&] { dv.Validate(); });
      spec.variables.push_back(dv);
    }
  }
}

PlantVariant ParseVariant(const std::string& name, const YamlNode& node, const Plant& nominal) {
  node.CheckKeys({"weight", "friction_scale", "offsets", "sigma"});
  PlantVariant v;
  v.name = name;
  v.weight = node.NumberOr("weight", 1.0);
  v.plant = nominal;
  WithLocation(node, [&] { v.Validate(); });  // the weight: the nominal plant is valid
  v.plant.name = nominal.name + " [" + name + "]";
  const double scale = node.NumberOr("friction_scale", 1.0);
  if (!(scale >= 0.0)) node.Child("friction_scale").Fail("friction_scale must be >= 0");
  for (auto& f : v.plant.params.friction) {
    f.coulomb *= scale, f.breakaway *= scale, f.offset *= scale;
    f.negative.coulomb *= scale, f.negative.breakaway *= scale;
  }
  // sigma: k moves every parameter with a standard deviation (from identify) by k sigma.
  if (auto sigma = node.Find("sigma")) {
    const double k = sigma->Number();
    if (nominal.uncertainty.empty()) {
      sigma->Fail(
          "sigma needs a plant file with standard deviations (standard_deviation, written by "
          "pbtune identify); " +
          nominal.name + " has none");
    }
    for (const ParameterUncertainty& u : nominal.uncertainty) {
      ParameterOf(v.plant.params, u.id) += k * u.std_dev;
    }
    // A breakaway level without a sigma keeps its ratio to a moved Coulomb level (as identify's).
    for (const ParameterUncertainty& u : nominal.uncertainty) {
      if (u.id.kind != ParamKind::kCoulomb) continue;
      bool own = false;
      for (const ParameterUncertainty& w : nominal.uncertainty) {
        own |= w.id == ParameterId{u.id.coordinate, ParamKind::kBreakaway};
      }
      DryFriction<double>& f = v.plant.params.friction[u.id.coordinate];
      if (!own) f.breakaway = nominal.params.friction[u.id.coordinate].BreakawayAt(f.coulomb);
    }
    try {
      v.plant.Validate();
    } catch (const InvalidParameter& e) {
      sigma->Fail(std::string("the plant moved by ") + std::to_string(k) +
                  " sigma is invalid: " + e.what());
    }
  }
  if (auto off = node.Find("offsets")) {
    PlantParams<double>& p = v.plant.params;
    if (nominal.params.family == PlantFamily::kQuanser2Dsfj) {
      off->CheckKeys({"a1", "a2", "b", "motor_inertia", "spring_stiffness", "damping"});
      p.a1 += off->NumberOr("a1", 0.0);
      p.a2 += off->NumberOr("a2", 0.0);
      p.b += off->NumberOr("b", 0.0);
      for (const char* key : {"motor_inertia", "spring_stiffness"}) {
        if (auto d = off->Find(key)) {
          const Vec dv = d->Vector(2);
          auto& target = std::string(key) == "motor_inertia" ? p.motor_inertia : p.spring;
          for (int i = 0; i < 2; ++i) target[i] += dv[i];
        }
      }
    } else if (nominal.params.family == PlantFamily::kChain) {
      off->CheckKeys({"damping"});  // a URDF plant's masses are moved in its URDF
    } else {
      off->CheckKeys({"inertia", "load_force", "damping"});
      p.inertia += off->NumberOr("inertia", 0.0);
      p.load_force += off->NumberOr("load_force", 0.0);
    }
    if (auto d = off->Find("damping")) {
      const Vec dv = d->Vector(nominal.n(), "N m s/rad, added to the diagonal");
      for (int i = 0; i < nominal.n(); ++i) p.damping(i, i) += dv[i];
    }
    WithLocation(*off, [&] { v.plant.Validate(); });
  }
  return v;
}

void ParseCost(const YamlNode& node, TuneSpec& spec) {
  std::vector<std::string> keys = {"coordinates"};
  for (const EnumName<CostMetric>& metric : kCostMetricNames) keys.push_back(metric.name);
  node.CheckKeys(keys);
  if (auto coords = node.Find("coordinates")) {
    spec.cost_coordinates.clear();
    if (!coords->IsSequence() || coords->size() == 0)
      coords->Fail("expected a list of coordinate names");
    for (std::size_t k = 0; k < coords->size(); ++k) {
      const YamlNode name = coords->Element(k);
      spec.cost_coordinates.push_back(CoordinateIndex(name, name.String(), spec.plant));
    }
  }
  for (int i = 0; i < kCostMetrics; ++i) {
    auto t = node.Find(ToString(static_cast<CostMetric>(i)));
    if (!t) continue;
    t->CheckKeys({"weight", "scale"});
    CostTerm& term = spec.terms[i];
    term.weight = t->NumberOr("weight", term.weight);
    term.scale = t->NumberOr("scale", term.scale);
    WithLocation(*t, [&] { term.Validate(static_cast<CostMetric>(i)); });
  }
}

void ParseSearch(const YamlNode& node, SearchOptions& s) {
  node.CheckKeys({"max_evaluations", "max_time", "seed", "threads", "global_fraction", "xtol_rel"});
  if (auto e = node.Find("max_evaluations")) s.max_evaluations = e->Int();
  s.max_time = node.NumberOr("max_time", s.max_time);
  if (auto e = node.Find("seed")) {
    const long seed = e->Integer();
    if (seed < 0 || seed > 4294967295L) e->Fail("seed must be a whole number in [0, 2^32)");
    s.seed = static_cast<unsigned>(seed);
  }
  if (auto e = node.Find("threads")) s.threads = e->Int();
  s.global_fraction = node.NumberOr("global_fraction", s.global_fraction);
  s.xtol_rel = node.NumberOr("xtol_rel", s.xtol_rel);
  WithLocation(node, [&] { s.Validate(); });
}

// The controller section: the family and, for pid, its anti-windup.
void ParseFamily(const YamlNode& ctrl, TuneSpec& spec) {
  ctrl.CheckKeys({"type", "anti_windup", "gravity_compensation"});
  const std::string type = ctrl.Child("type", "lag, saturated_lag or pid").String();
  if (!ParseControllerType(type, spec.family)) {
    ctrl.Child("type").Fail("unknown controller type '" + type + "' (expected " +
                            NamesIn(kControllerTypeNames) + ")");
  }
  if (auto g = ctrl.Find("gravity_compensation")) spec.gravity_compensation = g->Bool();
  if (auto aw = ctrl.Find("anti_windup")) {
    if (spec.family != ControllerType::kPid) aw->Fail("anti_windup applies to the pid family only");
    const std::string s = aw->String();
    if (!ParseAntiWindup(s, spec.anti_windup)) {
      aw->Fail("expected " + NamesIn(kAntiWindupNames) + ", got '" + s + "'");
    }
  }
}

// Cost defaults (docs/tune.md): the paper's aims, steady-state error and no overshoot, first;
// every coordinate's metrics count.
void SetCostDefaults(TuneSpec& spec) {
  spec.terms[static_cast<int>(CostMetric::kSteadyStateError)] = {1.0, 0.01};
  spec.terms[static_cast<int>(CostMetric::kOvershoot)] = {1.0, 5.0};
  spec.terms[static_cast<int>(CostMetric::kSettlingTime)] = {0.1, 5.0};
  spec.terms[static_cast<int>(CostMetric::kIae)] = {1.0, 1.0};
  spec.terms[static_cast<int>(CostMetric::kSaturation)] = {0.0, 1.0};
  spec.terms[static_cast<int>(CostMetric::kInputVariation)] = {0.0, 1.0};
  for (int i = 0; i < spec.plant.n(); ++i) spec.cost_coordinates.push_back(i);
}

// The named scenarios, each with its weight and requirements.
void ParseScenarios(const YamlNode& scenarios, TuneSpec& spec) {
  if (!scenarios.IsMap() || scenarios.size() == 0) scenarios.Fail("expected named scenarios");
  for (const auto& [name, node] : scenarios.Items()) {
    TuneScenario ts;
    ts.scenario = ParseScenario(name, node, spec.plant, {"weight", "requirements"});
    ts.weight = node.NumberOr("weight", 1.0);
    WithLocation(node, [&] { ts.Validate(); });
    detail::CheckMetricWindow(node, spec.metrics, ts.scenario);
    const int index = static_cast<int>(spec.scenarios.size());
    if (auto req = node.Find("requirements")) {
      for (const auto& [metric, bound] : req->Items()) {
        Requirement r;
        r.scenario = index;
        if (!ParseCostMetric(metric, r.metric)) {
          req->Locate(metric, -1)
              .Fail("unknown metric '" + metric + "' (metrics: " + NamesIn(kCostMetricNames) + ")");
        }
        r.bound = bound.Number();
        WithLocation(*req, [&] { r.Validate(); });
        spec.requirements.push_back(r);
      }
    }
    spec.scenarios.push_back(ts);
  }
}

// The constraints section: the Corollary 1 margin (checked by TuneSpec::Validate).
void ParseConstraints(const YamlNode& c, TuneSpec& spec) {
  c.CheckKeys({"corollary1_margin"});
  spec.corollary1_margin = c.NumberOr("corollary1_margin", spec.corollary1_margin);
}

}  // namespace

TuneSpecFile LoadTuneSpecFile(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  root.CheckKeys({"description", "plant", "controller", "design", "simulation", "metrics",
                  "scenarios", "variants", "cost", "constraints", "search"});
  TuneSpecFile file;
  file.path = path;
  TuneSpec& spec = file.spec;
  spec.plant = ParsePlantEntry(root.Child("plant", "a plant file path"), file.plant_path);
  ParseFamily(root.Child("controller",
                         "the family: {type: lag | saturated_lag | pid, gravity_compensation}"),
              spec);
  ParseDesign(root.Child("design", "bounds of every design variable"), spec);
  if (auto sim = root.Find("simulation")) spec.simulation = ParseOptions(*sim);
  if (auto met = root.Find("metrics")) spec.metrics = ParseMetricOptions(*met);

  SetCostDefaults(spec);
  if (auto cost = root.Find("cost")) ParseCost(*cost, spec);

  ParseScenarios(root.Child("scenarios", "a mapping of named scenarios"), spec);
  if (auto variants = root.Find("variants")) {
    if (!variants->IsMap() || variants->size() == 0)
      variants->Fail("expected named plant variants");
    for (const auto& [name, node] : variants->Items())
      spec.variants.push_back(ParseVariant(name, node, spec.plant));
  } else {
    spec.variants.push_back({"nominal", 1.0, spec.plant});
  }
  if (auto c = root.Find("constraints")) ParseConstraints(*c, spec);
  if (auto s = root.Find("search")) ParseSearch(*s, spec.search);
  // Each part was checked where it was read; the whole spec's rules (the margin, indices) here.
  WithLocation(root, [&] { spec.Validate(); });
  return file;
}

TuneSpec LoadTuneSpec(const std::string& path) { return LoadTuneSpecFile(path).spec; }

}  // namespace pbtune
