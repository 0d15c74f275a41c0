#include "pbtune/export/export.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "export_text.hpp"
#include "format_internal.hpp"
#include "pbtune/control/compensation.hpp"
#include "pbtune/error.hpp"

namespace pbtune {

using namespace export_detail;
using detail::Exact;

// ---------------------------------------------------------------------------------------------
// MATLAB

namespace {

std::string MatlabColumn(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "; " : "") + MatlabNum(v[i]);
  return s + "]";
}

// A dense matrix, rows separated by ';'.
std::string MatlabMatrix(const std::vector<std::vector<double>>& a) {
  std::string s = "[";
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (r) s += "; ";
    for (std::size_t c = 0; c < a[r].size(); ++c) s += (c ? ", " : "") + MatlabNum(a[r][c]);
  }
  return s + "]";
}

using Matrix = std::vector<std::vector<double>>;

Matrix Zeros(int rows, int cols) { return Matrix(rows, std::vector<double>(cols, 0.0)); }

// x_k+1 = Ad x_k + Bd e_k, v_k = Cd x_k + Dd e_k (u = clamp(u* + v)), and what they are.
struct StateSpace {
  Matrix Ad, Bd, Cd, Dd;
  std::string which;
};

StateSpace PidStateSpace(const DiscreteLaw& law) {
  const int m = law.m();
  StateSpace d{Zeros(2 * m, 2 * m), Zeros(2 * m, m), Zeros(m, 2 * m), Zeros(m, m), ""};
  // Unsaturated, the RK4 map of the filter is R(z)^substeps, R(z) = 1 + z + z^2/2 + z^3/6 +
  // z^4/24, z = -w_c dt/substeps; the integral is exact either way.
  for (int i = 0; i < m; ++i) {
    double a = law.decay[i];
    if (law.anti_windup != AntiWindup::kNone) {
      const double z = -law.derivative_cutoff[i] * law.dt / law.rk4_substeps;
      const double r = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
      a = std::pow(r, law.rk4_substeps);
    }
    const double wc = law.derivative_cutoff[i];
    d.Ad[i][i] = 1.0;
    d.Ad[m + i][m + i] = a;
    d.Bd[i][i] = law.dt;
    d.Bd[m + i][i] = 1.0 - a;
    d.Cd[i][i] = -law.G_I[i];
    d.Cd[i][m + i] = law.G_D[i] * wc;
    d.Dd[i][i] = -(law.G_P[i] + law.G_D[i] * wc);
  }
  d.which = law.anti_windup == AntiWindup::kNone
                ? "the law itself (linear)"
                : "the law while no joint saturates (the anti-windup term is then 0; the filter's "
                  "entry is the RK4 map)";
  return d;
}

StateSpace LagStateSpace(const DiscreteLaw& law) {
  const int m = law.m();
  StateSpace d{Zeros(m, m), Zeros(m, m), Zeros(m, m), Zeros(m, m), ""};
  // Lag: itself. Saturated lag: its linearisation (34) at e = x - e = 0, whose decay is the
  // same exp(-R_c K_I alpha_2 beta_2 dt).
  for (int i = 0; i < m; ++i) {
    double kp = law.K_P[i], ki = law.K_I[i];
    if (law.family == ControllerType::kSaturatedLag) {
      kp *= law.alpha_1[i] * law.beta_1[i];
      ki *= law.alpha_2[i] * law.beta_2[i];
    }
    d.Ad[i][i] = law.decay[i];
    d.Bd[i][i] = 1.0 - law.decay[i];
    d.Cd[i][i] = -ki;
    d.Dd[i][i] = -(kp - ki);
  }
  d.which = law.family == ControllerType::kLag
                ? "the law itself (linear)"
                : "the linearisation (34) at the equilibrium, K_P alpha_1 beta_1 and K_I alpha_2 "
                  "beta_2 in place of K_P and K_I (the law is nonlinear: use update/output)";
  return d;
}

// The script's comment, the struct and every parameter.
std::string MatlabParameters(const DiscreteLaw& law, const std::string& n) {
  std::ostringstream s;
  s << "% " << n << ".m: the discrete-time " << FamilyTitle(law) << ",\n"
    << "% the controller pbtune's sampled simulator runs, for a Simulink / QUARC model.\n"
    << ProvenanceText(law, "% ") << JointsText(law, "% ")
    << "% Vectors are columns in that order. Units: positions " << law.position_unit << ", efforts "
    << law.force_unit << ", times s, rates Hz.\n"
    << RateText(law, "% ") << LawText(law, "% ");
  s << n << " = struct();\n";
  s << n << ".family = '" << ToString(law.family) << "';\n";
  if (law.family == ControllerType::kPid)
    s << n << ".anti_windup = '" << ToString(law.anti_windup) << "';\n";
  s << n << ".joints = {";
  for (int i = 0; i < law.m(); ++i) s << (i ? ", " : "") << "'" << law.joints[i] << "'";
  s << "};\n";
  s << n << ".sample_rate = " << MatlabNum(law.sample_rate) << "; % Hz\n";
  s << n << ".Ts = " << MatlabNum(law.dt) << "; % s, the sample time of the discrete blocks\n";
  if (law.family == ControllerType::kPid && law.anti_windup != AntiWindup::kNone) {
    s << n << ".rk4_substeps = " << law.rk4_substeps
      << "; % RK4 steps of Ts/rk4_substeps per sample\n";
  }
  for (const Field& f : Fields(law)) {
    s << n << "." << f.name << " = " << MatlabColumn(*f.values) << "; % " << f.unit << ", "
      << f.meaning << "\n";
  }
  return s.str();
}

