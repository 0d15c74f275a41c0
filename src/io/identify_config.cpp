// Loading of identify configs (schema in docs/formats.md, "Identify config").
#include <cmath>

#include "config_internal.hpp"
#include "pbtune/error.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "yaml_reader.hpp"

namespace pbtune {
namespace {

using detail::CoordinateIndex;
using detail::ParseParameterId;
using detail::ResolvePath;

// A column: its header name, or {column: name, scale: factor to SI}.
Column ParseColumn(const YamlNode& node, const std::string& unit) {
  Column c;
  if (node.IsScalar()) {
    c.name = node.String();
    return c;
  }
  node.CheckKeys({"column", "scale"});
  c.name = node.Child("column", "the column's header name").String();
  c.scale = node.NumberOr("scale", 1.0);
  if (!(c.scale != 0.0))
    node.Child("scale").Fail("scale must be non-zero (factor to " + unit + ")");
  return c;
}

// {coordinate: column} for every coordinate in `names` (all are required).
std::vector<Column> ParseColumns(const YamlNode& node, const std::vector<std::string>& names,
                                 const std::string& unit) {
  if (!node.IsMap())
    node.Fail("expected {coordinate: column} for " + std::to_string(names.size()) + " coordinates");
  std::vector<Column> cols(names.size());
  std::vector<bool> seen(names.size(), false);
  for (const auto& [name, entry] : node.Items()) {
    std::size_t index = names.size();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) index = i;
    }
    if (index == names.size()) {
      std::string list;
      for (const auto& c : names) list += (list.empty() ? "" : ", ") + c;
      node.Locate(name, -1).Fail("'" + name + "' is not one of " + list);
    }
    cols[index] = ParseColumn(entry, unit);
    seen[index] = true;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!seen[i])
      node.Fail("missing column of coordinate '" + names[i] + "' (every one is needed)");
  }
  return cols;
}

LogSpec ParseLog(const YamlNode& node, const Plant& plant) {
  node.CheckKeys({"file", "time", "positions", "inputs"});
  LogSpec log;
  log.file = ResolvePath(node.file(), node.Child("file", "path of a CSV log").String());
  log.time = ParseColumn(node.Child("time", "column of the time"), "s");
  log.positions = ParseColumns(node.Child("positions", "{coordinate: column}"), plant.coordinates,
                               plant.PositionUnit());
  const std::vector<std::string> actuated(plant.coordinates.begin() + plant.l(),
                                          plant.coordinates.end());
  log.inputs = ParseColumns(node.Child("inputs", "{actuated coordinate: column}"), actuated,
                            plant.ForceUnit());
  return log;
}

std::vector<LogSpec> ParseLogs(const YamlNode& node, const Plant& plant) {
  if (!node.IsSequence() || node.size() == 0)
    node.Fail("expected a list of logs ({file, time, positions, inputs})");
  std::vector<LogSpec> logs;
  for (std::size_t i = 0; i < node.size(); ++i) logs.push_back(ParseLog(node.Element(i), plant));
  return logs;
}

