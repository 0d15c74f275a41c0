#include "pbtune/io/analyze_output.hpp"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace pbtune {

namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

std::string Fmt(double x, int precision = 5) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

// A table with right-aligned columns; the header row holds the units.
class Table {
 public:
  explicit Table(std::vector<std::string> header) { rows_.push_back(std::move(header)); }
  void Add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string Text() const {
    std::vector<std::size_t> w(rows_[0].size(), 0);
    for (const auto& r : rows_)
      for (std::size_t c = 0; c < r.size(); ++c) w[c] = std::max(w[c], r[c].size());
    std::ostringstream s;
    for (const auto& r : rows_) {
      for (std::size_t c = 0; c < r.size(); ++c) {
        s << (c ? "  " : "  ") << (c == 0 ? std::left : std::right)
          << std::setw(static_cast<int>(w[c])) << r[c];
      }
      s << "\n";
    }
    return s.str();
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

std::string GainUnit(const Plant& p) { return std::string(p.ForceUnit()) + "/" + p.PositionUnit(); }

json Finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json ModesJson(const std::vector<Mode>& modes, bool sampled) {
  json out = json::array();
  for (const Mode& m : modes) {
    json j = {{"s_real", Finite(m.s.real())},
              {"s_imag", Finite(m.s.imag())},
              {"natural_frequency", Finite(m.natural_frequency)},
              {"damping_ratio", Finite(m.damping)}};
    if (sampled) j["z_real"] = m.z.real(), j["z_imag"] = m.z.imag(), j["z_abs"] = std::abs(m.z);
    out.push_back(j);
  }
  return out;
}

void ModesTable(std::ostringstream& s, const std::vector<Mode>& modes, bool sampled) {
  std::vector<std::string> head = {"mode", "Re s [1/s]", "Im s [rad/s]", "w_n [rad/s]", "zeta [1]"};
  if (sampled) head.push_back("|z| [1]");
  Table t(head);
  int k = 0;
  for (const Mode& m : modes) {
    if (m.s.imag() < 0.0) continue;  // one line per conjugate pair
    std::vector<std::string> r = {std::to_string(++k) + (m.s.imag() > 0.0 ? " (pair)" : ""),
                                  Fmt(m.s.real()), Fmt(m.s.imag()), Fmt(m.natural_frequency),
                                  Fmt(m.damping, 4)};
    if (sampled) r.push_back(Fmt(std::abs(m.z), 10));
    t.Add(r);
  }
  s << t.Text();
}

void MarginsTable(std::ostringstream& s, const std::vector<LoopMargins>& loops, bool sampled) {
  std::vector<std::string> head = {"input", "gain crossover [rad/s]", "phase margin [deg]",
                                   "delay margin [s]"};
  if (sampled) head.push_back("delay margin [samples]");
  head.push_back("phase crossover [rad/s]");
  head.push_back("gain margin [dB]");
  Table m(head);
  for (const LoopMargins& l : loops) {
    std::vector<std::string> r = {l.joint, l.has_gain_crossover ? Fmt(l.gain_crossover) : "none",
                                  l.has_gain_crossover ? Fmt(l.phase_margin * kDeg, 4) : "inf",
                                  l.has_gain_crossover ? Fmt(l.delay_margin, 4) : "inf"};
    if (sampled) r.push_back(l.has_gain_crossover ? Fmt(l.delay_margin_samples, 4) : "inf");
    r.push_back(l.has_phase_crossover ? Fmt(l.phase_crossover) : "none");
    r.push_back(l.has_phase_crossover ? Fmt(20.0 * std::log10(l.gain_margin), 4) : "inf");
    m.Add(r);
  }
  s << m.Text();
}

json LoopsJson(const std::vector<LoopMargins>& loops, bool sampled) {
  json out = json::array();
  for (const LoopMargins& l : loops) {
    json j = {{"input", l.joint},
              {"gain_crossovers", l.gain_crossovers},
              {"phase_crossovers", l.phase_crossovers}};
    if (l.has_gain_crossover) {
      j["gain_crossover"] = l.gain_crossover, j["phase_margin"] = l.phase_margin,
      j["delay_margin"] = l.delay_margin;
      if (sampled) j["delay_margin_samples"] = l.delay_margin_samples;
    } else {
      j["gain_crossover"] = j["phase_margin"] = j["delay_margin"] = nullptr;
      if (sampled) j["delay_margin_samples"] = nullptr;
      j["note_phase_margin"] =
          "|L| never crosses 1 on the grid: phase and delay margins are infinite";
    }
    if (l.has_phase_crossover) {
      j["phase_crossover"] = l.phase_crossover, j["gain_margin"] = l.gain_margin;
      j["gain_margin_dB"] = 20.0 * std::log10(l.gain_margin);
    } else {
      j["phase_crossover"] = j["gain_margin"] = j["gain_margin_dB"] = nullptr;
      j["note_gain_margin"] =
          "the phase never crosses -180 deg on the grid: the gain margin is infinite";
    }
    json re = json::array(), im = json::array();
    for (const auto& z : l.response) re.push_back(z.real()), im.push_back(z.imag());
    j["omega"] = l.omega, j["loop_response_real"] = re, j["loop_response_imag"] = im;
    out.push_back(j);
  }
  return out;
}

}  // namespace

std::string AnalysisTable(const Plant& plant, const Controller& c, const Analysis& a) {
  std::ostringstream s;
  const std::string gu = GainUnit(plant);
  s << "compensator per joint, U = -G(s) E ("
    << (c.type == ControllerType::kPid ? "PID as linearised" : "(24)")
    << "); phi_m = -asin((alpha-1)/(alpha+1)) at w_m = 1/(T sqrt(alpha))\n";
  Table t({"joint", "law", "K [" + gu + "]", "T [s]", "alpha [1]", "HF gain [" + gu + "]",
           "1/T [rad/s]", "1/(alpha T) [rad/s]", "w_m [rad/s]", "phi_m [deg]",
           "|G(j w_m)| [" + gu + "]"});
  for (const CompensatorBode& b : a.bode) {
    if (!b.has_features) {
      t.Add({b.joint, b.law, "-", "-", "-", "-", "-", "-", "-", "-", "-"});
      continue;
    }
    const LagFeatures& f = b.features;
    t.Add({b.joint, b.law, Fmt(f.K), Fmt(f.T), Fmt(f.alpha, 8), Fmt(f.hf_gain),
           Fmt(f.zero_frequency), Fmt(f.pole_frequency), Fmt(f.max_lag_frequency),
           Fmt(f.max_lag * kDeg, 4), Fmt(f.gain_at_max_lag)});
  }
  s << t.Text();
  s << "\nclosed-loop modes linearised at q* = (";
  for (int i = 0; i < a.q_star.size(); ++i) s << (i ? ", " : "") << Fmt(a.q_star[i]);
  s << ") " << plant.PositionUnit() << ", no dry friction, continuous loop:\n";
  ModesTable(s, a.continuous, false);
  s << "\nsampled at " << Fmt(a.sample_rate) << " Hz (zero-order hold; s = ln(z) f_s):\n";
  ModesTable(s, a.sampled, true);
  s << "\nloop broken at each actuator input, the others closed (continuous loop):\n";
  MarginsTable(s, a.loops, false);
  s << "\nsampled loop at " << Fmt(a.sample_rate)
    << " Hz (zero-order hold, the exact discrete law), on the unit circle up to Nyquist "
    << Fmt(kPi * a.sample_rate) << " rad/s:\n";
  MarginsTable(s, a.sampled_loops, true);
  return s.str();
}

json AnalysisJson(const Plant& plant, const Controller& c, const Analysis& a) {
  const std::string gu = GainUnit(plant);
  json units = {{"omega", "rad/s"},
                {"frequency", "rad/s"},
                {"magnitude", gu},
                {"magnitude_dB", "dB re 1 " + gu},
                {"phase", "rad"},
                {"K", gu},
                {"dc_gain", gu},
                {"hf_gain", gu},
                {"gain_at_max_lag", gu},
                {"T", "s"},
                {"alpha", "1"},
                {"max_lag", "rad"},
                {"q_star", plant.PositionUnit()},
                {"s_real", "1/s"},
                {"s_imag", "rad/s"},
                {"natural_frequency", "rad/s"},
                {"damping_ratio", "1"},
                {"z", "1"},
                {"sample_rate", "Hz"},
                {"phase_margin", "rad"},
                {"delay_margin", "s"},
                {"delay_margin_samples", "samples (1/sample_rate)"},
                {"gain_margin", "1 (ratio)"},
                {"gain_margin_dB", "dB"},
                {"loop_response", "1 (real, imag)"}};
  json comp = json::array();
  for (const CompensatorBode& b : a.bode) {
    json j = {{"joint", b.joint}, {"law", b.law}};
    if (b.has_features) {
      const LagFeatures& f = b.features;
      j["K"] = f.K, j["T"] = f.T, j["alpha"] = f.alpha, j["dc_gain"] = f.dc_gain,
      j["hf_gain"] = f.hf_gain;
      j["zero_frequency"] = f.zero_frequency, j["pole_frequency"] = f.pole_frequency;
      j["max_lag_frequency"] = f.max_lag_frequency, j["max_lag"] = f.max_lag;
      j["gain_at_max_lag"] = f.gain_at_max_lag;
    }
    j["omega"] = b.omega, j["magnitude"] = b.magnitude, j["magnitude_dB"] = b.magnitude_db,
    j["phase"] = b.phase;
    comp.push_back(j);
  }
  return {
      {"units", units},
      {"controller", ToString(c.type)},
      {"q_star", std::vector<double>(a.q_star.data(), a.q_star.data() + a.q_star.size())},
      {"sample_rate", a.sample_rate},
      {"compensator", comp},
      {"modes",
       {{"continuous", ModesJson(a.continuous, false)}, {"sampled", ModesJson(a.sampled, true)}}},
      {"margins_loop",
       "L_j = -(controller output j)/(input j) with the other inputs closed; loops: the "
       "continuous loop at s = j omega; sampled_loops: the zero-order-hold loop at sample_rate "
       "at z = exp(j omega / sample_rate), 0 < omega <= pi sample_rate (Nyquist)"},
      {"loops", LoopsJson(a.loops, false)},
      {"sampled_loops", LoopsJson(a.sampled_loops, true)}};
}

}  // namespace pbtune
