// The law as the simulator's continuous mode evaluates it at every RK4 stage: the output u (before
// the compensation and the clamp) and xdot_c from one inline call, bit for bit
// Controller::Output and Controller::Derivative (tested by controller_test). Those evaluate the
// same IEEE-754 operations in the same order; the products of gains they form first (their
// expressions read left to right: -K_P e - K_I z, (-R_c K_I) z, (-K_P a1) tanh(b1 e),
// ((-R_c K_I) a2) tanh(b2 z), z = x_c - e) are formed here once, from the same operands in the
// same order, so every product and sum is the same double. What it saves per stage: two
// out-of-line calls and their switches on the family, the gains' loads through Eigen vectors, and
// for the saturated law the second tanh(b2 z) (Output and Derivative need the same one). The
// saturated law's tanh is law_math.h's, inline (Controller's LawTanh and LawStateTanh call the
// same functions). The PID runs LawOutput and LawDerivative of controller_law.hpp, inline. Also
// Hbar for the recorded H_d (either mode), the lag's inline.
// Internal to pbtune_core (it includes src/control/law_math.h).
#pragma once

#include "control/law_math.h"
#include "pbtune/control/controller.hpp"
#include "pbtune/control/controller_law.hpp"

namespace pbtune {

class ContinuousLaw {
 public:
  // Keeps a reference to the controller (the PID's gains are read from it).
  explicit ContinuousLaw(const Controller& c) : c_(c), type_(c.type), m_(c.m()) {
    if (type_ == ControllerType::kPid) return;
    for (int i = 0; i < m_; ++i) {
      const double K_P = c.lag.K_P[i], K_I = c.lag.K_I[i], R_c = c.lag.R_c[i];
      if (type_ == ControllerType::kLag) {
        k_p_[i] = K_P;          // N m/rad
        gain_p_[i] = -K_P;      // N m/rad
        gain_i_[i] = K_I;       // N m/rad
        rate_[i] = -R_c * K_I;  // 1/s
      } else {
        gain_p_[i] = -K_P * c.alpha_1[i];                    // N m/rad times a1
        gain_i_[i] = K_I * c.alpha_2[i];                     // N m/rad times a2
        rate_[i] = -R_c * K_I * c.alpha_2[i];                // 1/s times a2
        beta_1_[i] = c.beta_1[i], beta_2_[i] = c.beta_2[i];  // 1/rad
      }
    }
  }

  // u (m entries, before u* and the clamp) and xc_dot (StateSize() entries) at state xc and
  // measured error e; u_star as Controller::Derivative's (the PID's anti-windup reads it). kM:
  // the number of joints when the caller knows it at compile time, 0 for the controller's.
  template <int kM>
#if defined(__GNUC__)
  __attribute__((always_inline))  // a few multiplications per joint: no call per RK4 stage
#endif
  void
  Evaluate(const double* xc, const double* e, const double* u_star, double* u,
           double* xc_dot) const {
    const int m = kM > 0 ? kM : m_;
    switch (type_) {
      case ControllerType::kLag:
        for (int i = 0; i < m; ++i) {
          const double z = xc[i] - e[i];
          u[i] = gain_p_[i] * e[i] - gain_i_[i] * z;
          xc_dot[i] = rate_[i] * z;
        }
        return;
      case ControllerType::kSaturatedLag:
        for (int i = 0; i < m; ++i) {
          const double z = beta_2_[i] * (xc[i] - e[i]);
          const double tanh_z = pbtune_tanh_of(z, pbtune_expm1(pbtune_sinh_arg(z)));
          u[i] = gain_p_[i] * pbtune_tanh(beta_1_[i] * e[i]) - gain_i_[i] * tanh_z;
          xc_dot[i] = rate_[i] * tanh_z;
        }
        return;
      case ControllerType::kPid:
        LawOutput(c_, xc, e, u);
        LawDerivative(c_, xc, e, xc_dot, u_star);
        return;
    }
  }

  // Hbar(e, x_c), J: Controller::Storage bit for bit (the lag's sum inline, the others its call).
  template <int kM>
  double Storage(const double* xc, const double* e) const {
    if (type_ != ControllerType::kLag) return c_.Storage(xc, e);
    const int m = kM > 0 ? kM : m_;
    double h = 0.0;
    for (int i = 0; i < m; ++i) {
      const double z = xc[i] - e[i];
      h += 0.5 * (k_p_[i] * e[i] * e[i] + gain_i_[i] * z * z);
    }
    return h;
  }

 private:
  const Controller& c_;
  const ControllerType type_;
  const int m_;
  // The lag laws' gain products (see above); unused for the PID.
  double k_p_[kMaxDof] = {};  // the lag's K_P
  double gain_p_[kMaxDof] = {};
  double gain_i_[kMaxDof] = {};
  double rate_[kMaxDof] = {};
  double beta_1_[kMaxDof] = {};
  double beta_2_[kMaxDof] = {};
};

}  // namespace pbtune