// free: {coordinate: {parameter: [lower, upper] | {initial, bounds}}}.
std::vector<FreeParameter> ParseFree(const YamlNode& node, const Plant& plant) {
  if (!node.IsMap() || node.size() == 0)
    node.Fail("expected {coordinate: {parameter: [lower, upper]}}");
  std::vector<FreeParameter> free;
  for (const auto& [name, entry] : node.Items()) {
    const int c = CoordinateIndex(node.Locate(name, -1), name, plant);
    if (!entry.IsMap()) entry.Fail("expected {parameter: [lower, upper]}");
    for (const auto& [kind, value] : entry.Items()) {
      // {positive: ..., negative: ...}: one parameter per direction (both are needed).
      const bool per_direction = value.IsMap() && (value.Has("positive") || value.Has("negative"));
      if (per_direction) {
        value.CheckKeys({"positive", "negative"});
        value.Child("positive", "[lower, upper] or {initial, bounds} of positive motion");
        value.Child("negative", "[lower, upper] or {initial, bounds} of negative motion");
      }
      for (const int dir : per_direction ? std::vector<int>{1, -1} : std::vector<int>{0}) {
        const YamlNode spec = dir == 0 ? value : value.Child(dir > 0 ? "positive" : "negative");
        FreeParameter f;
        f.id = ParseParameterId(entry.Locate(kind, -1), c, kind, plant);
        f.id.direction = dir;
        if (dir != 0 && !ParameterExists(plant.params.family, f.id)) {
          value.Fail(kind +
                     " has no value per direction (coulomb, breakaway, stribeck_velocity and "
                     "viscous have)");
        }
        for (const auto& other : free) {
          const bool overlaps = other.id.coordinate == f.id.coordinate &&
                                other.id.kind == f.id.kind &&
                                (other.id.direction == f.id.direction || other.id.direction == 0 ||
                                 f.id.direction == 0);
          if (overlaps) entry.Locate(kind, -1).Fail("parameter given twice");
        }
        f.initial = ParameterValue(plant.params, f.id);
        YamlNode bounds = spec;
        if (spec.IsMap()) {
          spec.CheckKeys({"initial", "bounds"});
          f.initial = spec.NumberOr("initial", f.initial);
          bounds = spec.Child("bounds", "[lower, upper] in " + plant.ParameterUnit(f.id));
        }
        const Vec b = bounds.Vector(2, plant.ParameterUnit(f.id));
        f.lower = b[0], f.upper = b[1];
        if (!(f.lower < f.upper)) bounds.Fail("bounds must satisfy lower < upper");
        // The plant's own sign rules (plant.hpp): a bound may not admit a value the plant rejects.
        // A link's mass and principal-axis moments are positive, its centre of mass and products
        // of inertia of any sign (chain_parameters.hpp; the tensor's rule is checked at the end).
        const ParamKind k = f.id.kind;
        const bool positive = k == ParamKind::kInertia || k == ParamKind::kSpringStiffness ||
                              k == ParamKind::kPayloadMass || k == ParamKind::kLinkMass ||
                              k == ParamKind::kLinkIxx || k == ParamKind::kLinkIyy ||
                              k == ParamKind::kLinkIzz;
        const bool any_sign = k == ParamKind::kOffset || k == ParamKind::kPayloadComX ||
                              k == ParamKind::kPayloadComY || k == ParamKind::kPayloadComZ ||
                              (IsLinkInertial(k) && !positive);
        const bool non_negative = !any_sign && !positive;
        if (positive && !(f.lower > 0.0)) {
          bounds.Fail(std::string(ToString(f.id.kind)) + " must be positive; the lower bound is " +
                      std::to_string(f.lower) + " " + plant.ParameterUnit(f.id));
        }
        if (non_negative && !(f.lower >= 0.0)) {
          bounds.Fail(std::string(ToString(f.id.kind)) + " must be >= 0; the lower bound is " +
                      std::to_string(f.lower) + " " + plant.ParameterUnit(f.id));
        }
        if (!(f.initial >= f.lower && f.initial <= f.upper)) {
          spec.Fail("initial value " + std::to_string(f.initial) + " " + plant.ParameterUnit(f.id) +
                    " lies outside the bounds");
        }
        free.push_back(f);
      }
    }
  }
  return free;
}

// The inverse_dynamics section into cfg.inverse_dynamics (InverseDynamicsOptions::Validate's
// rules, located at the key; a value given explicitly may not ask for the default).
void ParseInverseDynamics(const YamlNode& node, IdentifyConfig& cfg) {
  node.CheckKeys({"cutoff", "order", "decimation", "filter_inputs", "zero_order_hold", "min_speed",
                  "sliding_margin", "loss", "loss_scale"});
  InverseDynamicsOptions& o = cfg.inverse_dynamics;
  o.cutoff = node.NumberOr("cutoff", 0.0);
  if (!(o.cutoff > 0.0) && node.Has("cutoff"))
    node.Child("cutoff").Fail("cutoff must be positive (Hz)");
  if (auto x = node.Find("order")) o.order = x->Int();
  if (auto x = node.Find("decimation")) {
    o.decimation = x->Int();
    if (o.decimation < 1) x->Fail("decimation must be >= 1");
  }
  if (auto x = node.Find("filter_inputs")) o.filter_inputs = x->Bool();
  if (auto x = node.Find("zero_order_hold")) o.zero_order_hold = x->Bool();
  if (auto x = node.Find("min_speed")) {
    o.min_speed = x->Number();
    if (!(o.min_speed >= 0.0))
      x->Fail("min_speed must be >= 0 (" + std::string(cfg.plant.VelocityUnit()) + ")");
  }
  if (auto x = node.Find("sliding_margin")) {
    o.sliding_margin = x->Number();
    if (!(o.sliding_margin >= 0.0) || !std::isfinite(o.sliding_margin))
      x->Fail("sliding_margin must be >= 0 (s)");
  }
  if (auto x = node.Find("loss")) {
    if (!ParseLoss(x->String(), o.loss))
      x->Fail("expected " + NamesIn(kLossNames) + ", got '" + x->String() + "'");
  }
  o.loss_scale = node.NumberOr("loss_scale", o.loss_scale);
  WithLocation(node, [&] { o.Validate(); });
}

