#include "pbtune/export/export.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "format_internal.hpp"
#include "pbtune/control/compensation.hpp"
#include "pbtune/error.hpp"

namespace pbtune {
namespace {

using detail::Exact;

// src/control/law_math.h, the saturated law's tanh, sinh and asinh as the simulator computes
// them, embedded by the build (CMakeLists.txt): every saturated-lag export carries this text.
const char kLawMathText[] =
#include "law_math_text.inc"
    ;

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

// One per-joint coefficient of the export: its name in every format, unit and meaning.
struct Field {
  std::string name;
  std::string unit;
  std::string meaning;
  const std::vector<double>* values;
};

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

}  // namespace

std::string IdentifierFromStem(const std::string& stem) {
  std::string s = stem;
  for (char& ch : s) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) ch = '_';
  }
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) s = "pbtune_" + s;
  return s;
}

void DiscreteLaw::ComputeDecay() {
  const int mm = m();
  decay.assign(mm, 1.0);
  for (int i = 0; i < mm; ++i) {
    // The expressions of Controller::Advance, so that the factors agree to the bit.
    switch (family) {
      case ControllerType::kLag: decay[i] = std::exp(-R_c[i] * K_I[i] * dt); break;
      case ControllerType::kSaturatedLag: {
        const double b = beta_2[i];
        decay[i] = std::exp(-R_c[i] * K_I[i] * alpha_2[i] * b * dt);
        break;
      }
      case ControllerType::kPid: decay[i] = std::exp(-derivative_cutoff[i] * dt); break;
    }
  }
  // The back-calculation divisor G_I T_t, the product the controller's gain 1 / (G_I T_t) divides
  // by; +inf where G_I = 0 (no integral action to unwind), so that the C's 1 / back_divisor is
  // the controller's 0 there.
  back_divisor.clear();
  if (family == ControllerType::kPid && anti_windup == AntiWindup::kBackCalculation) {
    for (int i = 0; i < mm; ++i) {
      back_divisor.push_back(G_I[i] > 0.0 ? G_I[i] * tracking_time[i] : HUGE_VAL);
    }
  }
}

void DiscreteLaw::Validate() const {
  const int mm = m();
  if (mm < 1) throw InvalidParameter("joints", -1, "the law has no joints");
  if (!(sample_rate > 0.0) || !std::isfinite(sample_rate)) {
    throw InvalidParameter("sample_rate", -1, "sample_rate must be a positive number of Hz");
  }
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InvalidParameter("dt", -1, "dt must be positive (s)");
  if (rk4_substeps < 1) throw InvalidParameter("rk4_substeps", -1, "rk4_substeps must be >= 1");
  for (const Field& f : Fields(*this)) {
    if (static_cast<int>(f.values->size()) != mm) {
      throw InvalidParameter(f.name, -1,
                             f.name + " has " + std::to_string(f.values->size()) +
                                 " entries; the law has " + std::to_string(mm) + " joints");
    }
  }
  for (int i = 0; i < mm; ++i) {
    RequireIdentifier(joints[i], "joint name");
    if (!(limit[i] > 0.0)) {
      throw InvalidParameter("limit", i, "limit of " + joints[i] + " must be positive");
    }
    if (!(resolution[i] >= 0.0) || !std::isfinite(resolution[i])) {
      throw InvalidParameter("resolution", i, "resolution of " + joints[i] + " must be >= 0");
    }
    if (gravity_compensation && !std::isfinite(u_star[i])) {
      throw InvalidParameter("u_star", i, "u_star of " + joints[i] + " must be finite");
    }
  }
}

