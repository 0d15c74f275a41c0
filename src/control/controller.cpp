#include "pbtune/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "control/law_math.h"
#include "format_internal.hpp"
#include "pbtune/control/controller_law.hpp"
#include "pbtune/control/rk4.hpp"
#include "pbtune/error.hpp"

namespace pbtune {
namespace {

using detail::Num;

std::string Joint(int i) { return "joint " + std::to_string(i + 1); }

void RequireSize(const char* key, const Vec& v, int m) {
  if (v.size() != m) {
    throw InvalidParameter(key, -1,
                           std::string(key) + " has " + std::to_string(v.size()) +
                               " entries; the controller has " + std::to_string(m) + " joints");
  }
}

void RequirePositive(const char* key, const Vec& v, int m) {
  RequireSize(key, v, m);
  for (int i = 0; i < m; ++i) {
    if (!(v[i] > 0.0) || !std::isfinite(v[i])) {
      throw InvalidParameter(
          key, i,
          std::string(key) + " of " + Joint(i) + " is " + Num(v[i]) + "; it must be positive");
    }
  }
}

void RequireNonNegative(const char* key, const Vec& v, int m) {
  RequireSize(key, v, m);
  for (int i = 0; i < m; ++i) {
    if (!(v[i] >= 0.0) || !std::isfinite(v[i])) {
      throw InvalidParameter(
          key, i, std::string(key) + " of " + Joint(i) + " is " + Num(v[i]) + "; it must be >= 0");
    }
  }
}

void ValidateLagGains(const LagGains& g) {
  const int m = static_cast<int>(g.K_P.size());
  RequirePositive("K_P", g.K_P, m);
  RequirePositive("K_I", g.K_I, m);
  RequirePositive("R_c", g.R_c, m);
}

// The saturated update e + asinh(sinh(z) decay) / b of z = b (x - e) from t = expm1(|z|), the
// piece the output's tanh(z) shares (SampledController computes t once for both).
inline double SaturatedUpdateFrom(double z, double t, double e, double b, double decay) {
  const double s = pbtune_sinh_from(t) * decay;
  const double l = pbtune_log1p(pbtune_asinh_arg(s));
  return e + (z < 0.0 ? -l : l) / b;
}

}  // namespace

// The saturated law's functions for double (controller_law.hpp), from control/law_math.h.
double LawTanh(double z) { return pbtune_tanh(z); }

// tanh(z) from the same expm1 as the state update's sinh(z) (the exported C computes both from
// one expm1).
double LawStateTanh(double z) { return pbtune_tanh_of(z, pbtune_expm1(pbtune_sinh_arg(z))); }

// e + asinh(sinh(b z') decay) / b, z' = x - e, with asinh odd: the sign of x - e, asinh of
// |sinh| decay.
double LawSaturatedUpdate(double x, double e, double b, double decay) {
  const double z = b * (x - e);
  return SaturatedUpdateFrom(z, pbtune_expm1(pbtune_sinh_arg(z)), e, b, decay);
}

const char* ToString(ControllerType type) { return NameIn(kControllerTypeNames, type); }
const char* ToString(AntiWindup mode) { return NameIn(kAntiWindupNames, mode); }
bool ParseControllerType(const std::string& name, ControllerType& type) {
  return ValueIn(kControllerTypeNames, name, type);
}
bool ParseAntiWindup(const std::string& name, AntiWindup& mode) {
  return ValueIn(kAntiWindupNames, name, mode);
}

LagGains GainsFromShape(const LagShape& s) {
  const int m = static_cast<int>(s.K.size());
  RequirePositive("K", s.K, m);
  RequirePositive("T", s.T, m);
  RequireSize("alpha", s.alpha, m);
  for (int i = 0; i < m; ++i) {
    if (!(s.alpha[i] > 1.0) || !std::isfinite(s.alpha[i])) {
      throw InvalidParameter("alpha", i,
                             "alpha of " + Joint(i) + " is " + Num(s.alpha[i]) +
                                 "; a lag compensator needs alpha > 1");
    }
  }
  return GainsFromShapeUnchecked(s);
}

LagGains GainsFromShapeUnchecked(const LagShape& s) {
  LagGains g;
  g.K_P = s.K;
  g.K_I = ((s.alpha.array() - 1.0) / s.alpha.array() * s.K.array()).matrix();
  g.R_c = (1.0 / ((s.alpha.array() - 1.0) * s.T.array() * s.K.array())).matrix();
  return g;
}

LagShape ShapeFromGains(const LagGains& g) {
  ValidateLagGains(g);
  const int m = static_cast<int>(g.K_P.size());
  RequireSize("K_I", g.K_I, m);
  RequireSize("R_c", g.R_c, m);
  for (int i = 0; i < m; ++i) {
    if (!(g.K_P[i] > g.K_I[i])) {
      throw InvalidParameter("K_I", i,
                             "K_I of " + Joint(i) + " is " + Num(g.K_I[i]) +
                                 "; a lag compensator needs K_P > K_I (K_P = " + Num(g.K_P[i]) +
                                 ")");
    }
  }
  return ShapeFromGainsUnchecked(g);
}

LagShape ShapeFromGainsUnchecked(const LagGains& g) {
  LagShape s;
  s.K = g.K_P;
  const auto diff = (g.K_P - g.K_I).array();
  s.T = (diff / (g.K_P.array() * g.K_I.array() * g.R_c.array())).matrix();
  s.alpha = (g.K_P.array() / diff).matrix();
  return s;
}

int Controller::m() const {
  return static_cast<int>(type == ControllerType::kPid ? G_P.size() : lag.K_P.size());
}

Vec Controller::InitialState(const Vec& e0) const {
  Vec x = Vec::Zero(StateSize());
  if (type == ControllerType::kPid) x.tail(m()) = e0;
  return x;
}

void Controller::Output(const double* xc, const double* e, double* u) const {
  LawOutput(*this, xc, e, u);
}

void Controller::Derivative(const double* xc, const double* e, double* xc_dot,
                            const double* u_star) const {
  LawDerivative(*this, xc, e, xc_dot, u_star);
}

// RK4 of the PID with back-calculation, stage by stage as the exported C runs it: with d = sat(w)
// - w, w = u* + v (v without u*), the integral's slope is e - g d (g = BackGain) and a stage's
// integral is formed as (I + c e) - (c g) d, c the stage's fraction of h (one multiplication on
// the path from one stage's integral to the next). The filter's stages are Rk4Step's.
void Controller::AdvanceBackCalculation(double* xc, const double* e, double dt, int substeps,
                                        const double* u_star) const {
  const int mm = m();
  const double h = dt / substeps, half = 0.5 * h, sixth = h / 6.0;
  for (int i = 0; i < mm; ++i) {
    const double g = BackGain(G_I[i], tracking_time[i]), L = limit[i], ei = e[i];
    const double pe = -G_P[i] * ei, ce_half = half * ei, ce_full = h * ei;
    const double cg_half = half * g, cg_full = h * g;
    double I = xc[i], w = xc[mm + i];
    for (int s = 0; s < substeps; ++s) {
      double yI = I, yw = w, kI[4], kw[4];
      for (int stage = 0; stage < 4; ++stage) {
        const double de = derivative_cutoff[i] * (ei - yw);
        const double v0 = pe - G_D[i] * de - G_I[i] * yI;
        const double v = u_star ? v0 + u_star[i] : v0;  // the input before the clamp
        double vs = v < -L ? -L : v;
        vs = L < vs ? L : vs;
        const double d = vs - v;
        kI[stage] = ei - g * d;
        kw[stage] = de;
        if (stage < 2) {
          yI = (I + ce_half) - cg_half * d;
          yw = w + half * de;
        } else if (stage == 2) {
          yI = (I + ce_full) - cg_full * d;
          yw = w + h * de;
        }
      }
      I += sixth * (kI[0] + 2.0 * (kI[1] + kI[2]) + kI[3]);
      w += sixth * (kw[0] + 2.0 * (kw[1] + kw[2]) + kw[3]);
    }
    xc[i] = I;
    xc[mm + i] = w;
  }
}

void Controller::Advance(double* xc, const double* e, double dt, int substeps,
                         const double* u_star) const {
  if (type == ControllerType::kPid && anti_windup == AntiWindup::kBackCalculation) {
    AdvanceBackCalculation(xc, e, dt, substeps, u_star);
    return;
  }
  LawAdvance(*this, xc, e, dt, substeps, u_star);
}

SampledController::SampledController(const Controller& controller, double dt)
    : c_(controller), dt_(dt), m_(controller.m()) {
  const Controller& c = controller;
  const int mm = m_;
  std::fill(z_seen_, z_seen_ + kMaxDof, std::numeric_limits<double>::quiet_NaN());
  // The same expressions as in Controller::Output and Advance, so the same numbers bit for bit:
  // -K_P e - K_I (x_c - e) reads -K_P as (-K_P) e, and the saturated gains are (-K_P) a1, K_I a2.
  switch (c.type) {
    case ControllerType::kLag:
      for (int i = 0; i < mm; ++i) {
        decay_[i] = std::exp(-c.lag.R_c[i] * c.lag.K_I[i] * dt);
        gain_[i] = -c.lag.K_P[i];
        gain_i_[i] = c.lag.K_I[i];
      }
      break;
    case ControllerType::kSaturatedLag:
      for (int i = 0; i < mm; ++i) {
        decay_[i] = std::exp(-c.lag.R_c[i] * c.lag.K_I[i] * c.alpha_2[i] * c.beta_2[i] * dt);
        gain_[i] = -c.lag.K_P[i] * c.alpha_1[i];
        gain_i_[i] = c.lag.K_I[i] * c.alpha_2[i];
        beta_1_[i] = c.beta_1[i];
        beta_2_[i] = c.beta_2[i];
      }
      break;
    case ControllerType::kPid:
      exact_ = c.anti_windup == AntiWindup::kNone;
      for (int i = 0; i < mm && exact_; ++i) decay_[i] = std::exp(-c.derivative_cutoff[i] * dt);
      break;
  }
}

void SampledController::Output(const double* xc, const double* e, double* u) {
  switch (c_.type) {
    case ControllerType::kLag:
      for (int i = 0; i < m_; ++i) u[i] = gain_[i] * e[i] - gain_i_[i] * (xc[i] - e[i]);
      return;
    case ControllerType::kSaturatedLag:
      for (int i = 0; i < m_; ++i) {
        if (!cached_[i] || e[i] != e_seen_[i] || std::signbit(e[i]) != std::signbit(e_seen_[i])) {
          cached_[i] = true, e_seen_[i] = e[i], tanh_e_[i] = LawTanh(beta_1_[i] * e[i]);
        }
        // LawStateTanh(z), its expm1 kept for the update of the same x_c and e (Advance).
        const double z = beta_2_[i] * (xc[i] - e[i]);
        const double t = pbtune_expm1(pbtune_sinh_arg(z));
        z_seen_[i] = z, expm1_z_[i] = t;
        u[i] = gain_[i] * tanh_e_[i] - gain_i_[i] * pbtune_tanh_of(z, t);
      }
      return;
    case ControllerType::kPid: c_.Output(xc, e, u); return;
  }
}

void SampledController::SetCompensation(const double* u_star) {
  compensated_ = u_star != nullptr;
  for (int i = 0; i < m_ && compensated_; ++i) u_star_[i] = u_star[i];
}

void SampledController::Advance(double* xc, const double* e) {
  const int mm = m_;
  if (!exact_) {
    c_.Advance(xc, e, dt_, Controller::kAdvanceSubsteps, compensated_ ? u_star_ : nullptr);
    return;
  }
  switch (c_.type) {
    case ControllerType::kLag:
      for (int i = 0; i < mm; ++i) xc[i] = e[i] + (xc[i] - e[i]) * decay_[i];
      return;
    case ControllerType::kSaturatedLag:
      for (int i = 0; i < mm; ++i) {
        // expm1(|z|) of the last Output when z is the same number (+0 and -0 give the same t).
        const double b = beta_2_[i], z = b * (xc[i] - e[i]);
        const double t = z == z_seen_[i] ? expm1_z_[i] : pbtune_expm1(pbtune_sinh_arg(z));
        xc[i] = SaturatedUpdateFrom(z, t, e[i], b, decay_[i]);
      }
      return;
    case ControllerType::kPid:
      for (int i = 0; i < mm; ++i) {
        xc[i] += e[i] * dt_;
        xc[mm + i] = e[i] + (xc[mm + i] - e[i]) * decay_[i];
      }
      return;
  }
}

double Controller::Storage(const double* xc, const double* e) const {
  double h = 0.0;
  const int mm = m();
  if (type == ControllerType::kLag) {
    for (int i = 0; i < mm; ++i) {
      const double z = xc[i] - e[i];
      h += 0.5 * (lag.K_P[i] * e[i] * e[i] + lag.K_I[i] * z * z);
    }
  } else if (type == ControllerType::kSaturatedLag) {
    // log cosh(x) = |x| + log1p(exp(-2|x|)) - log 2, stable for large |x|.
    auto logcosh = [](double x) {
      const double a = std::abs(x);
      return a + std::log1p(std::exp(-2.0 * a)) - std::log(2.0);
    };
    for (int i = 0; i < mm; ++i) {
      const double z = xc[i] - e[i];
      h += lag.K_P[i] * alpha_1[i] / beta_1[i] * logcosh(beta_1[i] * e[i]) +
           lag.K_I[i] * alpha_2[i] / beta_2[i] * logcosh(beta_2[i] * z);
    }
  }
  return h;
}

Vec Controller::SaturationBound() const {
  if (type == ControllerType::kSaturatedLag) {
    return (lag.K_P.array() * alpha_1.array() + lag.K_I.array() * alpha_2.array()).matrix();
  }
  return Vec::Constant(m(), std::numeric_limits<double>::infinity());
}

LagGains Controller::Linearised() const {
  if (type != ControllerType::kSaturatedLag) return lag;
  LagGains g;
  g.K_P = (lag.K_P.array() * alpha_1.array() * beta_1.array()).matrix();
  g.K_I = (lag.K_I.array() * alpha_2.array() * beta_2.array()).matrix();
  g.R_c = lag.R_c;
  return g;
}

void Controller::Validate() const {
  const int mm = m();
  if (mm < 1) throw InvalidParameter("type", -1, "the controller has no joints");
  if (type == ControllerType::kPid) {
    RequireNonNegative("G_P", G_P, mm);
    RequireNonNegative("G_D", G_D, mm);
    RequireNonNegative("G_I", G_I, mm);
    RequirePositive("derivative_cutoff", derivative_cutoff, mm);
    RequireSize("limit", limit, mm);
    for (int i = 0; i < mm; ++i) {
      if (!(limit[i] > 0.0)) {  // +inf (no actuator limit) is allowed
        throw InvalidParameter("limit", i, "limit of " + Joint(i) + " must be positive");
      }
    }
    if (anti_windup == AntiWindup::kBackCalculation) {
      RequirePositive("tracking_time", tracking_time, mm);
    }
    return;
  }
  ValidateLagGains(lag);
  RequireSize("K_I", lag.K_I, mm);
  RequireSize("R_c", lag.R_c, mm);
  for (int i = 0; i < mm; ++i) {
    if (type == ControllerType::kLag && !(lag.K_P[i] > lag.K_I[i])) {
      throw InvalidParameter("K_I", i,
                             "K_I of " + Joint(i) + " is " + Num(lag.K_I[i]) +
                                 "; a lag compensator needs K_P > K_I (K_P = " + Num(lag.K_P[i]) +
                                 ", i.e. alpha > 1)");
    }
  }
  if (type == ControllerType::kSaturatedLag) {
    RequirePositive("alpha_1", alpha_1, mm);
    RequirePositive("alpha_2", alpha_2, mm);
    RequirePositive("beta_1", beta_1, mm);
    RequirePositive("beta_2", beta_2, mm);
  }
}

Controller MakeLag(const LagGains& gains) {
  Controller c;
  c.type = ControllerType::kLag;
  c.lag = gains;
  return c;
}

Controller MakeSaturatedLag(const LagGains& gains, const Vec& alpha_1, const Vec& alpha_2,
                            const Vec& beta_1, const Vec& beta_2) {
  Controller c;
  c.type = ControllerType::kSaturatedLag;
  c.lag = gains;
  c.alpha_1 = alpha_1;
  c.alpha_2 = alpha_2;
  c.beta_1 = beta_1;
  c.beta_2 = beta_2;
  return c;
}

Controller MakePid(const Vec& G_P, const Vec& G_D, const Vec& G_I, const Vec& cutoff,
                   const Vec& limit, AntiWindup mode) {
  Controller c;
  c.type = ControllerType::kPid;
  c.G_P = G_P;
  c.G_D = G_D;
  c.G_I = G_I;
  c.derivative_cutoff = cutoff;
  c.limit = limit;
  c.anti_windup = mode;
  // Astrom-Hagglund's rule of thumb T_t = sqrt(T_i T_d), T_i = G_P/G_I, T_d = G_D/G_P.
  c.tracking_time = Vec(G_P.size());
  for (int i = 0; i < G_P.size(); ++i) {
    const double ti = G_I[i] > 0 ? G_P[i] / G_I[i] : 1.0;
    const double td = G_P[i] > 0 ? G_D[i] / G_P[i] : 0.0;
    c.tracking_time[i] = td > 0 ? std::sqrt(ti * td) : ti;
  }
  return c;
}

}  // namespace pbtune