// The output_error section into cfg.output_error (OutputErrorOptions::Validate's rules).
void ParseOutputError(const YamlNode& node, IdentifyConfig& cfg) {
  node.CheckKeys(
      {"segment_duration", "smoothing_velocity", "substeps", "start_from_inverse_dynamics"});
  OutputErrorOptions& o = cfg.output_error;
  o.segment_duration = node.NumberOr("segment_duration", o.segment_duration);
  o.smoothing_velocity = node.NumberOr("smoothing_velocity", o.smoothing_velocity);
  if (!(o.smoothing_velocity > 0.0)) {
    node.Child("smoothing_velocity")
        .Fail("smoothing_velocity must be positive (" + std::string(cfg.plant.VelocityUnit()) +
              ")");
  }
  if (auto x = node.Find("start_from_inverse_dynamics")) o.start_from_inverse_dynamics = x->Bool();
  if (auto x = node.Find("substeps")) o.substeps = x->Int();
  WithLocation(node, [&] { o.Validate(); });
}

// The identifiability section into `o` (IdentifiabilityOptions::Validate's rules).
void ParseIdentifiability(const YamlNode& node, IdentifiabilityOptions& o) {
  node.CheckKeys({"max_condition", "max_relative_std"});
  o.max_condition = node.NumberOr("max_condition", o.max_condition);
  o.max_relative_std = node.NumberOr("max_relative_std", o.max_relative_std);
  WithLocation(node, [&] { o.Validate(); });
}

// The solver section into `o` (SolverOptions::Validate's rules, located at the key).
void ParseSolver(const YamlNode& node, SolverOptions& o) {
  node.CheckKeys({"function_tolerance", "parameter_tolerance", "gradient_tolerance"});
  o.function_tolerance = node.NumberOr("function_tolerance", o.function_tolerance);
  o.parameter_tolerance = node.NumberOr("parameter_tolerance", o.parameter_tolerance);
  o.gradient_tolerance = node.NumberOr("gradient_tolerance", o.gradient_tolerance);
  WithLocation(node, [&] { o.Validate(); });
}

// The plant: a path, {file, ideal, actuator_limit}, or a plant file's mapping inline (it has a
// `family`), parsed by the plant file's own parser at its place in the config.
void ParseIdentifyPlant(const YamlNode& root, IdentifySetup& setup) {
  const YamlNode node = root.Child("plant", "a plant file, or a plant file's mapping inline");
  if (node.IsMap() && node.Has("family")) {
    setup.config.plant = detail::ParsePlant(node);
    setup.plant_sha256 = Sha256OfFile(setup.path);
  } else {
    setup.config.plant = detail::ParsePlantEntry(node, setup.plant_path);
  }
  setup.config.label = setup.path;
  setup.config.plant_label = setup.PlantProvenance();
}

// max_iterations and the solver and identifiability sections, shared by every method.
void ParseSolveOptions(const YamlNode& root, int& max_iterations, SolverOptions& solver,
                       IdentifiabilityOptions& identifiability) {
  if (auto x = root.Find("max_iterations")) {
    max_iterations = x->Int();
    if (max_iterations < 1) x->Fail("max_iterations must be >= 1");
  }
  if (auto node = root.Find("solver")) ParseSolver(*node, solver);
  if (auto node = root.Find("identifiability")) ParseIdentifiability(*node, identifiability);
}

