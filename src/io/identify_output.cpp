// What identify prints and writes: the report (table, JSON) and the identified plant file.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/identify/identify.hpp"
#include "pbtune/io/identify_output.hpp"
#include "pbtune/io/robot_plant.hpp"

namespace pbtune {
namespace {

using detail::Exact;

std::string G(double x, int precision = 4) { return detail::Num(x, precision); }

double Relative(double sd, double value) {
  return value != 0.0 ? 100.0 * sd / std::abs(value) : std::numeric_limits<double>::infinity();
}

std::string List(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Exact(v[i]);
  return s + "]";
}

std::string SettingsLine(const IdentifyConfig& cfg, const LogSettings& st) {
  const Plant& plant = cfg.plant;
  std::ostringstream s;
  s << st.file << " (" << (st.validation ? "validation" : "estimation")
    << "): " << G(st.sample_rate, 6) << " Hz, " << st.samples << " samples; low-pass "
    << G(st.cutoff, 4) << " Hz (order " << st.order << ")";
  if (cfg.method == IdMethod::kInverseDynamics) {
    s << ", decimation " << st.decimation << ", " << st.edge_samples
      << " samples dropped at each edge";
    for (std::size_t r = 0; r < st.rows.size(); ++r) {
      s << ", " << plant.coordinates[static_cast<std::size_t>(st.rows[r])] << ": min speed "
        << G(st.min_speed[r], 4) << " " << plant.VelocityUnit() << " (" << st.sliding[r]
        << " residuals)";
    }
    s << ", sliding margin " << G(st.sliding_margin, 4) << " s";
    s << "; loss " << ToString(cfg.inverse_dynamics.loss);
    if (cfg.inverse_dynamics.loss != Loss::kNone)
      s << " (scale " << G(cfg.inverse_dynamics.loss_scale, 4) << " RMS)";
  } else {
    s << " for the segment starts, " << st.segments << " segments of "
      << G(cfg.output_error.segment_duration, 4) << " s, RK4 " << st.substeps
      << " substeps per sample, smoothing velocity " << G(cfg.output_error.smoothing_velocity, 4)
      << " " << plant.VelocityUnit() << "; loss none";
  }
  return s.str();
}

nlohmann::json SettingsJson(const IdentifyConfig& cfg, const LogSettings& st) {
  nlohmann::json j = {
      {"file", st.file},          {"use", st.validation ? "validation" : "estimation"},
      {"samples", st.samples},    {"sample_rate_Hz", st.sample_rate},
      {"cutoff_Hz", st.cutoff},   {"order", st.order},
      {"residuals", st.residuals}};
  if (cfg.method == IdMethod::kInverseDynamics) {
    j["decimation"] = st.decimation;
    j["edge_samples_dropped_each_end"] = st.edge_samples;
    j["sliding_margin_s"] = st.sliding_margin;
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t r = 0; r < st.rows.size(); ++r) {
      rows.push_back({{"coordinate", cfg.plant.coordinates[static_cast<std::size_t>(st.rows[r])]},
                      {"min_speed", st.min_speed[r]},
                      {"speed_unit", cfg.plant.VelocityUnit()},
                      {"residuals", st.sliding[r]}});
    }
    j["rows"] = rows;
  } else {
    j["segments"] = st.segments;
    j["substeps"] = st.substeps;
  }
  return j;
}

// A friction with levels per direction, a Stribeck exponent or a viscous term: every level,
// {positive, negative} where the directions differ (the plant file's friction entry).
std::string FullFriction(const DryFriction<double>& f) {
  const FrictionSide<double> p = f.Side(1), n = f.Side(-1);
  const auto level = [](double pos, double neg) {
    return pos == neg ? Exact(pos) : "{positive: " + Exact(pos) + ", negative: " + Exact(neg) + "}";
  };
  return "{coulomb: " + level(p.coulomb, n.coulomb) +
         ", breakaway: " + level(p.breakaway, n.breakaway) +
         ", stribeck_velocity: " + level(p.stribeck_velocity, n.stribeck_velocity) +
         ", stribeck_exponent: " + level(p.stribeck_exponent, n.stribeck_exponent) +
         ", viscous: " + level(p.viscous, n.viscous) + ", offset: " + Exact(f.offset) + "}";
}

}  // namespace

