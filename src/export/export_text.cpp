#include "export_text.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/error.hpp"

namespace pbtune {
namespace export_detail {

using detail::Exact;

std::vector<double> ToStd(const Vec& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  }
  return true;
}

void RequireIdentifier(const std::string& s, const char* what) {
  if (!IsIdentifier(s)) {
    throw InputError(std::string(what) + " '" + s +
                     "' is not an identifier (letters, digits and '_', not starting with a digit)");
  }
}

std::string Upper(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

// A double as a C literal that reads back as the same value.
std::string CNum(double x) {
  if (std::isinf(x)) return x > 0 ? "HUGE_VAL" : "(-HUGE_VAL)";
  std::string s = Exact(x);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// A double as a YAML scalar that ros2 reads as a double (never as an integer).
std::string YamlNum(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  std::string s = Exact(x);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string MatlabNum(double x) {
  if (std::isinf(x)) return x > 0 ? "Inf" : "-Inf";
  return Exact(x);
}

// Free text (paths, a description) made safe inside a comment of every format: one line, and
// no "*/" that would end a C comment.
std::string CommentSafe(std::string s) {
  for (char& ch : s) {
    if (ch == '\n' || ch == '\r' || ch == '\t') ch = ' ';
  }
  for (std::size_t at = s.find("*/"); at != std::string::npos; at = s.find("*/", at))
    s.replace(at, 2, "* /");
  return s;
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

const char* FamilyTitle(const DiscreteLaw& law) {
  switch (law.family) {
    case ControllerType::kLag: return "lag compensator (22) of Hamada et al. 2020";
    case ControllerType::kSaturatedLag:
      return "saturated lag compensator (30)-(33) of Hamada et al. 2020";
    case ControllerType::kPid:
      switch (law.anti_windup) {
        case AntiWindup::kNone: return "PID with a filtered derivative, no anti-windup";
        case AntiWindup::kClamping: return "PID with a filtered derivative, clamping anti-windup";
        case AntiWindup::kBackCalculation:
          return "PID with a filtered derivative, back-calculation anti-windup";
      }
  }
  return "?";
}

std::vector<Field> Fields(const DiscreteLaw& law) {
  const std::string pu = law.position_unit, fu = law.force_unit;
  std::vector<Field> f;
  if (law.family == ControllerType::kPid) {
    f.push_back({"G_P", fu + "/" + pu, "proportional gain", &law.G_P});
    f.push_back({"G_D", fu + " s/" + pu, "derivative gain", &law.G_D});
    f.push_back({"G_I", fu + "/(" + pu + " s)", "integral gain", &law.G_I});
    f.push_back({"derivative_cutoff", "rad/s", "cut-off w_c of the derivative filter",
                 &law.derivative_cutoff});
    if (law.anti_windup == AntiWindup::kNone) {
      f.push_back({"decay", "1", "exp(-w_c dt), the filter's exact update", &law.decay});
    } else {
      f.push_back({"law_limit", fu, "the saturation the anti-windup models", &law.law_limit});
    }
    if (law.anti_windup == AntiWindup::kBackCalculation) {
      f.push_back({"tracking_time", "s", "back-calculation tracking time T_t", &law.tracking_time});
      f.push_back({"back_divisor", fu + "/" + pu,
                   "G_I T_t (+inf when G_I = 0), the back-calculation divisor", &law.back_divisor});
    }
  } else {
    f.push_back({"K_P", fu + "/" + pu, "K_P of (22)", &law.K_P});
    f.push_back({"K_I", fu + "/" + pu, "K_I of (22)", &law.K_I});
    f.push_back({"R_c", pu + "/(" + fu + " s)", "R_c of (22)", &law.R_c});
    if (law.family == ControllerType::kSaturatedLag) {
      f.push_back({"alpha_1", "1", "alpha_1 of (30)", &law.alpha_1});
      f.push_back({"alpha_2", "1", "alpha_2 of (30)", &law.alpha_2});
      f.push_back({"beta_1", "1/" + pu, "beta_1 of (30)", &law.beta_1});
      f.push_back({"beta_2", "1/" + pu, "beta_2 of (30)", &law.beta_2});
      f.push_back({"decay", "1", "exp(-R_c K_I alpha_2 beta_2 dt), the exact update", &law.decay});
    } else {
      f.push_back({"decay", "1", "exp(-R_c K_I dt), the exact update", &law.decay});
    }
  }
  if (law.gravity_compensation) {
    f.push_back({"u_star", fu, "static compensation u* = grad_{q_a} V(q*) at the exported target",
                 &law.u_star});
  }
  f.push_back({"limit", fu, "actuator clamp |u_i| <= limit_i", &law.limit});
  f.push_back({"resolution", pu + "/count", "encoder resolution of the reading (0: exact)",
               &law.resolution});
  return f;
}

// The law and its discretisation, as comment lines (prefix `p`), shared by every format.
std::string LawText(const DiscreteLaw& law, const std::string& p) {
  std::ostringstream s;
  const std::string m = std::to_string(law.m());
  s << p << "At every sample k (period dt), with e_k = y_k - target_k (y_k the encoder reading,\n"
    << p << "target_k = q_a*), for each joint i:\n";
  switch (law.family) {
    case ControllerType::kLag:
      s << p << "  v_k   = -K_P e_k - K_I (x_k - e_k)\n"
        << p << "  x_k+1 = e_k + (x_k - e_k) decay,   decay = exp(-R_c K_I dt)\n"
        << p
        << "Discretisation: exact (the solution of xdot = -R_c K_I (x - e) over dt with e held).\n"
        << p << "State x (" << law.position_unit << ") starts at 0 (x = 0 at the equilibrium).\n";
      break;
    case ControllerType::kSaturatedLag:
      s << p << "  v_k   = -K_P alpha_1 tanh(beta_1 e_k) - K_I alpha_2 tanh(beta_2 (x_k - e_k))\n"
        << p << "  x_k+1 = e_k + asinh(sinh(beta_2 (x_k - e_k)) decay) / beta_2,\n"
        << p << "          decay = exp(-R_c K_I alpha_2 beta_2 dt)\n"
        << p
        << "Discretisation: exact (sinh(beta_2 (x - e)) decays as exp(-R_c K_I alpha_2 beta_2 t)\n"
        << p
        << "along xdot = -R_c K_I alpha_2 tanh(beta_2 (x - e)) with e held). |v| <= K_P alpha_1 +\n"
        << p << "K_I alpha_2, the bound (32). State x (" << law.position_unit << ") starts at 0.\n"
        << p << "tanh, sinh and asinh are pbtune's own (pbtune_* in the source, from its expm1\n"
        << p << "and log1p, within 3 ulp of the exact functions): the simulator's, to the bit.\n";
      break;
    case ControllerType::kPid:
      s << p << "  d_k   = w_c (e_k - w_k)                  (filtered derivative)\n"
        << p << "  v_k   = -G_P e_k - G_D d_k - G_I I_k\n";
      if (law.anti_windup == AntiWindup::kNone) {
        s << p
          << "  I_k+1 = I_k + e_k dt,   w_k+1 = e_k + (w_k - e_k) decay,   decay = exp(-w_c dt)\n"
          << p << "Discretisation: exact (I' = e, w' = w_c (e - w) with e held); no anti-windup.\n";
      } else {
        s << p << "  (I, w) advance by " << law.rk4_substeps << " classical RK4 steps of dt/"
          << law.rk4_substeps << " on I' = e + a(I, w, e), w' = w_c (e - w), e held,\n";
        if (law.anti_windup == AntiWindup::kClamping) {
          s << p
            << "  clamping: I' = 0 while v > law_limit and -G_I e > 0, or v < -law_limit and -G_I "
               "e < 0\n";
        } else {
          s << p
            << "  back-calculation: I' = e - g (sat(v) - v), g = 1 / back_divisor, back_divisor = "
               "G_I T_t\n"
            << p
            << "  (+inf if G_I = 0: g = 0), sat = clamp to +-law_limit; a stage's integral is\n"
            << p << "  (I + c e) - (c g) (sat(v) - v), c its fraction of the RK4 step\n";
        }
        if (law.gravity_compensation) {
          s << p << "  with u*, v in the anti-windup is u*_k + v: the input before the clamp\n";
        }
        s << p
          << "Discretisation: RK4 (no closed form with the saturation); this is what the simulator "
             "runs.\n";
      }
      s << p << "State: I_0..I_" << law.m() - 1 << " (" << law.position_unit << " s), then w_0..w_"
        << law.m() - 1 << " (" << law.position_unit << "); on the first step I = 0 and w = e\n"
        << p << "(no derivative kick).\n";
      break;
  }
  s << p
    << "  u_k   = clamp(u*_k + v_k, -limit, limit)    (the actuator clamp the simulator applies)\n";
  if (law.gravity_compensation) {
    s << p
      << "u*: the static compensation u = u* + v, u* = grad_{q_a} V(q*) (the input that holds\n"
      << p << "q* against gravity, a load or springs), at the exported target q_a* = (";
    for (int i = 0; i < law.m(); ++i) s << (i ? ", " : "") << CNum(law.target[i]);
    s << ") " << law.position_unit << ":\n"
      << p << "u_star (" << law.force_unit << "). It depends on the target: for another target\n"
      << p << "the caller gives that target's u* (the C step's u_star argument; NULL: u_star).\n";
  } else {
    s << p
      << "u*: the static compensation of u = u* + v (the input that holds q* against gravity or\n"
      << p
      << "springs). This controller has none (gravity_compensation off): the hook u*_k, added\n"
      << p << "to v_k before the clamp, is the caller's (NULL / zeros: u* = 0). u* is not part of\n"
      << p << "the state.\n";
  }
  (void)m;
  return s.str();
}

std::string JointsText(const DiscreteLaw& law, const std::string& p) {
  std::ostringstream s;
  s << p << "Joints (the order of every array):";
  for (int i = 0; i < law.m(); ++i) s << "  [" << i << "] " << law.joints[i];
  s << "\n";
  return s.str();
}

std::string ProvenanceText(const DiscreteLaw& law, const std::string& p) {
  const ExportProvenance& pr = law.provenance;
  std::ostringstream s;
  s << p << "Exported by pbtune " << PBTUNE_VERSION << " from " << CommentSafe(pr.source) << "\n"
    << p << "  SHA-256 " << CommentSafe(pr.source_sha256) << "\n";
  if (!pr.plant.empty()) {
    s << p << "  plant " << CommentSafe(pr.plant) << ", SHA-256 " << CommentSafe(pr.plant_sha256)
      << "\n";
  }
  if (!pr.description.empty()) s << p << "  description: " << CommentSafe(pr.description) << "\n";
  return s.str();
}

std::string RateText(const DiscreteLaw& law, const std::string& p) {
  std::ostringstream s;
  s << p << "Rate: derived for " << Exact(law.sample_rate) << " Hz (dt = " << Exact(law.dt)
    << " s); every coefficient that depends on dt was computed for it.\n";
  return s.str();
}
}  // namespace export_detail
}  // namespace pbtune