// The top-level keys of inverse_dynamics and output_error.
void ParseDynamicMethod(const YamlNode& root, IdentifySetup& setup) {
  root.CheckKeys({"description", "plant", "method", "free", "estimation", "validation",
                  "inverse_dynamics", "output_error", "identifiability", "max_iterations", "solver",
                  "require_convergence", "input_delay"});
  IdentifyConfig& cfg = setup.config;
  cfg.free = ParseFree(root.Child("free", "the free parameters"), cfg.plant);
  setup.estimation = ParseLogs(root.Child("estimation", "a list of logs"), cfg.plant);
  if (auto v = root.Find("validation")) setup.validation = ParseLogs(*v, cfg.plant);
  if (auto node = root.Find("inverse_dynamics")) ParseInverseDynamics(*node, cfg);
  if (auto node = root.Find("output_error")) ParseOutputError(*node, cfg);
  ParseSolveOptions(root, cfg.max_iterations, cfg.solver, cfg.identifiability);
  if (auto x = root.Find("require_convergence")) cfg.require_convergence = x->Bool();
  // input_delay: s, or {initial, bounds: [lower, upper]} for a delay fitted by output error.
  if (auto x = root.Find("input_delay")) {
    if (x->IsMap()) {
      x->CheckKeys({"initial", "bounds"});
      const YamlNode bounds = x->Child("bounds", "[lower, upper] in s");
      const Vec b = bounds.Vector(2, "s");
      if (!(b[0] >= 0.0) || !(b[0] < b[1]) || !std::isfinite(b[1]))
        bounds.Fail("input_delay bounds must satisfy 0 <= lower < upper (s)");
      cfg.input_delay_free = true;
      cfg.input_delay_lower = b[0], cfg.input_delay_upper = b[1];
      cfg.input_delay = x->NumberOr("initial", 0.5 * (b[0] + b[1]));
      if (!(cfg.input_delay >= b[0] && cfg.input_delay <= b[1]))
        x->Child("initial").Fail("input_delay initial value lies outside its bounds (s)");
    } else {
      cfg.input_delay = x->Number();
      if (!(cfg.input_delay >= 0.0) || !std::isfinite(cfg.input_delay))
        x->Fail("input_delay must be >= 0 (s), or {initial, bounds} to fit it");
    }
  }
  WithLocation(root, [&] { cfg.Validate(); });
}

// A coordinate by name (`node` is its entry).
int MapCoordinate(const YamlNode& node, const Plant& plant) {
  const std::string name = node.String();
  return CoordinateIndex(node, name, plant);
}

FrictionTableSpec ParseFrictionTable(const YamlNode& node, const Plant& plant) {
  node.CheckKeys({"file", "coordinate", "velocity", "friction"});
  FrictionTableSpec t;
  t.file = ResolvePath(node.file(), node.Child("file", "path of a CSV table").String());
  t.coordinate = MapCoordinate(node.Child("coordinate", "the coordinate's name"), plant);
  t.velocity = ParseColumn(node.Child("velocity", "column of the velocity"), plant.VelocityUnit());
  t.friction = ParseColumn(node.Child("friction", "column of the friction"), plant.ForceUnit());
  return t;
}

FrictionRunSpec ParseFrictionRun(const YamlNode& node, const Plant& plant) {
  node.CheckKeys({"file", "time", "positions", "inputs", "coordinate", "steady"});
  FrictionRunSpec r;
  r.key = node.key_path();
  r.log.file = ResolvePath(node.file(), node.Child("file", "path of a CSV log").String());
  r.log.time = ParseColumn(node.Child("time", "column of the time"), "s");
  r.log.positions = ParseColumns(node.Child("positions", "{coordinate: column}"), plant.coordinates,
                                 plant.PositionUnit());
  const std::vector<std::string> actuated(plant.coordinates.begin() + plant.l(),
                                          plant.coordinates.end());
  r.log.inputs = ParseColumns(node.Child("inputs", "{actuated coordinate: column}"), actuated,
                              plant.ForceUnit());
  const YamlNode coordinate = node.Child("coordinate", "the coordinate at constant velocity");
  r.coordinate = MapCoordinate(coordinate, plant);
  if (r.coordinate < plant.l())
    coordinate.Fail("a constant-velocity run needs an actuated coordinate");
  const YamlNode steady = node.Child("steady", "a list of [t0, t1] (s), the steady parts");
  if (!steady.IsSequence() || steady.size() == 0)
    steady.Fail("expected a list of [t0, t1] (s), the steady parts of the runs");
  for (std::size_t i = 0; i < steady.size(); ++i) {
    const Vec w = steady.Element(i).Vector(2, "s");
    if (!(w[0] < w[1])) steady.Element(i).Fail("a steady part [t0, t1] needs t0 < t1 (s)");
    r.steady.emplace_back(w[0], w[1]);
  }
  return r;
}