std::string IdentifyReport(const IdentifySetup& setup, const IdentifyResult& res) {
  const IdentifyConfig& cfg = setup.config;
  std::ostringstream s;
  const Plant& plant = cfg.plant;
  int name_width = 28;  // as wide as the longest name (a level per direction is longer)
  for (const FreeParameter& f : res.free)
    name_width = std::max(name_width, static_cast<int>(plant.ParameterName(f.id).size()) + 2);
  s << std::left << std::setw(name_width) << "parameter" << std::setw(12) << "unit" << std::right
    << std::setw(12) << "initial" << std::setw(14) << "estimate" << std::setw(12) << "std dev"
    << std::setw(10) << "rel[%]"
    << "  bounds\n";
  for (std::size_t j = 0; j < res.free.size(); ++j) {
    const FreeParameter& f = res.free[j];
    s << std::left << std::setw(name_width) << plant.ParameterName(f.id) << std::setw(12)
      << plant.ParameterUnit(f.id) << std::right << std::setw(12) << G(f.initial) << std::setw(14)
      << G(res.estimate[j], 6) << std::setw(12) << G(res.std_dev[j], 3) << std::setw(10)
      << G(Relative(res.std_dev[j], res.estimate[j]), 3) << "  [" << G(f.lower) << ", "
      << G(f.upper) << "]\n";
  }
  std::size_t width = 44;  // the log column: as wide as the longest path
  for (const LogFit& f : res.fits) width = std::max(width, f.file.size() + 2);
  s << "\n"
    << std::left << std::setw(static_cast<int>(width)) << "log" << std::setw(12) << "use"
    << std::setw(10) << "quantity" << std::right << std::setw(10) << "residuals" << std::setw(12)
    << "rel.err[%]" << std::setw(14) << "rms"
    << "\n";
  for (const LogFit& f : res.fits) {
    s << std::left << std::setw(static_cast<int>(width)) << f.file << std::setw(12)
      << (f.validation ? "validation" : "estimation") << std::setw(10) << f.quantity << std::right
      << std::setw(10) << f.residuals << std::setw(12) << G(f.relative_error, 4) << std::setw(14)
      << (G(f.rms, 4) + " " + f.unit) << "\n";
  }
  if (!res.fitted) {
    s << "\nno fit: the given plant's values of the free parameters (estimate) and its standard "
         "deviations, "
      << "on the config's logs"
      << (cfg.method == IdMethod::kOutputError
              ? " (every segment simulated from its filtered initial state)"
              : "")
      << "\nsettings (resolved):\n";
    for (const LogSettings& st : res.settings) s << "  " << SettingsLine(cfg, st) << "\n";
    for (const std::string& note : res.notes) s << "note: " << note << "\n";
    return s.str();
  }
  s << "\ncondition number " << G(res.condition, 3) << " (scaled information matrix, limit "
    << G(cfg.identifiability.max_condition, 3)
    << "), weighted residual variance s^2 = " << G(res.sigma2, 4) << " over " << res.residuals
    << " residuals, residual correlation time " << G(res.correlation_time, 3)
    << (res.segment_sandwich
            ? " samples (standard deviations: segment-wise sandwich, from the segments' scores), "
            : " samples (standard deviations include it), ")
    << res.iterations << " iterations over " << res.solves.size() << " solves (";
  for (std::size_t k = 0; k < res.solves.size(); ++k) {
    s << (k ? ", " : "") << res.solves[k].stage << " " << res.solves[k].iterations;
  }
  s << ")\n";
  s << "settings (resolved): input delay ";
  if (res.input_delay_fitted) {
    s << G(res.input_delay, 6) << " +- " << G(res.input_delay_std, 3) << " s";
    // In samples of the (first) estimation log too.
    const double fs = res.settings.empty() ? 0.0 : res.settings.front().sample_rate;
    if (fs > 0.0) {
      s << " = " << G(res.input_delay * fs, 4) << " +- " << G(res.input_delay_std * fs, 3)
        << " samples at " << G(fs, 6) << " Hz";
    }
    s << " (fitted, initial " << G(cfg.input_delay, 4) << ", bounds ["
      << G(cfg.input_delay_lower, 4) << ", " << G(cfg.input_delay_upper, 4) << "] s)\n";
  } else {
    s << G(res.input_delay, 4) << " s\n";
  }
  if (setup.PlantInline()) {
    s << "  plant: " << setup.PlantProvenance() << " (config sha256 " << setup.plant_sha256
      << ")\n";
  }
  for (const LogSettings& st : res.settings) s << "  " << SettingsLine(cfg, st) << "\n";
  for (const std::string& w : res.warnings) s << "warning: " << w << "\n";
  for (const std::string& note : res.notes) s << "note: " << note << "\n";
  return s.str();
}