std::string MatlabMatrices(const DiscreteLaw& law, const std::string& n) {
  const bool pid = law.family == ControllerType::kPid;
  const StateSpace d = pid ? PidStateSpace(law) : LagStateSpace(law);
  std::ostringstream s;
  s << "% Discrete-time matrices, x_k+1 = Ad x_k + Bd e_k, v_k = Cd x_k + Dd e_k, u_k = clamp(u*_k "
       "+ v_k):\n"
    << "% " << d.which << ".\n";
  const std::string pu = law.position_unit, fu = law.force_unit;
  s << n << ".Ad = " << MatlabMatrix(d.Ad) << "; % 1\n";
  s << n << ".Bd = " << MatlabMatrix(d.Bd) << "; % "
    << (pid ? "s (integral rows), 1 (filter rows)" : "1") << "\n";
  s << n << ".Cd = " << MatlabMatrix(d.Cd) << "; % "
    << (pid ? fu + "/(" + pu + " s) (integral columns), " + fu + "/" + pu + " (filter columns)"
            : fu + "/" + pu)
    << "\n";
  s << n << ".Dd = " << MatlabMatrix(d.Dd) << "; % " << fu << "/" << pu << "\n";
  if (!law.gravity_compensation) {
    s << n << ".u_star = zeros(" << law.m() << ", 1); % " << fu
      << ", gravity-compensation hook (this controller has none)\n";
  }
  return s.str();
}

// The PID's update (exact) or xdot (with anti-windup, for RK4) as a function handle.
std::string MatlabPidUpdate(const DiscreteLaw& law, const std::string& n) {
  std::ostringstream s;
  const std::string M = std::to_string(law.m());
  if (law.anti_windup == AntiWindup::kNone) {
    s << n << ".update = @(x, e) [x(1:" << M << ") + e .* " << n << ".Ts; e + (x(" << M
      << "+1:end) - e) .* " << n << ".decay];\n";
    return s.str();
  }
  const std::string w = "x(" + M + "+1:end)";
  // With u* the anti-windup tests the input before the clamp, u* + v.
  const std::string v = law.gravity_compensation ? "(" + n + ".output(x, e) + " + n + ".u_star)"
                                                 : n + ".output(x, e)";
  if (law.anti_windup == AntiWindup::kClamping) {
    s << n << ".xdot = @(x, e) [e .* ~((" << v << " > " << n << ".law_limit & -" << n
      << ".G_I .* e > 0) | (" << v << " < -" << n << ".law_limit & -" << n << ".G_I .* e < 0)); "
      << n << ".derivative_cutoff .* (e - " << w << ")];\n";
  } else {
    s << n << ".xdot = @(x, e) [e - (min(max(" << v << ", -" << n << ".law_limit), " << n
      << ".law_limit) - " << v << ") ./ " << n << ".back_divisor; " << n
      << ".derivative_cutoff .* (e - " << w << ")];\n";
  }
  s << "% update: rk4_substeps classical RK4 steps of Ts/rk4_substeps on xdot with e held (the C "
       "export's step).\n";
  return s.str();
}

// The law itself as function handles (x, e, v columns).
std::string MatlabHandles(const DiscreteLaw& law, const std::string& n) {
  std::ostringstream s;
  s << "% The law as function handles (columns; x the state, e = y - target):\n";
  if (law.family == ControllerType::kLag) {
    s << n << ".output = @(x, e) -" << n << ".K_P .* e - " << n << ".K_I .* (x - e);\n"
      << n << ".update = @(x, e) e + (x - e) .* " << n << ".decay;\n";
  } else if (law.family == ControllerType::kSaturatedLag) {
    s << n << ".output = @(x, e) -" << n << ".K_P .* " << n << ".alpha_1 .* tanh(" << n
      << ".beta_1 .* e) - " << n << ".K_I .* " << n << ".alpha_2 .* tanh(" << n
      << ".beta_2 .* (x - e));\n"
      << n << ".update = @(x, e) e + asinh(sinh(" << n << ".beta_2 .* (x - e)) .* " << n
      << ".decay) ./ " << n << ".beta_2;\n";
  } else {
    const std::string M = std::to_string(law.m());
    s << n << ".output = @(x, e) -" << n << ".G_P .* e - " << n << ".G_D .* " << n
      << ".derivative_cutoff .* (e - x(" << M << "+1:end)) - " << n << ".G_I .* x(1:" << M
      << ");\n";
    s << MatlabPidUpdate(law, n);
  }
  s << n << ".clamp = @(v) min(max(v, -" << n << ".limit), " << n << ".limit);\n";
  return s.str();
}

}  // namespace

std::string ExportMatlab(const DiscreteLaw& law, const std::string& n) {
  law.Validate();
  RequireIdentifier(n, "MATLAB name");
  return MatlabParameters(law, n) + MatlabMatrices(law, n) + MatlabHandles(law, n);
}

}  // namespace pbtune