DiscreteLaw MakeDiscreteLaw(const Controller& c, const Plant& plant, const SimOptions& options,
                            const ExportProvenance& provenance, const Vec& qa_star) {
  if (options.mode != SimMode::kSampled) {
    throw InputError(provenance.source +
                     ": simulation.mode: continuous; an export needs the sampled law "
                     "(mode: sampled and its sample_rate in Hz)");
  }
  options.Validate();
  c.Validate();
  if (c.m() != plant.m()) {
    throw InvalidParameter("controller", -1,
                           "the controller has " + std::to_string(c.m()) +
                               " joints; the plant has " + std::to_string(plant.m()) + " inputs");
  }
  DiscreteLaw law;
  law.family = c.type;
  law.anti_windup = c.type == ControllerType::kPid ? c.anti_windup : AntiWindup::kNone;
  for (int i = 0; i < plant.m(); ++i) law.joints.push_back(plant.coordinates[plant.l() + i]);
  law.position_unit = plant.PositionUnit();
  law.force_unit = plant.ForceUnit();
  law.sample_rate = options.sample_rate;
  // The period ClosedLoop::Run advances the controller by: h * per_sample, h = Step().
  law.dt = options.Step() * static_cast<double>(options.substeps);
  if (c.type == ControllerType::kPid) {
    law.G_P = ToStd(c.G_P);
    law.G_D = ToStd(c.G_D);
    law.G_I = ToStd(c.G_I);
    law.derivative_cutoff = ToStd(c.derivative_cutoff);
    law.tracking_time = ToStd(c.tracking_time);
    law.law_limit = ToStd(c.limit);
  } else {
    law.K_P = ToStd(c.lag.K_P);
    law.K_I = ToStd(c.lag.K_I);
    law.R_c = ToStd(c.lag.R_c);
    if (c.type == ControllerType::kSaturatedLag) {
      law.alpha_1 = ToStd(c.alpha_1);
      law.alpha_2 = ToStd(c.alpha_2);
      law.beta_1 = ToStd(c.beta_1);
      law.beta_2 = ToStd(c.beta_2);
    }
  }
  if (c.gravity_compensation) {
    if (qa_star.size() != plant.m()) {
      throw InputError(provenance.source +
                       ": target: missing; a controller with gravity_compensation needs the target "
                       "q_a* (" +
                       std::to_string(plant.m()) + " entries) its u* is exported for");
    }
    law.gravity_compensation = true;
    law.target = ToStd(qa_star);
    law.u_star = ToStd(CompensationAt(c, plant, qa_star));
  }
  law.limit = ToStd(plant.actuator.limit);
  law.resolution.assign(plant.m(), 0.0);
  if (options.quantise) {
    for (int i = 0; i < plant.m(); ++i) law.resolution[i] = plant.encoder.resolution[plant.l() + i];
  }
  for (const std::string& joint : law.joints) {
    if (!IsIdentifier(joint)) {
      throw InputError(provenance.plant + ": coordinates: joint name '" + joint +
                       "' is not an identifier (letters, digits and '_'); an export writes it "
                       "into ros2 parameter names and C and MATLAB code");
    }
  }
  law.provenance = provenance;
  law.ComputeDecay();
  law.Validate();
  return law;
}

// ---------------------------------------------------------------------------------------------
// C99