namespace {

// The options as resolved: a default becomes the value used (on the first estimation log;
// every log's values are in log_settings).
nlohmann::json OptionsJson(const IdentifyConfig& cfg, const IdentifyResult& res) {
  const Plant& plant = cfg.plant;
  nlohmann::json opt;
  const LogSettings* first = res.settings.empty() ? nullptr : &res.settings.front();
  const auto same = [&res](auto get) {
    for (const LogSettings& st : res.settings) {
      if (get(st) != get(res.settings.front())) return false;
    }
    return true;
  };
  const auto resolved = [&](auto get) {
    return first && same(get) ? nlohmann::json(get(*first))
                              : nlohmann::json("per log, see log_settings");
  };
  if (cfg.method == IdMethod::kInverseDynamics) {
    const InverseDynamicsOptions& o = cfg.inverse_dynamics;
    opt = {{"cutoff_Hz", resolved([](const LogSettings& x) { return x.cutoff; })},
           {"order", o.order},
           {"decimation", resolved([](const LogSettings& x) { return x.decimation; })},
           {"edge_samples_dropped_each_end",
            resolved([](const LogSettings& x) { return x.edge_samples; })},
           {"zero_order_hold", o.zero_order_hold},
           {"filter_inputs", o.filter_inputs},
           {"min_speed", o.min_speed >= 0.0
                             ? nlohmann::json(o.min_speed)
                             : nlohmann::json("per log and coordinate, see log_settings")},
           {"speed_unit", plant.VelocityUnit()},
           {"sliding_margin_s", resolved([](const LogSettings& x) { return x.sliding_margin; })},
           {"loss", ToString(o.loss)},
           {"loss_scale_rms", o.loss_scale}};
  } else {
    const OutputErrorOptions& o = cfg.output_error;
    opt = {{"segment_duration_s", o.segment_duration},
           {"smoothing_velocity", o.smoothing_velocity},
           {"speed_unit", plant.VelocityUnit()},
           {"substeps", resolved([](const LogSettings& x) { return x.substeps; })},
           {"cutoff_Hz", resolved([](const LogSettings& x) { return x.cutoff; })},
           {"loss", "none"},
           {"start_from_inverse_dynamics", o.start_from_inverse_dynamics}};
  }
  opt["max_iterations"] = cfg.max_iterations;
  opt["require_convergence"] = cfg.require_convergence;
  opt["input_delay_s"] = res.input_delay;
  if (res.input_delay_fitted) {
    const double fs = res.settings.empty() ? 0.0 : res.settings.front().sample_rate;  // Hz
    opt["input_delay"] = {{"fitted", true},
                          {"estimate_s", res.input_delay},
                          {"std_dev_s", res.input_delay_std},
                          {"sample_rate_Hz", fs},
                          {"estimate_samples", res.input_delay * fs},
                          {"std_dev_samples", res.input_delay_std * fs},
                          {"initial_s", cfg.input_delay},
                          {"lower_s", cfg.input_delay_lower},
                          {"upper_s", cfg.input_delay_upper}};
  }
  return opt;
}

// Per free parameter: name, unit, initial value, bounds, estimate and standard deviation.
nlohmann::json ParametersJson(const Plant& plant, const IdentifyResult& res) {
  nlohmann::json params = nlohmann::json::array();
  for (std::size_t k = 0; k < res.free.size(); ++k) {
    const FreeParameter& f = res.free[k];
    params.push_back(
        {{"name", plant.ParameterName(f.id)},
         {"unit", plant.ParameterUnit(f.id)},
         {"initial", f.initial},
         {"lower", f.lower},
         {"upper", f.upper},
         {"estimate", res.estimate[k]},
         {"std_dev", res.std_dev[k]},
         {"relative_std_percent", res.estimate[k] != 0.0
                                      ? nlohmann::json(Relative(res.std_dev[k], res.estimate[k]))
                                      : nlohmann::json(nullptr)}});
  }
  return params;
}

nlohmann::json CorrelationJson(const IdentifyResult& res) {
  nlohmann::json corr = nlohmann::json::array();
  for (int r = 0; r < res.correlation.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < res.correlation.cols(); ++c) row.push_back(res.correlation(r, c));
    corr.push_back(row);
  }
  return corr;
}

