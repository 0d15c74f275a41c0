#include "pbtune/io/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "config_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/robot_plant.hpp"
#include "pbtune/model/equilibrium.hpp"
#include "pbtune/verify/verify.hpp"
#include "yaml_reader.hpp"

namespace pbtune {
namespace detail {

namespace fs = std::filesystem;

std::string ResolvePath(const std::string& relative_to_file, const std::string& path) {
  if (fs::path(path).is_absolute()) return path;
  return (fs::path(relative_to_file).parent_path() / path).lexically_normal().string();
}

int CoordinateIndex(const YamlNode& node, const std::string& name, const Plant& plant) {
  for (int i = 0; i < plant.n(); ++i) {
    if (plant.coordinates[i] == name) return i;
  }
  std::string list;
  for (const auto& c : plant.coordinates) list += (list.empty() ? "" : ", ") + c;
  node.Fail("unknown coordinate '" + name + "' (coordinates: " + list + ")");
}

DryFriction<double> ParseDryFriction(const YamlNode& entry) {
  entry.CheckKeys(
      {"coulomb", "breakaway", "stribeck_velocity", "stribeck_exponent", "viscous", "offset"});
  DryFriction<double> f;
  // A level is one number (both directions) or {positive: ..., negative: ...}.
  auto level = [&](const char* key, double fallback_pos, double fallback_neg, double& pos,
                   double& neg) {
    pos = fallback_pos, neg = fallback_neg;
    const auto node = entry.Find(key);
    if (!node) return;
    if (node->IsMap()) {
      node->CheckKeys({"positive", "negative"});
      pos = node->Child("positive", "the level of motion in +q").Number();
      neg = node->Child("negative", "the level of motion in -q, as a magnitude (>= 0)").Number();
      f.asymmetric = true;
    } else {
      pos = neg = node->Number();
    }
  };
  FrictionSide<double>& n = f.negative;
  level("coulomb", 0.0, 0.0, f.coulomb, n.coulomb);
  level("breakaway", f.coulomb, n.coulomb, f.breakaway, n.breakaway);
  level("stribeck_velocity", 0.0, 0.0, f.stribeck_velocity, n.stribeck_velocity);
  level("stribeck_exponent", 2.0, 2.0, f.stribeck_exponent, n.stribeck_exponent);
  level("viscous", 0.0, 0.0, f.viscous, n.viscous);
  f.offset = entry.NumberOr("offset", 0.0);
  return f;
}

void ParseFriction(const YamlNode& node, Plant& plant) {
  for (const auto& [name, entry] : node.Items()) {
    const int index = CoordinateIndex(node.Locate(name, -1), name, plant);
    plant.params.friction[index] = ParseDryFriction(entry);
  }
}

ParameterId ParseParameterId(const YamlNode& node, int coordinate, const std::string& kind,
                             const Plant& plant) {
  ParameterId id{coordinate, ParamKind::kCoulomb};
  const bool prismatic = plant.params.family == PlantFamily::kSingleAxis &&
                         plant.params.joint == JointKind::kPrismatic;
  // One name per quantity (Plant::ParameterKey): mass on a prismatic axis, inertia elsewhere.
  if (kind == "mass") {
    if (!prismatic)
      node.Fail("mass is the parameter of a prismatic axis; here it is 'inertia' (kg m^2)");
    return {coordinate, ParamKind::kInertia};
  }
  if (kind == "inertia" && prismatic) {
    node.Fail(
        "on a prismatic axis this parameter is 'mass' (kg), as in the plant file's "
        "parameters.mass");
  }
  if (!ParseParamKind(kind, id.kind)) {
    node.Fail("unknown parameter '" + kind + "' (expected " + NamesIn(kParamKindNames) + ")");
  }
  if (!ParameterExists(plant.params.family, id)) {
    node.Fail(kind + " is not a parameter of " + plant.coordinates[coordinate] +
              " in this plant family");
  }
  if (plant.params.family == PlantFamily::kChain && !ChainHasParameter(plant.params, id)) {
    node.Fail(kind + " is not a parameter of " + plant.coordinates[coordinate] +
              " (a chain has inertia on an actuated coordinate, spring_stiffness and "
              "spring_damping on a flexible joint's motor, the payload on the last joint, "
              "link_mass, link_com_x/y/z and link_ixx .. link_izz on a joint's link)");
  }
  return id;
}

// standard_deviation: {coordinate: {parameter: value}} (written by `pbtune identify`).
void ParseUncertainty(const YamlNode& node, Plant& plant) {
  for (const auto& [name, entry] : node.Items()) {
    const int c = CoordinateIndex(node.Locate(name, -1), name, plant);
    for (const auto& [kind, value] : entry.Items()) {
      // Plant files identified before the one-name rule wrote a prismatic axis' mass as inertia.
      const bool prismatic = plant.params.family == PlantFamily::kSingleAxis &&
                             plant.params.joint == JointKind::kPrismatic;
      ParameterId id = ParseParameterId(entry.Locate(kind, -1), c,
                                        prismatic && kind == "inertia" ? "mass" : kind, plant);
      if (value.IsMap()) {
        // {positive, negative}: the levels of each direction (an asymmetric friction's).
        value.CheckKeys({"positive", "negative"});
        for (const int dir : {1, -1}) {
          id.direction = dir;
          if (!ParameterExists(plant.params.family, id))
            value.Fail(kind + " has no value per direction");
          const char* key = dir > 0 ? "positive" : "negative";
          if (value.Has(key)) plant.uncertainty.push_back({id, value.Child(key).Number()});
        }
        continue;
      }
      plant.uncertainty.push_back({id, value.Number()});  // checked by Plant::Validate
    }
  }
}

// family, joint and parameters: the family's defaults with the file's parameters.
Plant ParseFamilyAndParameters(const YamlNode& root) {
  // A plant file's families: the chain comes from a URDF overlay only.
  const std::string families = "quanser_2dsfj or single_axis";
  const YamlNode family = root.Child("family", families);
  const std::string fam = family.String();
  PlantFamily kind = PlantFamily::kQuanser2Dsfj;
  if (!ParsePlantFamily(fam, kind)) {
    family.Fail("unknown plant family '" + fam + "' (expected " + families + ")");
  }
  if (kind == PlantFamily::kChain) {
    family.Fail(
        "a chain plant is a URDF and its overlay: give the overlay's path (a file with "
        "`urdf:`, docs/robots.md) in place of this plant file");
  }
  const YamlNode params = root.Child("parameters");
  if (kind == PlantFamily::kQuanser2Dsfj) {
    Plant plant = MakeQuanser2Dsfj();
    if (root.Has("joint")) root.Child("joint").Fail("joint applies to the single_axis family only");
    params.CheckKeys({"a1", "a2", "b", "motor_inertia", "spring_stiffness"});
    PlantParams<double>& p = plant.params;
    p.a1 = params.Child("a1", "kg m^2").Number();
    p.a2 = params.Child("a2", "kg m^2").Number();
    p.b = params.Child("b", "kg m^2").Number();
    const Vec I = params.Child("motor_inertia", "kg m^2").Vector(2, "kg m^2");
    const Vec Ks = params.Child("spring_stiffness", "N m/rad").Vector(2, "N m/rad");
    for (int i = 0; i < 2; ++i) p.motor_inertia[i] = I[i], p.spring[i] = Ks[i];
    return plant;
  }
  const std::string joint = root.Child("joint", NamesIn(kJointKindNames)).String();
  JointKind joint_kind = JointKind::kRevolute;
  if (!ParseJointKind(joint, joint_kind)) {
    root.Child("joint").Fail("expected " + NamesIn(kJointKindNames) + ", got '" + joint + "'");
  }
  Plant plant = MakeSingleAxis(joint_kind, 1.0, 0.0);
  if (joint_kind == JointKind::kRevolute) {
    params.CheckKeys({"inertia", "load_force"});
    plant.params.inertia = params.Child("inertia", "kg m^2").Number();
  } else {
    params.CheckKeys({"mass", "load_force"});
    plant.params.inertia = params.Child("mass", "kg").Number();
  }
  plant.params.load_force = params.NumberOr("load_force", 0.0);
  return plant;
}

// coordinates: n distinct, non-empty names.
void ParseCoordinates(const YamlNode& coords, Plant& plant) {
  const int n = plant.n();
  if (!coords.IsSequence() || static_cast<int>(coords.size()) != n) {
    coords.Fail("expected a list of " + std::to_string(n) + " names");
  }
  for (int i = 0; i < n; ++i) {
    plant.coordinates[i] = coords.Element(i).String();
    if (plant.coordinates[i].empty()) coords.Element(i).Fail("a coordinate name must not be empty");
    for (int j = 0; j < i; ++j) {
      if (plant.coordinates[j] == plant.coordinates[i]) {
        coords.Element(i).Fail("duplicate coordinate name '" + plant.coordinates[i] +
                               "' (each coordinate needs its own name)");
      }
    }
  }
}

// damping: n coefficients (the diagonal) or an n x n matrix.
void ParseDamping(const YamlNode& damping, Plant& plant) {
  const int n = plant.n();
  if (damping.IsSequence() && damping.size() > 0 && damping.Element(0).IsSequence()) {
    plant.params.damping = damping.Matrix(n);
  } else {
    const Vec d = damping.Vector(n, plant.ForceUnit() + std::string(" s/") + plant.PositionUnit());
    plant.params.damping = d.asDiagonal();
  }
}

// actuator: {limit, unit, force_per_amp}; a limit in A becomes a force through force_per_amp.
void ParseActuator(const YamlNode& act, Plant& plant) {
  const int m = plant.m();
  act.CheckKeys({"limit", "unit", "force_per_amp"});
  std::string unit = plant.ForceUnit();
  if (auto u = act.Find("unit")) unit = u->String();
  if (auto k = act.Find("force_per_amp")) {
    plant.actuator.force_per_amp = k->Vector(m);
    plant.actuator.force_per_amp_given = true;
  }
  if (auto lim = act.Find("limit")) {
    Vec limit = lim->Vector(m);
    if (unit == "A") {
      if (!act.Has("force_per_amp")) act.Fail("unit A needs force_per_amp");
      limit = (limit.array() * plant.actuator.force_per_amp.array()).matrix();
    } else if (unit != plant.ForceUnit()) {
      act.Child("unit").Fail("expected '" + std::string(plant.ForceUnit()) + "' or 'A', got '" +
                             unit + "'");
    }
    plant.actuator.limit = limit;
  }
}

// encoder: counts_per_rev (revolute joints) or resolution (rad or m per count), 0 = exact.
void ParseEncoder(const YamlNode& enc, Plant& plant) {
  const int n = plant.n();
  enc.CheckKeys({"counts_per_rev", "resolution"});
  if (enc.Has("counts_per_rev") == enc.Has("resolution")) {
    enc.Fail("give exactly one of counts_per_rev or resolution");
  }
  if (auto c = enc.Find("counts_per_rev")) {
    if (plant.params.family == PlantFamily::kSingleAxis &&
        plant.params.joint == JointKind::kPrismatic) {
      c->Fail(
          "counts_per_rev applies to revolute joints; give a prismatic axis' encoder as "
          "resolution (m/count)");
    }
    // A count is the file's form, not the plant's (which holds the resolution): its rule is here.
    const Vec counts = c->Vector(n);
    for (int i = 0; i < n; ++i) {
      if (!(counts[i] >= 0.0)) c->Element(i).Fail("counts_per_rev must be >= 0 (0 = exact)");
      plant.encoder.resolution[i] = counts[i] > 0.0 ? 2.0 * M_PI / counts[i] : 0.0;
    }
  } else {
    plant.encoder.resolution = enc.Child("resolution").Vector(n);
  }
}

Plant ParsePlant(const YamlNode& root) {
  root.CheckKeys({"name", "family", "joint", "coordinates", "parameters", "damping", "friction",
                  "actuator", "encoder", "standard_deviation"});
  Plant plant = ParseFamilyAndParameters(root);
  if (auto name = root.Find("name")) plant.name = name->String();
  if (auto coords = root.Find("coordinates")) ParseCoordinates(*coords, plant);
  ParseDamping(root.Child("damping", "list of n coefficients or an n x n matrix"), plant);
  if (auto friction = root.Find("friction")) ParseFriction(*friction, plant);
  if (auto sd = root.Find("standard_deviation")) ParseUncertainty(*sd, plant);
  if (auto act = root.Find("actuator")) ParseActuator(*act, plant);
  if (auto enc = root.Find("encoder")) ParseEncoder(*enc, plant);
  WithLocation(root, [&] { plant.Validate(); });
  return plant;
}

// The plant entry of a simulate config: a path, or {file, ideal, actuator_limit}.
Plant ParsePlantEntry(const YamlNode& entry, std::string& plant_path) {
  if (entry.IsScalar()) {
    plant_path = ResolvePath(entry.file(), entry.String());
    return LoadPlantFile(plant_path);
  }
  entry.CheckKeys({"file", "ideal", "actuator_limit"});
  plant_path = ResolvePath(entry.file(), entry.Child("file", "path of a plant file").String());
  Plant plant = LoadPlantFile(plant_path);
  if (auto ideal = entry.Find("ideal"); ideal && ideal->Bool()) plant = plant.Ideal();
  if (auto lim = entry.Find("actuator_limit")) {
    plant.actuator.limit = lim->Vector(plant.m(), plant.ForceUnit());
    // The override's rule is the plant's (its key actuator.limit), told at actuator_limit here.
    try {
      plant.Validate();
    } catch (const InvalidParameter& e) {
      if (e.key() == "actuator.limit" && e.index() >= 0) lim->Element(e.index()).Fail(e.what());
      entry.Locate(e.key(), e.index()).Fail(e.what());
    }
  }
  return plant;
}

// A controller section's gains in SI: stated per amp (units: A), they become force gains through
// the actuator's force per amp.
struct GainReader {
  const YamlNode& node;
  Vec scale;  // force per unit of the file's gains, per joint
  int m;
  Vec operator()(const char* key, const char* what) const {
    return Vec((node.Child(key, what).Vector(m, what).array() * scale.array()).matrix());
  }
};

GainReader ReadGainsIn(const YamlNode& node, const Plant& plant) {
  std::string unit = plant.ForceUnit();
  if (auto u = node.Find("units")) unit = u->String();
  if (unit != plant.ForceUnit() && unit != "A") {
    node.Child("units").Fail("expected '" + std::string(plant.ForceUnit()) + "' or 'A', got '" +
                             unit + "'");
  }
  if (unit == "A" && !plant.actuator.force_per_amp_given) {
    node.Child("units").Fail("gains in A need the plant's actuator.force_per_amp (" +
                             std::string(plant.ForceUnit()) + "/A); the plant file gives none");
  }
  const int m = plant.m();
  return {node, unit == "A" ? plant.actuator.force_per_amp : Vec::Ones(m), m};
}

// lag / saturated_lag: (K, T, alpha) or (K_P, K_I, R_c), and the saturated law's alpha_i, beta_i.
Controller ParseLagController(const YamlNode& node, ControllerType type, const GainReader& gain,
                              bool enforce) {
  const int m = gain.m;
  if (type == ControllerType::kLag) {
    node.CheckKeys(
        {"type", "units", "K", "T", "alpha", "K_P", "K_I", "R_c", "gravity_compensation"});
  } else {
    node.CheckKeys({"type", "units", "K", "T", "alpha", "K_P", "K_I", "R_c", "alpha_1", "alpha_2",
                    "beta_1", "beta_2", "gravity_compensation"});
  }
  const bool shape = node.Has("K") || node.Has("T") || node.Has("alpha");
  const bool gains = node.Has("K_P") || node.Has("K_I") || node.Has("R_c");
  if (shape == gains) node.Fail("give the gains as (K, T, alpha) or as (K_P, K_I, R_c), not both");
  LagGains g;
  if (shape) {
    LagShape s;
    s.K = gain("K", "N m/rad");
    s.T = node.Child("T", "s").Vector(m, "s");
    s.alpha = node.Child("alpha", "dimensionless, > 1").Vector(m);
    g = enforce ? WithLocation(node, [&] { return GainsFromShape(s); })
                : GainsFromShapeUnchecked(s);
  } else {
    g.K_P = gain("K_P", "N m/rad");
    g.K_I = gain("K_I", "N m/rad");
    // R_c K_I has units 1/s, so R_c scales inversely with the gains.
    g.R_c = (node.Child("R_c", "rad/(N m s)").Vector(m).array() / gain.scale.array()).matrix();
  }
  if (type == ControllerType::kLag) return MakeLag(g);
  const Vec a1 = node.Child("alpha_1", "dimensionless").Vector(m);
  const Vec a2 = node.Child("alpha_2", "dimensionless").Vector(m);
  const Vec b1 = node.Child("beta_1", "1/rad").Vector(m);
  const Vec b2 = node.Child("beta_2", "1/rad").Vector(m);
  return MakeSaturatedLag(g, a1, a2, b1, b2);
}

// pid: G_P, G_D, G_I, derivative_cutoff (default 100 rad/s), anti_windup, tracking_time.
Controller ParsePidController(const YamlNode& node, const Plant& plant, const GainReader& gain) {
  const int m = gain.m;
  node.CheckKeys({"type", "units", "G_P", "G_D", "G_I", "derivative_cutoff", "anti_windup",
                  "tracking_time", "gravity_compensation"});
  Vec cutoff = Vec::Constant(m, 100.0);
  if (auto cut = node.Find("derivative_cutoff")) cutoff = cut->Vector(m, "rad/s");
  AntiWindup aw = AntiWindup::kNone;
  if (auto a = node.Find("anti_windup")) {
    const std::string s = a->String();
    if (!ParseAntiWindup(s, aw))
      a->Fail("expected " + NamesIn(kAntiWindupNames) + ", got '" + s + "'");
  }
  const Vec gp = gain("G_P", "N m/rad"), gd = gain("G_D", "N m s/rad");
  const Vec gi = gain("G_I", "N m/(rad s)");
  Controller c = MakePid(gp, gd, gi, cutoff, plant.actuator.limit, aw);
  if (auto tt = node.Find("tracking_time")) c.tracking_time = tt->Vector(m, "s");
  return c;
}

Controller ParseController(const YamlNode& node, const Plant& plant, GainRules rules) {
  const bool enforce = rules == GainRules::kEnforce;
  const YamlNode type_node = node.Child("type", NamesIn(kControllerTypeNames));
  const std::string type_name = type_node.String();
  const GainReader gain = ReadGainsIn(node, plant);
  ControllerType type = ControllerType::kLag;
  if (!ParseControllerType(type_name, type)) {
    type_node.Fail("unknown controller type '" + type_name + "' (expected " +
                   NamesIn(kControllerTypeNames) + ")");
  }
  Controller c = type == ControllerType::kPid ? ParsePidController(node, plant, gain)
                                              : ParseLagController(node, type, gain, enforce);
  if (auto g = node.Find("gravity_compensation")) c.gravity_compensation = g->Bool();
  if (enforce) WithLocation(node, [&] { c.Validate(); });
  return c;
}

ExpectedFailures ParseExpectedFailures(const YamlNode& node) {
  ExpectedFailures out;
  if (!node.IsMap()) node.Fail("expected a mapping {check: reason}");
  const std::vector<std::string>& ids = CheckIds();
  for (const auto& [check, reason] : node.Items()) {
    if (std::find(ids.begin(), ids.end(), check) == ids.end()) {
      std::string list;
      for (const std::string& id : ids) list += (list.empty() ? "" : ", ") + id;
      reason.Fail("'" + check + "' is not a check of pbtune verify (checks: " + list + ")");
    }
    out.emplace_back(check, reason.String());
  }
  return out;
}

// The controller entry of a simulate config: inline, or the path of a gain file.
Controller ParseControllerEntry(const YamlNode& node, const Plant& plant, GainRules rules) {
  if (node.IsScalar()) {
    return LoadGainFile(ResolvePath(node.file(), node.String()), plant, rules).controller;
  }
  return ParseController(node, plant, rules);
}

SimOptions ParseOptions(const YamlNode& node) {
  node.CheckKeys(
      {"mode", "sample_rate", "substeps", "step", "quantisation", "record_interval", "runaway"});
  SimOptions o;
  if (auto mode = node.Find("mode")) {
    const std::string s = mode->String();
    if (!ParseSimMode(s, o.mode))
      mode->Fail("expected " + NamesIn(kSimModeNames) + ", got '" + s + "'");
  }
  o.sample_rate = node.NumberOr("sample_rate", o.sample_rate);
  if (auto s = node.Find("substeps")) o.substeps = s->Int();
  o.step = node.NumberOr("step", o.step);
  if (auto q = node.Find("quantisation")) o.quantise = q->Bool();
  o.record_interval = node.NumberOr("record_interval", o.record_interval);
  o.runaway = node.NumberOr("runaway", o.runaway);
  WithLocation(node, [&] { o.Validate(); });
  return o;
}

// A target of `node`: `target` (q_a*, m entries) or `target_links` (the links' q_l*, one per joint,
// on a chain plant), exactly one of the two; q_a* = the actuated part of EquilibriumFromLinks.
Vec ParseTarget(const YamlNode& node, const Plant& plant) {
  const auto links = node.Find("target_links");
  if (!links) {
    return node.Child("target", "q_a*, one entry per actuated coordinate, or target_links: q_l*")
        .Vector(plant.m(), plant.PositionUnit());
  }
  if (node.Has("target")) {
    links->Fail(
        "give target (q_a*, the actuated coordinates) or target_links (q_l*, the links), "
        "not both");
  }
  if (plant.params.family != PlantFamily::kChain) {
    links->Fail("target_links needs a chain plant (a URDF and its overlay); " + plant.name +
                " is of the " + ToString(plant.params.family) + " family: give target (q_a*)");
  }
  const Vec q_link = links->Vector(
      plant.m(), std::string(plant.PositionUnit()) + ", the links' q_l*, one per joint");
  return WithLocation(*links,
                      [&] { return Vec(EquilibriumFromLinks(plant, q_link).tail(plant.m())); });
}

// set_points: a non-empty list of {time: s, target: [q_a*]} (or target_links: [q_l*]).
std::vector<std::pair<double, Vec>> ParseSetPoints(const YamlNode& list, const Plant& plant) {
  if (!list.IsSequence() || list.size() == 0)
    list.Fail("expected a non-empty list of {time, target}");
  std::vector<std::pair<double, Vec>> points;
  for (std::size_t j = 0; j < list.size(); ++j) {
    const YamlNode point = list.Element(j);
    point.CheckKeys({"time", "target", "target_links"});
    const double time = point.Child("time", "s").Number();
    points.emplace_back(time, ParseTarget(point, plant));
  }
  return points;
}

Scenario ParseScenario(const std::string& name, const YamlNode& node, const Plant& plant,
                       const std::vector<std::string>& extra_keys) {
  Scenario s;
  s.name = name;
  const YamlNode type_node = node.Child("type", NamesIn(kScenarioTypeNames));
  const std::string type = type_node.String();
  if (!ParseScenarioType(type, s.type)) {
    type_node.Fail("unknown scenario type '" + type + "' (expected " + NamesIn(kScenarioTypeNames) +
                   ")");
  }
  auto keys = [&](std::vector<std::string> allowed) {
    allowed.insert(allowed.end(), extra_keys.begin(), extra_keys.end());
    node.CheckKeys(allowed);
  };
  switch (s.type) {
    case ScenarioType::kStep:
      keys({"type", "target", "target_links", "initial_q", "initial_v", "duration"});
      break;
    case ScenarioType::kClamp:
      keys({"type", "target", "target_links", "initial_q", "duration", "release_time"});
      s.release_time = node.Child("release_time", "s").Number();
      break;
    case ScenarioType::kForceStep: {
      keys({"type", "target", "target_links", "initial_q", "initial_v", "duration", "coordinate",
            "force", "time"});
      const YamlNode coord = node.Child("coordinate", "name of a plant coordinate");
      s.force_coordinate = CoordinateIndex(coord, coord.String(), plant);
      s.force = node.Child("force", plant.ForceUnit()).Number();
      s.force_time = node.NumberOr("time", 0.0);
      break;
    }
    case ScenarioType::kSetPoints:
      keys({"type", "set_points", "initial_q", "initial_v", "duration"});
      s.set_points =
          ParseSetPoints(node.Child("set_points", "list of {time: s, target: [q_a*]}"), plant);
      break;
  }
  if (s.type == ScenarioType::kSetPoints) {
    s.target = s.set_points.back().second;
  } else {
    s.target = ParseTarget(node, plant);
  }
  if (auto q0 = node.Find("initial_q")) s.initial_q = q0->Vector(plant.n(), plant.PositionUnit());
  if (auto v0 = node.Find("initial_v")) s.initial_v = v0->Vector(plant.n(), plant.VelocityUnit());
  s.duration = node.NumberOr("duration", s.duration);
  WithLocation(node, [&] { s.Validate(plant); });
  return s;
}

void CheckMetricWindow(const YamlNode& scenario_node, const MetricOptions& metrics,
                       const Scenario& scenario) {
  // At the scenario, whose duration and the metrics' window disagree.
  try {
    metrics.ValidateFor(scenario);
  } catch (const InvalidParameter& e) { scenario_node.Fail(e.what()); }
}

MetricOptions ParseMetricOptions(const YamlNode& node) {
  node.CheckKeys({"final_window", "settling_band"});
  MetricOptions m;
  m.final_window = node.NumberOr("final_window", m.final_window);
  m.settling_band = node.NumberOr("settling_band", m.settling_band);
  WithLocation(node, [&] { m.Validate(); });
  return m;
}

}  // namespace detail

using namespace detail;

Plant LoadPlantFile(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  if (root.IsMap() && root.Has("urdf")) return LoadRobotPlant(path);  // a URDF overlay
  return ParsePlant(root);
}

bool LoadGainFilePlant(const std::string& path, Plant& plant, std::string& plant_path) {
  const YamlNode root = YamlNode::LoadFile(path);
  auto entry = root.Find("plant");
  if (!entry) return false;
  plant = ParsePlantEntry(*entry, plant_path);
  return true;
}

GainFile LoadGainFile(const std::string& path, const Plant& plant, GainRules rules) {
  const YamlNode root = YamlNode::LoadFile(path);
  // derived, margins, cost and provenance are what a tuner reports; they are read back as text.
  root.CheckKeys({"description", "plant", "controller", "target", "sample_rate",
                  "expected_failures", "derived", "margins", "cost", "provenance"});
  GainFile g;
  g.path = path;
  if (auto p = root.Find("plant")) {
    g.plant_path = ResolvePath(path, p->IsScalar() ? p->String() : p->Child("file").String());
  }
  g.controller = ParseController(root.Child("controller"), plant, rules);
  if (auto t = root.Find("target")) {
    g.target = t->Vector(-1, plant.PositionUnit());
    if (g.target.size() != plant.m() && g.target.size() != plant.n()) {
      t->Fail("expected " + std::to_string(plant.m()) + " entries (q_a*) or " +
              std::to_string(plant.n()) + " (the whole q*, unactuated first), got " +
              std::to_string(g.target.size()));
    }
  }
  if (auto r = root.Find("sample_rate")) {
    g.sample_rate = r->Number();
    if (!(g.sample_rate > 0.0)) r->Fail("expected a positive number of Hz, got " + r->String());
  }
  if (auto d = root.Find("description")) g.description = d->String();
  if (auto e = root.Find("expected_failures")) g.expected_failures = ParseExpectedFailures(*e);
  return g;
}

bool IsSimulateConfig(const std::string& path) { return YamlNode::LoadFile(path).Has("scenarios"); }

const Scenario& SimulateConfig::FindScenario(const std::string& name) const {
  for (const auto& s : scenarios) {
    if (s.name == name) return s;
  }
  std::string list;
  for (const auto& s : scenarios) list += (list.empty() ? "" : ", ") + s.name;
  throw InputError(path + ": no scenario named '" + name + "' (scenarios: " + list + ")");
}

SimulateConfig LoadSimulateConfig(const std::string& path, GainRules rules) {
  const YamlNode root = YamlNode::LoadFile(path);
  root.CheckKeys({"description", "plant", "controller", "simulation", "metrics", "scenarios",
                  "expected_failures"});
  SimulateConfig cfg;
  cfg.path = path;
  cfg.plant = ParsePlantEntry(root.Child("plant", "a plant file path"), cfg.plant_path);
  const YamlNode controller = root.Child("controller");
  if (controller.IsScalar()) cfg.controller_path = ResolvePath(path, controller.String());
  cfg.controller = ParseControllerEntry(controller, cfg.plant, rules);
  if (auto e = root.Find("expected_failures")) cfg.expected_failures = ParseExpectedFailures(*e);
  if (auto sim = root.Find("simulation")) cfg.options = ParseOptions(*sim);
  if (auto met = root.Find("metrics")) cfg.metrics = ParseMetricOptions(*met);
  const YamlNode scenarios = root.Child("scenarios", "a mapping of named scenarios");
  if (!scenarios.IsMap() || scenarios.size() == 0) scenarios.Fail("expected named scenarios");
  for (const auto& [name, node] : scenarios.Items()) {
    cfg.scenarios.push_back(ParseScenario(name, node, cfg.plant));
    CheckMetricWindow(node, cfg.metrics, cfg.scenarios.back());
  }
  return cfg;
}

}  // namespace pbtune
