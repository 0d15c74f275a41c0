#include "pbtune/io/simulate_output.hpp"

#include "format_internal.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pbtune/error.hpp"
#include "pbtune/io/files.hpp"

namespace pbtune {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string StateUnit(const Plant& plant, const Controller& c, int i) {
  if (c.type == ControllerType::kPid && i < c.m()) return std::string(plant.PositionUnit()) + " s";
  return plant.PositionUnit();
}

json Optional(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }

json VecJson(const Vec& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace

std::string TrajectoryCsv(const Plant& plant, const Controller& controller, const Trajectory& tr) {
  std::ostringstream s;
  const std::string pu = plant.PositionUnit(), vu = plant.VelocityUnit(), fu = plant.ForceUnit();
  s << "t[s]";
  for (const auto& c : plant.coordinates) s << ",q_" << c << "[" << pu << "]";
  for (const auto& c : plant.coordinates) s << ",v_" << c << "[" << vu << "]";
  for (int j = 0; j < tr.m; ++j) s << ",u_" << plant.coordinates[plant.l() + j] << "[" << fu << "]";
  for (int j = 0; j < tr.nc; ++j)
    s << ",xc" << j + 1 << "[" << StateUnit(plant, controller, j) << "]";
  if (tr.has_energy) s << ",H_d[J]";
  for (const auto& c : plant.coordinates) s << ",y_" << c << "[" << pu << "]";
  s << "\n";
  char buf[32];
  auto put = [&](double x) {
    std::snprintf(buf, sizeof buf, ",%.9g", x);
    s << buf;
  };
  for (std::size_t k = 0; k < tr.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", tr.t[k]);
    s << buf;
    for (int i = 0; i < tr.n; ++i) put(tr.q[k * tr.n + i]);
    for (int i = 0; i < tr.n; ++i) put(tr.v[k * tr.n + i]);
    for (int j = 0; j < tr.m; ++j) put(tr.u[k * tr.m + j]);
    for (int j = 0; j < tr.nc; ++j) put(tr.xc[k * tr.nc + j]);
    if (tr.has_energy) put(tr.Hd[k]);
    for (int i = 0; i < tr.n; ++i) {
      const double r = plant.encoder.resolution[i], q = tr.q[k * tr.n + i];
      put(r > 0.0 ? r * std::round(q / r) : q);
    }
    s << "\n";
  }
  return s.str();
}

std::string FirstNonFinite(const Plant& plant, const Trajectory& tr) {
  for (std::size_t k = 0; k < tr.size(); ++k) {
    std::ostringstream at;
    auto bad = [&](const std::string& what, double x) {
      at << what << " at t = " << tr.t[k] << " s is " << x;
      return at.str();
    };
    if (!std::isfinite(tr.t[k])) return bad("t", tr.t[k]);
    for (int i = 0; i < tr.n; ++i) {
      if (!std::isfinite(tr.q[k * tr.n + i]))
        return bad("q_" + plant.coordinates[i], tr.q[k * tr.n + i]);
      if (!std::isfinite(tr.v[k * tr.n + i]))
        return bad("v_" + plant.coordinates[i], tr.v[k * tr.n + i]);
    }
    for (int j = 0; j < tr.m; ++j) {
      if (!std::isfinite(tr.u[k * tr.m + j]))
        return bad("u_" + std::to_string(j + 1), tr.u[k * tr.m + j]);
    }
    for (int j = 0; j < tr.nc; ++j) {
      if (!std::isfinite(tr.xc[k * tr.nc + j]))
        return bad("xc" + std::to_string(j + 1), tr.xc[k * tr.nc + j]);
    }
    if (tr.has_energy && !std::isfinite(tr.Hd[k])) return bad("H_d", tr.Hd[k]);
  }
  return "";
}

json MetricsJson(const Plant& plant, const Metrics& m) {
  const std::string pu = plant.PositionUnit();
  const bool rad = pu == "rad";
  const std::string sfx = rad ? "_rad" : "_m";
  json coords = json::array();
  for (const auto& c : m.coordinates) {
    coords.push_back({{"name", c.name},
                      {"target" + sfx, c.target},
                      {"step_size" + sfx, c.step_size},
                      {"steady_state_error" + sfx, c.steady_state_error},
                      {"peak_error" + sfx, c.peak_error},
                      {"iae" + sfx + "_s", c.iae},
                      {"overshoot_percent", Optional(c.overshoot)},
                      {"settling_time_s", Optional(c.settling_time)}});
  }
  json inputs = json::array();
  for (const auto& in : m.inputs) {
    inputs.push_back(
        {{"name", in.name},
         {rad ? "peak_Nm" : "peak_N", in.peak},
         {"peak_over_limit", Optional(in.peak_ratio)},
         {"saturation_fraction", in.saturation_fraction},
         {rad ? "final_variation_Nm_per_s" : "final_variation_N_per_s", in.final_variation}});
  }
  json out = {{"coordinates", coords}, {"inputs", inputs}, {"actuator_work_J", m.actuator_work}};
  if (m.has_energy) {
    out["energy"] = {{"H_d_initial_J", m.energy_initial},
                     {"H_d_final_J", m.energy_final},
                     {"H_d_max_increase_J", m.energy_max_increase}};
  } else {
    out["energy"] = nullptr;
  }
  return out;
}

json ControllerJson(const Controller& c) {
  json j = {{"type", ToString(c.type)}};
  if (c.gravity_compensation) j["gravity_compensation"] = true;
  if (c.type == ControllerType::kPid) {
    j["G_P_Nm_per_rad"] = VecJson(c.G_P);
    j["G_D_Nms_per_rad"] = VecJson(c.G_D);
    j["G_I_Nm_per_rad_s"] = VecJson(c.G_I);
    j["derivative_cutoff_rad_per_s"] = VecJson(c.derivative_cutoff);
    j["anti_windup"] = ToString(c.anti_windup);
    return j;
  }
  const LagShape s = ShapeFromGains(c.lag);
  j["K_Nm_per_rad"] = VecJson(s.K);
  j["T_s"] = VecJson(s.T);
  j["alpha"] = VecJson(s.alpha);
  j["K_P_Nm_per_rad"] = VecJson(c.lag.K_P);
  j["K_I_Nm_per_rad"] = VecJson(c.lag.K_I);
  j["R_c_rad_per_Nms"] = VecJson(c.lag.R_c);
  if (c.type == ControllerType::kSaturatedLag) {
    j["alpha_1"] = VecJson(c.alpha_1);
    j["alpha_2"] = VecJson(c.alpha_2);
    j["beta_1_per_rad"] = VecJson(c.beta_1);
    j["beta_2_per_rad"] = VecJson(c.beta_2);
    j["input_bound_Nm"] = VecJson(c.SaturationBound());
  }
  return j;
}

namespace {
std::string Fmt(double x, int precision = 4) { return detail::Num(x, precision); }
std::string Fmt(const std::optional<double>& x, int prec = 4) { return x ? Fmt(*x, prec) : "-"; }
std::string Row(const Vec& v) {
  std::string s;
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Fmt(v[i], 5);
  return "(" + s + ")";
}
}  // namespace

std::string ControllerSummary(const Plant& plant, const Controller& c) {
  std::ostringstream s;
  const std::string fu = plant.ForceUnit(), pu = plant.PositionUnit();
  s << "controller " << ToString(c.type)
    << (c.gravity_compensation ? " with gravity compensation u* = grad_{q_a} V(q*)" : "") << "\n";
  if (c.type == ControllerType::kPid) {
    s << "  G_P = " << Row(c.G_P) << " " << fu << "/" << pu << ", G_D = " << Row(c.G_D) << " " << fu
      << " s/" << pu << ", G_I = " << Row(c.G_I) << " " << fu << "/(" << pu << " s)\n"
      << "  derivative cut-off " << Row(c.derivative_cutoff) << " rad/s, anti-windup "
      << ToString(c.anti_windup) << "\n";
    return s.str();
  }
  const LagShape sh = ShapeFromGains(c.lag);
  s << "  K = " << Row(sh.K) << " " << fu << "/" << pu << ", T = " << Row(sh.T)
    << " s, alpha = " << Row(sh.alpha) << "\n"
    << "  K_P = " << Row(c.lag.K_P) << ", K_I = " << Row(c.lag.K_I) << " " << fu << "/" << pu
    << ", R_c = " << Row(c.lag.R_c) << " " << pu << "/(" << fu << " s)\n";
  if (c.type == ControllerType::kSaturatedLag) {
    s << "  alpha_1 = " << Row(c.alpha_1) << ", alpha_2 = " << Row(c.alpha_2)
      << ", beta_1 = " << Row(c.beta_1) << ", beta_2 = " << Row(c.beta_2) << " 1/" << pu << "\n"
      << "  input bound (32) K_P alpha_1 + K_I alpha_2 = " << Row(c.SaturationBound()) << " " << fu
      << "\n";
  }
  return s.str();
}

std::string MetricsTable(const Plant& plant, const Scenario& sc, const Metrics& m) {
  std::ostringstream s;
  const std::string pu = plant.PositionUnit();
  s << "scenario " << sc.name << " (" << ToString(sc.type) << ", " << sc.duration << " s)\n";
  s << std::left << std::setw(10) << "coord" << std::right << std::setw(10) << "target"
    << std::setw(12) << "e_ss" << std::setw(12) << "overshoot" << std::setw(11) << "settling"
    << std::setw(11) << "IAE"
    << "\n";
  s << std::left << std::setw(10) << "" << std::right << std::setw(10) << "[" + pu + "]"
    << std::setw(12) << "[" + pu + "]" << std::setw(12) << "[%]" << std::setw(11) << "[s]"
    << std::setw(11) << "[" + pu + " s]"
    << "\n";
  for (const auto& c : m.coordinates) {
    s << std::left << std::setw(10) << c.name << std::right << std::setw(10) << Fmt(c.target)
      << std::setw(12) << Fmt(c.steady_state_error, 3) << std::setw(12) << Fmt(c.overshoot, 3)
      << std::setw(11)
      << (c.settling_time      ? Fmt(c.settling_time, 3)
          : c.step_size > 1e-9 ? ">end"
                               : "-")
      << std::setw(11) << Fmt(c.iae, 3) << "\n";
  }
  s << std::left << std::setw(10) << "input" << std::right << std::setw(14) << "peak |u|"
    << std::setw(14) << "peak/limit" << std::setw(14) << "at limit"
    << "\n";
  for (const auto& in : m.inputs) {
    s << std::left << std::setw(10) << in.name << std::right << std::setw(14)
      << Fmt(in.peak) + " " + plant.ForceUnit() << std::setw(14) << Fmt(in.peak_ratio, 3)
      << std::setw(13) << Fmt(100.0 * in.saturation_fraction, 3) << "%\n";
  }
  if (m.has_energy) {
    s << "H_d: " << Fmt(m.energy_initial) << " J -> " << Fmt(m.energy_final)
      << " J, largest increase " << Fmt(m.energy_max_increase, 3) << " J\n";
  }
  s << "actuator work " << Fmt(m.actuator_work) << " J\n";
  return s.str();
}

}  // namespace pbtune
