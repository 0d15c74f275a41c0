// The report, JSON and plant file of a friction map fit.
#include "pbtune/io/friction_map_output.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/io/identify_output.hpp"

namespace pbtune {
namespace {

std::string G(double x, int precision = 4) { return detail::Num(x, precision); }

const char* DirectionName(int d) { return d > 0 ? "positive" : (d < 0 ? "negative" : "both"); }

double Relative(double sd, double value) {
  return value != 0.0 ? 100.0 * sd / std::abs(value) : std::numeric_limits<double>::infinity();
}

// The parameter column: as wide as the longest name, at least 30.
int NameWidth(const Plant& plant, const FrictionMapResult& res) {
  std::size_t width = 30;
  for (const FrictionMapFit& fit : res.fits) {
    for (const FrictionMapParameter& p : fit.parameters)
      width = std::max(width, FrictionMapParameterName(plant, p).size() + 2);
  }
  return static_cast<int>(width);
}

void ParameterRows(std::ostringstream& s, const Plant& plant, const FrictionMapFit& fit,
                   int width) {
  for (const FrictionMapParameter& p : fit.parameters) {
    s << std::left << std::setw(width) << FrictionMapParameterName(plant, p) << std::setw(12)
      << plant.ParameterUnit(p.free.id) << std::right << std::setw(12) << G(p.free.initial)
      << std::setw(14) << G(p.estimate, 6) << std::setw(12) << G(p.std_dev, 3) << std::setw(10)
      << G(Relative(p.std_dev, p.estimate), 3) << "  [" << G(p.free.lower) << ", "
      << G(p.free.upper) << "]\n";
  }
}

void PointRows(std::ostringstream& s, const FrictionMapResult& res, int c,
               const std::vector<FrictionPoint>& points) {
  const Plant& plant = res.plant;
  const std::string vu = plant.VelocityUnit(), fu = plant.ForceUnit();
  s << "  " << std::right << std::setw(14) << ("velocity[" + vu + "]") << std::setw(14)
    << ("friction[" + fu + "]") << std::setw(14) << ("model[" + fu + "]") << "  source\n";
  for (const FrictionPoint& p : points) {
    s << "  " << std::setw(14) << G(p.velocity, 5) << std::setw(14) << G(p.friction, 5)
      << std::setw(14) << G(SteadyFrictionForce(plant, c, p.velocity), 5) << "  " << p.label
      << "\n";
  }
}

}  // namespace

std::string FrictionMapReport(const IdentifySetup& setup,
                              const std::vector<std::vector<FrictionPoint>>& points,
                              const FrictionMapResult& res) {
  const Plant& plant = setup.config.plant;
  const FrictionMapOptions& o = setup.map.options;
  std::ostringstream s;
  const int width = NameWidth(plant, res);
  s << std::left << std::setw(width) << "parameter" << std::setw(12) << "unit" << std::right
    << std::setw(12) << "initial" << std::setw(14) << "estimate" << std::setw(12) << "std dev"
    << std::setw(10) << "rel[%]"
    << "  bounds\n";
  for (const FrictionMapFit& fit : res.fits) ParameterRows(s, plant, fit, width);
  for (const FrictionMapFit& fit : res.fits) {
    const std::string& coord = plant.coordinates[static_cast<std::size_t>(fit.coordinate)];
    s << "\n"
      << coord << ": " << fit.points << " points (" << fit.positive << " positive, " << fit.negative
      << " negative velocity), residual RMS " << G(fit.rms, 4) << " " << plant.ForceUnit()
      << ", s^2 = " << G(fit.sigma2, 4) << " (" << plant.ForceUnit() << ")^2, condition number "
      << G(fit.condition, 3) << " (scaled, limit " << G(o.identifiability.max_condition, 3) << "), "
      << fit.iterations << " iterations: " << fit.termination << "\n";
    PointRows(s, res, fit.coordinate, points[static_cast<std::size_t>(fit.coordinate)]);
  }
  s << "settings (resolved): per_direction " << (o.per_direction ? "true" : "false")
    << ", max_iterations " << o.max_iterations << ", plant " << setup.PlantProvenance();
  if (setup.PlantInline()) s << " (config sha256 " << setup.plant_sha256 << ")";
  s << "\nstatus: " << (res.usable() ? "usable" : "not usable") << ": " << res.message << "\n";
  for (const std::string& w : res.warnings) s << "warning: " << w << "\n";
  for (const std::string& note : res.notes) s << "note: " << note << "\n";
  return s.str();
}

nlohmann::json FrictionMapJson(const IdentifySetup& setup,
                               const std::vector<std::vector<FrictionPoint>>& points,
                               const FrictionMapResult& res) {
  const Plant& plant = setup.config.plant;
  const FrictionMapOptions& o = setup.map.options;
  nlohmann::json j;
  j["config"] = setup.path;
  j["plant"] = setup.PlantProvenance();
  if (setup.PlantInline()) j["config_sha256"] = setup.plant_sha256;
  j["method"] = "friction_map";
  j["options"] = {{"per_direction", o.per_direction},
                  {"max_iterations", o.max_iterations},
                  {"max_condition", o.identifiability.max_condition},
                  {"max_relative_std", o.identifiability.max_relative_std},
                  {"function_tolerance", o.solver.function_tolerance},
                  {"parameter_tolerance", o.solver.parameter_tolerance},
                  {"gradient_tolerance", o.solver.gradient_tolerance}};
  nlohmann::json coords = nlohmann::json::array();
  for (const FrictionMapFit& fit : res.fits) {
    nlohmann::json params = nlohmann::json::array();
    for (const FrictionMapParameter& p : fit.parameters) {
      params.push_back({{"name", plant.ParameterName(p.free.id)},
                        {"direction", DirectionName(p.direction)},
                        {"unit", plant.ParameterUnit(p.free.id)},
                        {"initial", p.free.initial},
                        {"lower", p.free.lower},
                        {"upper", p.free.upper},
                        {"estimate", p.estimate},
                        {"std_dev", p.std_dev}});
    }
    nlohmann::json corr = nlohmann::json::array();
    for (int r = 0; r < fit.correlation.rows(); ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (int c = 0; c < fit.correlation.cols(); ++c) row.push_back(fit.correlation(r, c));
      corr.push_back(row);
    }
    nlohmann::json pts = nlohmann::json::array();
    for (const FrictionPoint& p : points[static_cast<std::size_t>(fit.coordinate)]) {
      pts.push_back({{"velocity", p.velocity},
                     {"friction", p.friction},
                     {"model", SteadyFrictionForce(res.plant, fit.coordinate, p.velocity)},
                     {"source", p.label}});
    }
    coords.push_back({{"coordinate", plant.coordinates[static_cast<std::size_t>(fit.coordinate)]},
                      {"velocity_unit", plant.VelocityUnit()},
                      {"friction_unit", plant.ForceUnit()},
                      {"points", fit.points},
                      {"positive", fit.positive},
                      {"negative", fit.negative},
                      {"parameters", params},
                      {"correlation", corr},
                      {"residual_rms", fit.rms},
                      {"residual_variance", fit.sigma2},
                      {"condition_number", fit.condition},
                      {"iterations", fit.iterations},
                      {"converged", fit.converged},
                      {"termination", fit.termination},
                      {"map", pts}});
  }
  j["coordinates"] = coords;
  j["status"] = res.usable() ? "converged" : "not_converged";
  j["usable"] = res.usable();
  j["message"] = res.message;
  j["warnings"] = res.warnings;
  j["notes"] = res.notes;
  return j;
}

std::string FrictionMapPlantFile(const IdentifySetup& setup, const FrictionMapResult& res,
                                 const std::string& output_path) {
  const Plant& plant = setup.config.plant;
  std::ostringstream h;
  h << "# Identified by pbtune identify (friction_map) on " << detail::Today() << ".\n";
  h << "# Config: " << detail::PathFromFile(setup.path, output_path) << "; nominal plant: "
    << (setup.PlantInline() ? "inline in the config (sha256 " + setup.plant_sha256 + ")"
                            : detail::PathFromFile(setup.plant_path, output_path))
    << ".\n";
  h << "# Estimates (1 sigma; levels per direction have theirs here only):\n";
  for (const FrictionMapFit& fit : res.fits) {
    for (const FrictionMapParameter& p : fit.parameters) {
      h << "#   " << FrictionMapParameterName(plant, p) << " = " << G(p.estimate, 6) << " +- "
        << G(p.std_dev, 3) << " " << plant.ParameterUnit(p.free.id) << "\n";
    }
  }
  return PlantFile(res.plant, h.str());
}

}  // namespace pbtune