nlohmann::json FitsJson(const IdentifyResult& res) {
  nlohmann::json fits = nlohmann::json::array();
  for (const LogFit& f : res.fits) {
    fits.push_back({{"file", f.file},
                    {"use", f.validation ? "validation" : "estimation"},
                    {"quantity", f.quantity},
                    {"residuals", f.residuals},
                    {"relative_error_percent", f.relative_error},
                    {"rms", f.rms},
                    {"rms_unit", f.unit}});
  }
  return fits;
}

}  // namespace

nlohmann::json IdentifyJson(const IdentifySetup& setup, const IdentifyResult& res) {
  const IdentifyConfig& cfg = setup.config;
  const Plant& plant = cfg.plant;
  nlohmann::json j;
  j["config"] = setup.path;
  j["plant"] = setup.PlantProvenance();
  if (setup.PlantInline()) j["config_sha256"] = setup.plant_sha256;
  j["method"] = ToString(cfg.method);
  j["fitted"] = res.fitted;  // false: pbtune identify --validate (no fit)
  j["options"] = OptionsJson(cfg, res);
  j["parameters"] = ParametersJson(plant, res);
  j["correlation"] = CorrelationJson(res);
  j["correlation_unit"] = "1";
  j["condition_number"] = res.condition;
  j["residual_variance_weighted"] = res.sigma2;
  j["residual_correlation_time_samples"] = res.correlation_time;
  j["covariance"] = res.segment_sandwich ? "segment_sandwich" : "s2_tau_inverse_information";
  j["residuals"] = res.residuals;
  j["iterations"] = res.iterations;
  j["termination"] = res.termination;
  j["status"] = res.usable() ? "converged" : "not_converged";
  j["warnings"] = res.warnings;
  nlohmann::json solves = nlohmann::json::array();
  for (const SolveRecord& sv : res.solves) {
    solves.push_back({{"stage", sv.stage},
                      {"iterations", sv.iterations},
                      {"converged", sv.converged},
                      {"termination", sv.termination}});
  }
  j["solves"] = solves;
  nlohmann::json ls = nlohmann::json::array();
  for (const LogSettings& st : res.settings) ls.push_back(SettingsJson(cfg, st));
  j["log_settings"] = ls;
  j["fits"] = FitsJson(res);
  j["notes"] = res.notes;
  return j;
}