// The friction_map section into setup.map.
void ParseFrictionMapSection(const YamlNode& node, IdentifySetup& setup) {
  node.CheckKeys({"per_direction", "tables", "runs"});
  const Plant& plant = setup.config.plant;
  if (auto x = node.Find("per_direction")) setup.map.options.per_direction = x->Bool();
  if (!node.Has("tables") && !node.Has("runs"))
    node.Fail("expected tables (CSV of steady points) or runs (constant-velocity logs), or both");
  if (auto t = node.Find("tables")) {
    if (!t->IsSequence() || t->size() == 0) t->Fail("expected a list of tables");
    for (std::size_t i = 0; i < t->size(); ++i)
      setup.map.tables.push_back(ParseFrictionTable(t->Element(i), plant));
  }
  if (auto r = node.Find("runs")) {
    if (!r->IsSequence() || r->size() == 0) r->Fail("expected a list of runs");
    for (std::size_t i = 0; i < r->size(); ++i)
      setup.map.runs.push_back(ParseFrictionRun(r->Element(i), plant));
  }
}

// The top-level keys of method friction_map.
void ParseFrictionMapMethod(const YamlNode& root, IdentifySetup& setup) {
  root.CheckKeys({"description", "plant", "method", "free", "friction_map", "identifiability",
                  "max_iterations", "solver"});
  setup.friction_map = true;
  IdentifyConfig& cfg = setup.config;
  cfg.free = ParseFree(root.Child("free", "the free parameters"), cfg.plant);
  for (const FreeParameter& f : cfg.free) {
    if (f.id.direction != 0) {
      root.Locate("free." + cfg.plant.ParameterName(f.id), -1)
          .Fail(
              "a friction map fits the levels per direction with friction_map.per_direction: "
              "true; give each level one bound here");
    }
    if (f.id.kind == ParamKind::kInertia || f.id.kind == ParamKind::kSpringStiffness ||
        f.id.kind == ParamKind::kSpringDamping || f.id.kind == ParamKind::kPayloadMass ||
        f.id.kind == ParamKind::kPayloadComX || f.id.kind == ParamKind::kPayloadComY ||
        f.id.kind == ParamKind::kPayloadComZ || IsLinkInertial(f.id.kind)) {
      root.Locate("free." + cfg.plant.ParameterName(f.id), -1)
          .Fail(
              "a friction map determines coulomb, breakaway, stribeck_velocity, offset and "
              "viscous only");
    }
    if (f.id.kind == ParamKind::kOffset && root.Has("friction_map") &&
        root.Child("friction_map").Has("per_direction") &&
        root.Child("friction_map").Child("per_direction").Bool()) {
      root.Locate("free." + cfg.plant.ParameterName(f.id), -1)
          .Fail(
              "with friction_map.per_direction the offset is not separable from the two "
              "Coulomb levels; leave it out of free");
    }
  }
  ParseFrictionMapSection(root.Child("friction_map", "{tables, runs, per_direction}"), setup);
  FrictionMapOptions& o = setup.map.options;
  ParseSolveOptions(root, o.max_iterations, o.solver, o.identifiability);
  WithLocation(root, [&] { o.Validate(); });
}

}  // namespace

std::string IdentifySetup::PlantProvenance() const {
  return PlantInline() ? "inline in " + path : plant_path;
}

IdentifySetup LoadIdentifyConfig(const std::string& path) {
  const YamlNode root = YamlNode::LoadFile(path);
  IdentifySetup setup;
  setup.path = path;
  ParseIdentifyPlant(root, setup);
  IdentifyConfig& cfg = setup.config;
  const YamlNode method = root.Child("method", "inverse_dynamics, output_error or friction_map");
  if (method.String() == "friction_map") {
    ParseFrictionMapMethod(root, setup);
    return setup;
  }
  if (!ParseIdMethod(method.String(), cfg.method)) {
    method.Fail("expected inverse_dynamics, output_error or friction_map, got '" + method.String() +
                "'");
  }
  ParseDynamicMethod(root, setup);
  return setup;
}

}  // namespace pbtune