namespace {

// The names every piece of the C export shares: the symbol prefix and its upper-case form.
struct CNames {
  std::string id;  // prefix of every symbol
  std::string U;   // prefix of every macro
};

bool NeedsMathH(const DiscreteLaw& law) {
  bool infinite_limit = false;
  for (double x : law.limit) infinite_limit = infinite_limit || std::isinf(x);
  for (double x : law.law_limit) infinite_limit = infinite_limit || std::isinf(x);
  for (double x : law.back_divisor) infinite_limit = infinite_limit || std::isinf(x);  // HUGE_VAL
  return law.family == ControllerType::kSaturatedLag || infinite_limit;
}

bool UsesRk4(const DiscreteLaw& law) {
  return law.family == ControllerType::kPid && law.anti_windup != AntiWindup::kNone;
}

// The header's opening comment: provenance, joints, units, rate, the law, how to use it.
std::string CHeaderComment(const DiscreteLaw& law, const CNames& n,
                           const std::string& header_name) {
  const std::string& id = n.id;
  const bool sat = law.family == ControllerType::kSaturatedLag;
  std::ostringstream h;
  h << "/* " << header_name << ": the discrete-time " << FamilyTitle(law) << ",\n"
    << " * the controller pbtune's sampled simulator runs, sample for sample.\n *\n";
  h << ProvenanceText(law, " * ") << " *\n" << JointsText(law, " * ");
  h << " * Units: positions " << law.position_unit << ", efforts " << law.force_unit
    << ", times s, rates Hz; each coefficient's unit is beside it.\n";
  h << RateText(law, " * ") << " *   " << id << "_init rejects any other rate.\n *\n";
  h << LawText(law, " * ") << " *\n";
  h << " * C99, no dependencies, no allocation, no global state: everything lives in the\n"
    << " * " << id << "_controller the caller owns. "
    << (sat ? "tanh, sinh and asinh are computed in the source (pbtune_*);\n"
              " * <math.h> only for sqrt (link with -lm).\n"
            : "No libm call (the exponentials are coefficients).\n");
  h << " *\n * Use:\n"
    << " *   " << id << "_coefficients k;\n"
    << " *   " << id << "_controller c;\n"
    << " *   " << id << "_default_coefficients(&k);\n"
    << " *   if (" << id << "_init(&c, &k, " << CNum(law.sample_rate) << ") != " << n.U
    << "_OK) { ... }   (the loop's rate, Hz)\n"
    << " *   each period: read y (" << law.position_unit << "), " << id
    << "_step(&c, y, target, NULL, u), apply u (" << law.force_unit << ").\n"
    << " * The first step after init or " << id
    << "_reset starts the state from that step's error.\n */\n";
  return h.str();
}

// The header's macros and the two structs.
std::string CHeaderTypes(const DiscreteLaw& law, const CNames& n) {
  const std::string &id = n.id, &U = n.U;
  std::ostringstream h;
  h << "#ifndef " << U << "_H\n#define " << U
    << "_H\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  h << "#define " << U << "_JOINTS " << law.m() << "\n"
    << "#define " << U << "_STATES " << law.StateSize() << "\n"
    << "#define " << U << "_SAMPLE_RATE_HZ " << CNum(law.sample_rate) << "\n";
  if (UsesRk4(law)) h << "#define " << U << "_RK4_SUBSTEPS " << law.rk4_substeps << "\n";
  h << "#define " << U << "_OK 0\n"
    << "#define " << U << "_ERROR_ARGUMENT (-1) /* a NULL pointer, or not initialised */\n"
    << "#define " << U
    << "_ERROR_RATE (-2)     /* init at a rate the law was not derived for */\n\n";
  h << "/* Coefficients (" << id << "_default_coefficients fills the exported values). */\n"
    << "typedef struct {\n"
    << "  double sample_rate_hz; /* Hz, the rate the coefficients were derived for */\n"
    << "  double dt;             /* s, the sample period */\n";
  for (const Field& f : Fields(law)) {
    h << "  double " << f.name << "[" << U << "_JOINTS]; /* " << f.unit << ", " << f.meaning
      << " */\n";
  }
  h << "} " << id << "_coefficients;\n\n";
  h << "/* One controller instance: coefficients and state. */\n"
    << "typedef struct {\n"
    << "  " << id << "_coefficients k;\n"
    << "  double x[" << U << "_STATES]; /* "
    << (law.family == ControllerType::kPid
            ? "integrals I (" + law.position_unit + " s), then filter states w (" +
                  law.position_unit + ")"
            : "lag states x (" + law.position_unit + ")")
    << " */\n"
    << (law.family == ControllerType::kPid && law.anti_windup == AntiWindup::kBackCalculation
            ? "  double back_gain[" + U + "_JOINTS]; /* 1 / back_divisor, set by init */\n"
            : std::string())
    << "  int started;     /* 0 until the first step after init / reset */\n"
    << "  int initialised; /* set by init */\n"
    << "} " << id << "_controller;\n\n";
  return h.str();
}

// The header's prototypes and its closing guard.
std::string CHeaderFunctions(const DiscreteLaw& law, const CNames& n) {
  const std::string &id = n.id, &U = n.U;
  std::ostringstream h;
  h << "/* Fills k with the exported coefficients. */\n"
    << "void " << id << "_default_coefficients(" << id << "_coefficients *k);\n"
    << "/* Copies k into c and arms it. Returns " << U << "_ERROR_RATE unless sample_rate_hz and\n"
    << " * k->sample_rate_hz are both " << U << "_SAMPLE_RATE_HZ (to 1e-9 relative), " << U
    << "_ERROR_ARGUMENT for NULL. */\n"
    << "int " << id << "_init(" << id << "_controller *c, const " << id
    << "_coefficients *k, double sample_rate_hz);\n"
    << "/* The next step restarts the state from its own error (as after init). */\n"
    << "int " << id << "_reset(" << id << "_controller *c);\n"
    << "/* One sample: y the encoder reading (" << law.position_unit << "), target q_a* ("
    << law.position_unit << "), u_star the\n"
    << " * gravity-compensation hook (" << law.force_unit
    << ", NULL for none), u the clamped input (" << law.force_unit << "). */\n"
    << "int " << id << "_step(" << id << "_controller *c, const double y[" << U
    << "_JOINTS], const double target[" << U << "_JOINTS],\n"
    << "    const double u_star[" << U << "_JOINTS], double u[" << U << "_JOINTS]);\n"
    << "/* y = counts x resolution: the reading the simulator's quantised encoder gives. */\n"
    << "void " << id << "_position_from_counts(const " << id
    << "_coefficients *k, const long counts[" << U << "_JOINTS],\n    double y[" << U
    << "_JOINTS]);\n\n";
  h << "#ifdef __cplusplus\n}\n#endif\n\n#endif /* " << U << "_H */\n";
  return h.str();
}

// The source up to the law: includes, default coefficients, init, reset, counts to positions.
std::string CSourceSetup(const DiscreteLaw& law, const CNames& n, const std::string& header_name) {
  const std::string &id = n.id, &U = n.U;
  std::ostringstream s;
  s << "/* " << id << ": the discrete-time " << FamilyTitle(law) << ".\n * Generated by pbtune "
    << PBTUNE_VERSION << " (pbtune export); the law and its units: " << header_name << ". */\n";
  s << "#include \"" << header_name << "\"\n\n";
  if (NeedsMathH(law)) s << "#include <math.h>\n\n";
  if (law.family == ControllerType::kSaturatedLag) s << kLawMathText << "\n";
  s << "#define " << U << "_MAGIC 0x70627475 /* \"pbtu\" */\n\n";
  s << "void " << id << "_default_coefficients(" << id << "_coefficients *k) {\n"
    << "  if (!k) return;\n"
    << "  k->sample_rate_hz = " << CNum(law.sample_rate) << "; /* Hz */\n"
    << "  k->dt = " << CNum(law.dt) << "; /* s */\n";
  for (const Field& f : Fields(law)) {
    for (int i = 0; i < law.m(); ++i) {
      s << "  k->" << f.name << "[" << i << "] = " << CNum((*f.values)[i]) << "; /* "
        << law.joints[i] << ", " << f.unit << " */\n";
    }
  }
  s << "}\n\n";
  s << "static int " << id << "_rate_matches(double rate_hz) {\n"
    << "  double d = rate_hz - " << U << "_SAMPLE_RATE_HZ;\n"
    << "  if (d < 0.0) d = -d;\n"
    << "  return d <= 1e-9 * " << U << "_SAMPLE_RATE_HZ; /* false for NaN */\n"
    << "}\n\n";
  s << "int " << id << "_init(" << id << "_controller *c, const " << id
    << "_coefficients *k, double sample_rate_hz) {\n"
    << "  if (!c || !k) return " << U << "_ERROR_ARGUMENT;\n"
    << "  c->initialised = 0;\n"
    << "  if (!" << id << "_rate_matches(sample_rate_hz) || !" << id
    << "_rate_matches(k->sample_rate_hz)) {\n"
    << "    return " << U << "_ERROR_RATE;\n  }\n"
    << "  c->k = *k;\n"
    << (law.family == ControllerType::kPid && law.anti_windup == AntiWindup::kBackCalculation
            ? "  for (int i = 0; i < " + U +
                  "_JOINTS; ++i) c->back_gain[i] = 1.0 / k->back_divisor[i];\n"
            : std::string())
    << "  for (int i = 0; i < " << U << "_STATES; ++i) c->x[i] = 0.0;\n"
    << "  c->started = 0;\n"
    << "  c->initialised = " << U << "_MAGIC;\n"
    << "  return " << U << "_OK;\n}\n\n";
  s << "int " << id << "_reset(" << id << "_controller *c) {\n"
    << "  if (!c || c->initialised != " << U << "_MAGIC) return " << U << "_ERROR_ARGUMENT;\n"
    << "  c->started = 0;\n"
    << "  return " << U << "_OK;\n}\n\n";
  s << "void " << id << "_position_from_counts(const " << id
    << "_coefficients *k, const long counts[" << U << "_JOINTS],\n    double y[" << U
    << "_JOINTS]) {\n"
    << "  for (int i = 0; i < " << U
    << "_JOINTS; ++i) y[i] = (double)counts[i] * k->resolution[i];\n}\n\n";
  return s.str();
}

// Controller::Derivative of the PID with anti-windup for joint i at state xin, statement for
// statement, as C statements setting kI (the integral's rate) and kw (the filter's); pe[i] is
// -G_P e, the same in every stage of a sample.
std::string CJointDerivative(const DiscreteLaw& law, const CNames& n) {
  const std::string& U = n.U;
  std::ostringstream s;
  s << "    const double de = k->derivative_cutoff[i] * (e[i] - xin[" << U << "_JOINTS + i]);\n";
  if (law.gravity_compensation) {  // the anti-windup tests the input before the clamp, u* + v
    s << "    const double v = (pe[i] - k->G_D[i] * de - k->G_I[i] * xin[i]) + us[i]; /* u* + v "
         "*/\n";
  } else {
    s << "    const double v = pe[i] - k->G_D[i] * de - k->G_I[i] * xin[i];\n";
  }
  s << "    const double kw = de;\n";
  if (law.anti_windup == AntiWindup::kClamping) {
    s << "    /* stop integrating while saturated and integration would push deeper; & and |\n"
      << "     * (no short circuit: the same truth value, no branch, so the loop vectorises) */\n"
      << "    const double ge = -k->G_I[i] * e[i];\n"
      << "    const int stop = ((v > k->law_limit[i]) & (ge > 0.0)) | ((v < -k->law_limit[i]) & "
         "(ge < 0.0));\n"
      << "    const double kI = stop ? 0.0 : e[i];\n";
  } else {
    s << "    double vs = v < -k->law_limit[i] ? -k->law_limit[i] : v; /* std::clamp, as two "
         "selects */\n"
      << "    vs = k->law_limit[i] < vs ? k->law_limit[i] : vs;\n"
      << "    const double d = vs - v;\n"
      << "    const double kI = e[i] - g[i] * d; /* g = 1 / back_divisor: 0 when G_I = 0 */\n";
  }
  return s.str();
}

// The RK4 stages of Controller::Advance for the PID with anti-windup: `stage` evaluates the
// derivative at xin and forms the next stage's state in the same loop; `last` forms the fourth
// stage's derivative and the step x0 += h/6 (k1 + 2 (k2 + k3) + k4). Clamping: the next state is
// x0 + c kd (Rk4Step); back-calculation: the integral's is (x0 + c e) - (c g) d
// (Controller::AdvanceBackCalculation), given ce = c e and cg = c g.
std::string CRk4Stages(const DiscreteLaw& law, const CNames& n) {
  const std::string &id = n.id, &U = n.U;
  const bool back = law.anti_windup == AntiWindup::kBackCalculation;
  const std::string params = "(const " + id + "_coefficients *restrict k, " +
                             (back ? "const double *restrict g, " : "") +
                             (law.gravity_compensation ? "const double *restrict us, " : "") +
                             "const double *restrict pe,\n"
                             "    const double *restrict e, const double *restrict xin";
  std::ostringstream s;
  s << "/* One RK4 stage of the PID's state with the error held (Controller::Advance): kd =\n"
    << " * xdot(xin), xn the next stage's state from x0. */\n"
    << "static void " << id << "_stage" << params << ", const double *restrict x0,\n    double c, "
    << (back ? "const double *restrict ce, const double *restrict cg, " : "")
    << "double *restrict kd, double *restrict xn) {\n"
    << "  for (int i = 0; i < " << U << "_JOINTS; ++i) {\n"
    << CJointDerivative(law, n) << "    kd[i] = kI;\n    kd[" << U << "_JOINTS + i] = kw;\n"
    << (back ? "    xn[i] = (x0[i] + ce[i]) - cg[i] * d;\n" : "    xn[i] = x0[i] + c * kI;\n")
    << "    xn[" << U << "_JOINTS + i] = x0[" << U << "_JOINTS + i] + c * kw;\n"
    << "  }\n}\n\n";
  s << "/* The last stage: k4 = xdot(xin) and x += c6 (k1 + 2 (k2 + k3) + k4), c6 = h / 6. */\n"
    << "static void " << id << "_last" << params
    << ", double c6,\n    const double *restrict k1, const double *restrict k2, const double "
       "*restrict k3,\n"
    << "    double *restrict x) {\n"
    << "  for (int i = 0; i < " << U << "_JOINTS; ++i) {\n"
    << CJointDerivative(law, n) << "    x[i] += c6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + kI);\n"
    << "    x[" << U << "_JOINTS + i] += c6 * (k1[" << U << "_JOINTS + i] + 2.0 * (k2[" << U
    << "_JOINTS + i] + k3[" << U << "_JOINTS + i]) + kw);\n"
    << "  }\n}\n\n";
  return s.str();
}

// The saturated law's tanh(beta_1 e), tanh(z) and sinh(z), z = beta_2 (x - e), by the
// pbtune_* functions of the source (Controller::Output and Advance), one piece per loop over the
// joints so that each loop vectorises; w = sinh(|z|) decay for the update.
std::string CSatLagPrelude(const CNames& n) {
  const std::string& U = n.U;
  const std::string J = U + "_JOINTS";
  std::ostringstream s;
  s << "  /* tanh(beta_1 e), z = beta_2 (x - e), tanh(z), sinh(|z|) decay: one piece of the law\n"
    << "   * per loop over the joints, so that each loop vectorises */\n"
    << "  double a1[" << J << "], z[" << J << "], a2[" << J << "], th1[" << J << "], th2[" << J
    << "], w[" << J << "];\n"
    << "  for (int i = 0; i < " << J << "; ++i) {\n"
    << "    a1[i] = pbtune_tanh_arg(k->beta_1[i] * e[i]);\n"
    << "    z[i] = k->beta_2[i] * (x[i] - e[i]);\n"
    << "    a2[i] = pbtune_sinh_arg(z[i]);\n  }\n"
    << "  for (int i = 0; i < " << J
    << "; ++i) th1[i] = pbtune_tanh_from(k->beta_1[i] * e[i], pbtune_expm1(a1[i]));\n"
    << "  for (int i = 0; i < " << J << "; ++i) {\n"
    << "    const double t = pbtune_expm1(a2[i]);\n"
    << "    th2[i] = pbtune_tanh_of(z[i], t);\n"
    << "    w[i] = pbtune_sinh_from(t) * k->decay[i];\n  }\n";
  return s.str();
}

// step, up to the input: the error, the first step's state, u = clamp(u* + v).
std::string CStepOutput(const DiscreteLaw& law, const CNames& n) {
  const std::string &id = n.id, &U = n.U;
  std::ostringstream s;
  s << "int " << id << "_step(" << id << "_controller *c, const double y[" << U
    << "_JOINTS], const double target[" << U << "_JOINTS],\n"
    << "    const double u_star[" << U << "_JOINTS], double u[" << U << "_JOINTS]) {\n"
    << "  if (!c || !y || !target || !u || c->initialised != " << U << "_MAGIC) return " << U
    << "_ERROR_ARGUMENT;\n"
    << "  const " << id << "_coefficients *k = &c->k;\n"
    << "  double *x = c->x;\n"
    << "  double e[" << U << "_JOINTS];\n"
    << "  for (int i = 0; i < " << U << "_JOINTS; ++i) e[i] = y[i] - target[i];\n"
    << "  if (!c->started) { /* x_0 from the first error */\n";
  if (law.family == ControllerType::kPid) {
    s << "    for (int i = 0; i < " << U << "_JOINTS; ++i) {\n"
      << "      x[i] = 0.0;\n      x[" << U << "_JOINTS + i] = e[i];\n    }\n";
  } else {
    s << "    for (int i = 0; i < " << U << "_STATES; ++i) x[i] = 0.0;\n";
  }
  s << "    c->started = 1;\n  }\n";
  if (law.family == ControllerType::kSaturatedLag) s << CSatLagPrelude(n);
  s << "  for (int i = 0; i < " << U << "_JOINTS; ++i) {\n";
  switch (law.family) {
    case ControllerType::kLag:
      s << "    double v = -k->K_P[i] * e[i] - k->K_I[i] * (x[i] - e[i]);\n";
      break;
    case ControllerType::kSaturatedLag:
      s << "    double v = -k->K_P[i] * k->alpha_1[i] * th1[i] - k->K_I[i] * k->alpha_2[i] * "
           "th2[i];\n";
      break;
    case ControllerType::kPid:
      s << "    const double de = k->derivative_cutoff[i] * (e[i] - x[" << U << "_JOINTS + i]);\n"
        << "    double v = -k->G_P[i] * e[i] - k->G_D[i] * de - k->G_I[i] * x[i];\n";
      break;
  }
  if (law.gravity_compensation) {
    s << "    v += u_star ? u_star[i] : k->u_star[i]; /* u*: the caller's, else the target's */\n";
  } else {
    s << "    if (u_star) v += u_star[i]; /* gravity-compensation hook */\n";
  }
  s << "    u[i] = v < -k->limit[i] ? -k->limit[i] : (k->limit[i] < v ? k->limit[i] : v);\n  }\n";
  return s.str();
}

// The classical RK4 steps of the PID with anti-windup (Controller::Advance's loop), on a local
// copy of the state (so that the compiler knows it aliases no coefficient).
std::string CRk4Update(const DiscreteLaw& law, const CNames& n) {
  const std::string &id = n.id, &U = n.U;
  const std::string S = U + "_STATES", J = U + "_JOINTS";
  const bool back = law.anti_windup == AntiWindup::kBackCalculation;
  std::ostringstream s;
  s << "  {\n"
    << "    const double h = k->dt / " << U << "_RK4_SUBSTEPS, half = 0.5 * h;\n"
    << "    double pe[" << J << "], xl[" << S << "], k1[" << S << "], k2[" << S << "], k3[" << S
    << "], xa[" << S << "], xb[" << S << "];\n";
  if (back) {
    s << "    const double *g = c->back_gain;\n"
      << "    double ceh[" << J << "], cef[" << J << "], cgh[" << J << "], cgf[" << J << "];\n"
      << "    for (int i = 0; i < " << J << "; ++i) {\n"
      << "      pe[i] = -k->G_P[i] * e[i];\n"
      << "      ceh[i] = half * e[i];\n      cef[i] = h * e[i];\n"
      << "      cgh[i] = half * g[i];\n      cgf[i] = h * g[i];\n    }\n";
  } else {
    s << "    for (int i = 0; i < " << J << "; ++i) pe[i] = -k->G_P[i] * e[i];\n";
  }
  if (law.gravity_compensation) {
    s << "    const double *us = u_star ? u_star : k->u_star; /* u*, as the output adds it */\n";
  }
  const std::string g = std::string(back ? "g, " : "") + (law.gravity_compensation ? "us, " : "");
  s << "    for (int j = 0; j < " << S << "; ++j) xl[j] = x[j];\n"
    << "    for (int s = 0; s < " << U << "_RK4_SUBSTEPS; ++s) {\n"
    << "      " << id << "_stage(k, " << g << "pe, e, xl, xl, half, " << (back ? "ceh, cgh, " : "")
    << "k1, xa);\n"
    << "      " << id << "_stage(k, " << g << "pe, e, xa, xl, half, " << (back ? "ceh, cgh, " : "")
    << "k2, xb);\n"
    << "      " << id << "_stage(k, " << g << "pe, e, xb, xl, h, " << (back ? "cef, cgf, " : "")
    << "k3, xa);\n"
    << "      " << id << "_last(k, " << g << "pe, e, xa, h / 6.0, k1, k2, k3, xl);\n"
    << "    }\n"
    << "    for (int j = 0; j < " << S << "; ++j) x[j] = xl[j];\n"
    << "  }\n";
  return s.str();
}

// step, after the input: the state over the period with e held (Controller::Advance).
std::string CStepUpdate(const DiscreteLaw& law, const CNames& n) {
  const std::string& U = n.U;
  std::ostringstream s;
  s << "  /* the state over the period, e held */\n";
  switch (law.family) {
    case ControllerType::kLag:
      s << "  for (int i = 0; i < " << U
        << "_JOINTS; ++i) x[i] = e[i] + (x[i] - e[i]) * k->decay[i];\n";
      break;
    case ControllerType::kSaturatedLag:
      s << "  for (int i = 0; i < " << U << "_JOINTS; ++i) w[i] = pbtune_asinh_arg(w[i]);\n"
        << "  for (int i = 0; i < " << U << "_JOINTS; ++i) {\n"
        << "    const double l = pbtune_log1p(w[i]); /* asinh(sinh(|z|) decay) */\n"
        << "    x[i] = e[i] + (z[i] < 0.0 ? -l : l) / k->beta_2[i];\n  }\n";
      break;
    case ControllerType::kPid:
      if (!UsesRk4(law)) {
        s << "  for (int i = 0; i < " << U << "_JOINTS; ++i) {\n"
          << "    x[i] += e[i] * k->dt;\n"
          << "    x[" << U << "_JOINTS + i] = e[i] + (x[" << U
          << "_JOINTS + i] - e[i]) * k->decay[i];\n  }\n";
      } else {
        s << CRk4Update(law, n);
      }
      break;
  }
  s << "  return " << U << "_OK;\n}\n";
  return s.str();
}

}  // namespace