namespace {

// The plant file's parameters section (per family) and its damping, units in comments.
void WriteMechanics(std::ostringstream& s, const Plant& plant) {
  const PlantParams<double>& p = plant.params;
  const std::string pu = plant.PositionUnit(), fu = plant.ForceUnit();
  s << "parameters:\n";
  if (p.family == PlantFamily::kQuanser2Dsfj) {
    s << "  a1: " << Exact(p.a1) << "  # kg m^2\n";
    s << "  a2: " << Exact(p.a2) << "  # kg m^2\n";
    s << "  b: " << Exact(p.b) << "  # kg m^2\n";
    s << "  motor_inertia: " << List({p.motor_inertia[0], p.motor_inertia[1]}) << "  # kg m^2\n";
    s << "  spring_stiffness: " << List({p.spring[0], p.spring[1]}) << "  # N m/rad\n";
  } else {
    s << "  " << (p.joint == JointKind::kPrismatic ? "mass: " : "inertia: ") << Exact(p.inertia)
      << (p.joint == JointKind::kPrismatic ? "  # kg\n" : "  # kg m^2\n");
    s << "  load_force: " << Exact(p.load_force) << "  # " << fu << "\n";
  }
  const Mat& D = p.damping;
  const bool diagonal = (D - Mat(D.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  if (diagonal) {
    std::vector<double> d(static_cast<std::size_t>(D.rows()));
    for (int i = 0; i < D.rows(); ++i) d[i] = D(i, i);
    s << "damping: " << List(d) << "  # " << fu << " s/" << pu << ", diagonal of D\n";
  } else {
    s << "damping:  # " << fu << " s/" << pu << "\n";
    for (int i = 0; i < D.rows(); ++i) {
      std::vector<double> row(static_cast<std::size_t>(D.cols()));
      for (int j = 0; j < D.cols(); ++j) row[j] = D(i, j);
      s << "  - " << List(row) << "\n";
    }
  }
}

// The friction section (coordinates with friction only): the four symmetric levels on one line,
// or every level (FullFriction) for a friction with directions, an exponent or a viscous term.
void WriteFriction(std::ostringstream& s, const Plant& plant) {
  const PlantParams<double>& p = plant.params;
  const std::string pu = plant.PositionUnit(), fu = plant.ForceUnit(), vu = plant.VelocityUnit();
  bool any = false;
  for (int i = 0; i < plant.n(); ++i) any |= p.friction[i].active();
  if (!any) return;
  s << "friction:  # " << fu << ", " << fu << ", " << vu << ", " << fu << "\n";
  for (int i = 0; i < plant.n(); ++i) {
    const DryFriction<double>& f = p.friction[i];
    if (!f.active()) continue;
    if (f.asymmetric || f.stribeck_exponent != 2.0 || f.viscous != 0.0) {
      s << "  " << plant.coordinates[i] << ": " << FullFriction(f) << "  # " << fu << ", " << fu
        << ", " << vu << ", 1, " << fu << " s/" << pu << ", " << fu << "\n";
      continue;
    }
    s << "  " << plant.coordinates[i] << ": {coulomb: " << Exact(f.coulomb)
      << ", breakaway: " << Exact(f.breakaway)
      << ", stribeck_velocity: " << Exact(f.stribeck_velocity) << ", offset: " << Exact(f.offset)
      << "}\n";
  }
}

// The actuator, encoder and standard_deviation sections.
void WriteInstruments(std::ostringstream& s, const Plant& plant) {
  const std::string pu = plant.PositionUnit(), fu = plant.ForceUnit();
  const Vec& lim = plant.actuator.limit;
  if (lim.allFinite() || (lim.array() < std::numeric_limits<double>::infinity()).any()) {
    std::vector<double> l(static_cast<std::size_t>(lim.size()));
    for (int i = 0; i < lim.size(); ++i) l[i] = std::isfinite(lim[i]) ? lim[i] : 1e300;
    std::vector<double> k(
        plant.actuator.force_per_amp.data(),
        plant.actuator.force_per_amp.data() + plant.actuator.force_per_amp.size());
    s << "actuator:\n  limit: " << List(l) << "  # " << fu << ", |u_i| <= limit_i\n";
    if (plant.actuator.force_per_amp_given)
      s << "  force_per_amp: " << List(k) << "  # " << fu << "/A\n";
  }
  std::vector<double> r(plant.encoder.resolution.data(),
                        plant.encoder.resolution.data() + plant.n());
  s << "encoder:\n  resolution: " << List(r) << "  # " << pu << "/count, 0 = exact\n";
  if (!plant.uncertainty.empty()) {
    s << "standard_deviation:  # 1 sigma, the unit of each parameter\n";
    for (int i = 0; i < plant.n(); ++i) {
      std::string line;
      for (std::size_t k = 0; k < plant.uncertainty.size(); ++k) {
        const ParameterUncertainty& u = plant.uncertainty[k];
        if (u.id.coordinate != i || u.id.direction < 0) continue;
        std::string value = Exact(u.std_dev);
        if (u.id.direction > 0) {
          // {positive, negative}: the other direction's entry, when there is one.
          value = "{positive: " + value;
          for (const ParameterUncertainty& w : plant.uncertainty) {
            if (w.id == ParameterId{i, u.id.kind, -1}) value += ", negative: " + Exact(w.std_dev);
          }
          value += "}";
        }
        line += (line.empty() ? "" : ", ") + plant.ParameterKey(u.id.kind) + ": " + value;
      }
      if (!line.empty()) s << "  " << plant.coordinates[i] << ": {" << line << "}\n";
    }
  }
}

}  // namespace

std::string PlantFile(const Plant& plant, const std::string& header) {
  const PlantParams<double>& p = plant.params;
  const std::string pu = plant.PositionUnit(), fu = plant.ForceUnit(), vu = plant.VelocityUnit();
  std::ostringstream s;
  s << header;
  s << "# Units: SI. Positions " << pu << ", forces " << fu << ", velocities " << vu << ".\n";
  s << "name: " << nlohmann::json(plant.name).dump() << "\n";
  s << "family: " << ToString(p.family) << "\n";
  if (p.family != PlantFamily::kQuanser2Dsfj) s << "joint: " << ToString(p.joint) << "\n";
  s << "coordinates: [";
  for (int i = 0; i < plant.n(); ++i) s << (i ? ", " : "") << plant.coordinates[i];
  s << "]\n";
  WriteMechanics(s, plant);
  WriteFriction(s, plant);
  WriteInstruments(s, plant);
  return s.str();
}

namespace {

// One side (link or motor) of a chain joint in the overlay's schema: its own viscous term, its
// friction and its encoder resolution on the coordinate (rad or m per count, gear included).
void WriteOverlaySide(std::ostringstream& s, const Plant& plant, int c, double viscous,
                      const std::string& indent) {
  const std::string pu = plant.PositionUnit(), fu = plant.ForceUnit(), vu = plant.VelocityUnit();
  s << indent << "viscous: " << Exact(viscous) << "  # " << fu << " s/" << pu << "\n";
  const DryFriction<double>& f = plant.params.friction[c];
  if (f.active()) {
    s << indent << "friction: " << FullFriction(f) << "  # " << fu << ", " << fu << ", " << vu
      << ", 1, " << fu << " s/" << pu << ", " << fu << "\n";
  }
  s << indent << "resolution: " << Exact(plant.encoder.resolution[c]) << "  # " << pu
    << "/count, 0 = exact\n";
}

// A joint's `inertial` override (urdf_plant.cpp's schema) when the link's own body (without the
// payload) differs from the URDF's, by more than a relative 1e-12 (AddPointMass' rounding):
// mass, centre of mass and the inertia about it, all written so that the overlay loads as the
// plant.
void WriteInertialOverride(std::ostringstream& s, const ChainPlantParams<double>& c, int j,
                           const ChainBody<double>& urdf) {
  const ChainBody<double> b = OwnBody(c, j);
  const auto differs = [](double x, double y, double scale) {
    return std::abs(x - y) > 1e-12 * std::max({std::abs(x), std::abs(y), scale});
  };
  bool changed = differs(b.mass, urdf.mass, 0.0);
  const double length = std::max(1e-300, urdf.com.norm());
  const double moment = std::max(1e-300, urdf.inertia.cwiseAbs().maxCoeff());
  for (int r = 0; r < 3; ++r) {
    changed = changed || differs(b.com[r], urdf.com[r], length);
    for (int k = 0; k < 3; ++k)
      changed = changed || differs(b.inertia(r, k), urdf.inertia(r, k), moment);
  }
  if (!changed) return;
  const Eigen::Matrix3d& I = b.inertia;
  s << "    inertial: {mass: " << Exact(b.mass) << ", com: " << List({b.com[0], b.com[1], b.com[2]})
    << ", inertia: {ixx: " << Exact(I(0, 0)) << ", ixy: " << Exact(I(0, 1))
    << ", ixz: " << Exact(I(0, 2)) << ", iyy: " << Exact(I(1, 1)) << ", iyz: " << Exact(I(1, 2))
    << ", izz: " << Exact(I(2, 2))
    << "}}  # kg, m (the link's frame), kg m^2 (about the centre "
       "of mass); the URDF's mass "
    << Exact(urdf.mass) << " kg\n";
}

// The identified chain as a URDF overlay (docs/robots.md): the URDF named by its path relative
// to the output's folder (never rewritten), the drives, viscous terms (D split back into the
// link's, the motor's and the spring's), friction, actuators, encoders, the payload and the links'
// inertial overrides (WriteInertialOverride). Gear
// ratios are written as 1 with the link-side motor inertia B = N^2 J_m, and encoders as
// resolutions on the coordinate: the same dynamics and readings (the overlay's gear ratio is not
// kept in the plant).
std::string OverlayFile(const Plant& plant, const std::string& urdf, const UrdfChain& urdf_chain,
                        const std::string& header) {
  const PlantParams<double>& p = plant.params;
  const ChainPlantParams<double>& c = p.chain;
  const std::string pu = plant.PositionUnit(), fu = plant.ForceUnit();
  const bool prismatic = pu == "m";
  std::ostringstream s;
  s << header;
  s << "# Units: SI. Positions " << pu << ", forces " << fu << ", velocities "
    << plant.VelocityUnit() << ", inertias " << (prismatic ? "kg" : "kg m^2")
    << ", masses kg, lengths m.\n";
  s << "name: " << nlohmann::json(plant.name).dump() << "\n";
  s << "urdf: " << nlohmann::json(urdf).dump() << "  # relative to this file\n";
  const Eigen::Vector3d& g = c.chain.gravity;
  s << "gravity: " << List({g[0], g[1], g[2]}) << "  # m/s^2, the URDF's base frame\n";
  if (c.payload_mass > 0.0) {
    s << "payload: {mass: " << Exact(c.payload_mass)
      << ", com: " << List({c.payload_com[0], c.payload_com[1], c.payload_com[2]})
      << "}  # kg, m in the last link's frame\n";
  }
  s << "joints:\n";
  const std::string inertia_unit = prismatic ? "kg" : "kg m^2";
  for (int j = 0; j < c.joints(); ++j) {
    const ChainJointDrive<double>& d = c.drives[j];
    const int li = c.LinkIndex(j), ai = c.ActuatedIndex(j);
    s << "  " << c.chain.bodies[j].joint << ":\n";
    double ds = 0.0;
    if (d.flexible) {
      ds = -p.damping(li, ai);
      s << "    flexible: {motor_inertia: " << Exact(d.motor_inertia) << ", gear_ratio: 1"
        << ", stiffness: " << Exact(d.stiffness) << ", damping: " << Exact(ds) << "}  # "
        << inertia_unit << " (link side), 1, " << fu << "/" << pu << ", " << fu << " s/" << pu
        << "\n";
    } else {
      s << "    rigid: {motor_inertia: " << Exact(d.motor_inertia) << ", gear_ratio: 1}  # "
        << inertia_unit << " (link side), 1\n";
    }
    WriteInertialOverride(s, c, j, urdf_chain.chain.bodies[static_cast<std::size_t>(j)]);
    s << "    link:\n";
    WriteOverlaySide(s, plant, li, p.damping(li, li) - ds, "      ");
    if (d.flexible) {
      s << "    motor:\n";
      WriteOverlaySide(s, plant, ai, p.damping(ai, ai) - ds, "      ");
    }
    const int a = ai - plant.l();
    s << "    actuator: {";
    if (std::isfinite(plant.actuator.limit[a]))
      s << "limit: " << Exact(plant.actuator.limit[a]) << ", ";
    s << "unit: " << fu;
    if (plant.actuator.force_per_amp_given)
      s << ", force_per_amp: " << Exact(plant.actuator.force_per_amp[a]);
    s << "}  # " << fu << (plant.actuator.force_per_amp_given ? ", " + fu + "/A" : "") << "\n";
  }
  return s.str();
}

}  // namespace

std::string IdentifiedPlantFile(const IdentifySetup& setup, const IdentifyResult& res,
                                const std::string& output_path) {
  const IdentifyConfig& cfg = setup.config;
  std::ostringstream h;
  h << "# Identified by pbtune identify (" << ToString(cfg.method) << ") on " << detail::Today()
    << ".\n";
  h << "# Config: " << detail::PathFromFile(setup.path, output_path) << "; nominal plant: "
    << (setup.PlantInline() ? "inline in the config (sha256 " + setup.plant_sha256 + ")"
                            : detail::PathFromFile(setup.plant_path, output_path))
    << ".\n";
  h << "# Estimates (1 sigma):\n";
  for (std::size_t j = 0; j < res.free.size(); ++j) {
    h << "#   " << cfg.plant.ParameterName(res.free[j].id) << " = " << G(res.estimate[j], 6)
      << " +- " << G(res.std_dev[j], 3) << " " << cfg.plant.ParameterUnit(res.free[j].id) << "\n";
  }
  h << "# Condition number " << G(res.condition, 3) << "; fits (relative error, RMS):\n";
  for (const LogFit& f : res.fits) {
    h << "#   " << (f.validation ? "validation " : "estimation ")
      << detail::PathFromFile(f.file, output_path) << ": " << G(f.relative_error, 3) << " %, "
      << G(f.rms, 3) << " " << f.unit << " (" << f.quantity << ")\n";
  }
  if (res.plant.params.family == PlantFamily::kChain) {
    // The standard deviations of a chain's estimates are the header's (1 sigma, above): an
    // overlay has no standard_deviation section.
    const std::vector<std::string> files = PlantFiles(setup.plant_path);
    const std::string urdf = files.size() > 1 ? files[1] : setup.plant_path;
    return OverlayFile(res.plant, detail::PathFromFile(urdf, output_path), LoadUrdfChain(urdf),
                       h.str());
  }
  return PlantFile(res.plant, h.str());
}

}  // namespace pbtune
