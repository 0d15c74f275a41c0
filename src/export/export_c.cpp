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

namespace {

// src/control/law_math.h, the saturated law's tanh, sinh and asinh as the simulator computes
// them, embedded by the build (CMakeLists.txt): every saturated-lag export carries this text.
const char kLawMathText[] =
#include "law_math_text.inc"
    ;

}  // namespace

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

}  // namespace pbtune