CExport ExportC(const DiscreteLaw& law, const std::string& id, const std::string& header_name) {
  law.Validate();
  RequireIdentifier(id, "C name");
  const CNames n{id, Upper(id)};
  CExport out;
  out.header =
      CHeaderComment(law, n, header_name) + CHeaderTypes(law, n) + CHeaderFunctions(law, n);
  out.source = CSourceSetup(law, n, header_name);
  if (UsesRk4(law)) out.source += CRk4Stages(law, n);
  out.source += CStepOutput(law, n) + CStepUpdate(law, n);
  return out;
}

// ---------------------------------------------------------------------------------------------
// ros2_control

std::string ExportRos2Control(const DiscreteLaw& law, const std::string& name) {
  law.Validate();
  RequireIdentifier(name, "controller name");
  const double rate = law.sample_rate;
  if (rate != std::floor(rate) || rate > 1e9) {
    throw InputError("sample_rate " + Exact(rate) +
                     " Hz is not a whole number of Hz; ros2_control's update_rate is an integer");
  }
  const char* type = law.family == ControllerType::kLag            ? "LagCompensator"
                     : law.family == ControllerType::kSaturatedLag ? "SaturatedLagCompensator"
                                                                   : "Pid";
  std::ostringstream s;
  s << "# pbtune export: ros2_control parameters of the discrete-time " << FamilyTitle(law) << ".\n"
    << ProvenanceText(law, "# ") << "# Units: SI. Positions " << law.position_unit << ", efforts "
    << law.force_unit << ", times s, rates Hz; each number's unit is beside it.\n"
    << RateText(law, "# ")
    << "# The controller type names the ros2_control plugin that wraps the exported C step\n"
    << "# (pbtune export --format c); pbtune does not ship that plugin. See docs/export.md.\n"
    << LawText(law, "# ");
  s << "controller_manager:\n  ros__parameters:\n"
    << "    update_rate: " << static_cast<long long>(rate)
    << "  # Hz, the rate the law was derived for; the controller must refuse another\n"
    << "    " << name << ":\n      type: pbtune_controllers/" << type << "\n\n";
  s << name << ":\n  ros__parameters:\n";
  s << "    joints: [";
  for (int i = 0; i < law.m(); ++i) s << (i ? ", " : "") << law.joints[i];
  s << "]  # the plant's actuated coordinates: the order of the law's arrays\n"
    << "    command_interfaces: [effort]  # " << law.force_unit << "\n"
    << "    state_interfaces: [position]  # " << law.position_unit << ", the encoder reading\n"
    << "    family: " << ToString(law.family) << "\n";
  if (law.family == ControllerType::kPid) {
    s << "    anti_windup: " << ToString(law.anti_windup) << "\n";
    if (law.anti_windup != AntiWindup::kNone) {
      s << "    rk4_substeps: " << law.rk4_substeps
        << "  # RK4 steps of dt/rk4_substeps per sample\n";
    }
  }
  s << "    sample_rate: " << YamlNum(law.sample_rate) << "  # Hz\n"
    << "    dt: " << YamlNum(law.dt) << "  # s\n"
    << "    gains:  # per joint\n";
  const std::vector<Field> fields = Fields(law);
  for (int i = 0; i < law.m(); ++i) {
    s << "      " << law.joints[i] << ":\n";
    for (const Field& f : fields) {
      s << "        " << f.name << ": " << YamlNum((*f.values)[i]) << "  # " << f.unit << ", "
        << f.meaning << "\n";
    }
  }
  const ExportProvenance& p = law.provenance;
  s << "    provenance:\n"
    << "      pbtune_version: " << Quoted(PBTUNE_VERSION) << "\n"
    << "      source: " << Quoted(CommentSafe(p.source)) << "\n"
    << "      source_sha256: " << Quoted(CommentSafe(p.source_sha256)) << "\n"
    << "      plant: " << Quoted(CommentSafe(p.plant)) << "\n"
    << "      plant_sha256: " << Quoted(CommentSafe(p.plant_sha256)) << "\n";
  return s.str();
}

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
