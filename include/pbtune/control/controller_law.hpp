// The controllers' laws (controller.hpp: Output (22)/(30)/PID, Derivative, Advance) written once,
// templated on the scalar T. Controller::Output, Derivative and Advance are these for T = double
// (the same expressions, so the same results bit for bit); the linearisation (sim/linearise.hpp)
// instantiates them with a forward-mode dual number for the exact controller Jacobians. The gains
// stay double (they are not differentiated); the states, errors and outputs are T.
//
// The saturated law's tanh, sinh and asinh are, for double, pbtune's own (src/control/law_math.h,
// the text every C export carries), so that the simulator computes the exported law to the bit on
// any libm; for any other T they are tanh, sinh and asinh found by argument-dependent lookup, so T
// needs those and +, -, *, / and comparisons with double. Eigen's AutoDiffScalar has no asinh: its
// user supplies one (linearise.cpp does). The PID with back-calculation's Controller::Advance runs
// the exported C's operation order (Controller::AdvanceBackCalculation); LawAdvance is the same
// RK4 in Rk4Step's order.
#pragma once

#include <cmath>

#include "pbtune/control/controller.hpp"
#include "pbtune/control/rk4.hpp"

namespace pbtune {

// The saturated law's functions for double (controller.cpp): tanh, tanh of the lag state z from
// the same expm1 as its update's sinh(z), and the exact update e + asinh(sinh(b (x - e)) decay) /
// b.
double LawTanh(double z);
double LawStateTanh(double z);
double LawSaturatedUpdate(double x, double e, double b, double decay);

// The same for any other scalar (a dual number): the functions of T.
template <typename T>
T LawTanh(const T& z) {
  using std::tanh;
  return tanh(z);
}
template <typename T>
T LawStateTanh(const T& z) {
  using std::tanh;
  return tanh(z);
}
template <typename T>
T LawSaturatedUpdate(const T& x, const T& e, double b, double decay) {
  using std::asinh;
  using std::sinh;
  return e + asinh(sinh(b * (x - e)) * decay) / b;
}

// The back-calculation gain 1 / (G_I T_t) (0 when G_I = 0: no term), as the exported C's init
// computes it from back_divisor = G_I T_t (+inf when G_I = 0).
inline double BackGain(double G_I, double T_t) { return G_I > 0.0 ? 1.0 / (G_I * T_t) : 0.0; }

// u (before the actuator clamp) for state xc and measured error e (Controller::Output).
template <typename T>
inline void LawOutput(const Controller& c, const T* xc, const T* e, T* u) {
  const int mm = c.m();
  switch (c.type) {
    case ControllerType::kLag:
      for (int i = 0; i < mm; ++i) u[i] = -c.lag.K_P[i] * e[i] - c.lag.K_I[i] * (xc[i] - e[i]);
      return;
    case ControllerType::kSaturatedLag:
      for (int i = 0; i < mm; ++i) {
        u[i] = -c.lag.K_P[i] * c.alpha_1[i] * LawTanh(T(c.beta_1[i] * e[i])) -
               c.lag.K_I[i] * c.alpha_2[i] * LawStateTanh(T(c.beta_2[i] * (xc[i] - e[i])));
      }
      return;
    case ControllerType::kPid:
      for (int i = 0; i < mm; ++i) {
        const T de = c.derivative_cutoff[i] * (e[i] - xc[mm + i]);
        u[i] = -c.G_P[i] * e[i] - c.G_D[i] * de - c.G_I[i] * xc[i];
      }
      return;
  }
}

// xdot_c for state xc and measured error e (Controller::Derivative). u_star: the static
// compensation the input adds (m entries) or null; the PID's anti-windup tests w = u* + v
// against the limit, d = sat(w) - w (null: w = v, the arithmetic of the law without u*).
template <typename T>
inline void LawDerivative(const Controller& c, const T* xc, const T* e, T* xc_dot,
                          const double* u_star = nullptr) {
  const int mm = c.m();
  switch (c.type) {
    case ControllerType::kLag:
      for (int i = 0; i < mm; ++i) xc_dot[i] = -c.lag.R_c[i] * c.lag.K_I[i] * (xc[i] - e[i]);
      return;
    case ControllerType::kSaturatedLag:
      for (int i = 0; i < mm; ++i) {
        xc_dot[i] = -c.lag.R_c[i] * c.lag.K_I[i] * c.alpha_2[i] *
                    LawStateTanh(T(c.beta_2[i] * (xc[i] - e[i])));
      }
      return;
    case ControllerType::kPid:
      for (int i = 0; i < mm; ++i) {
        const T de = c.derivative_cutoff[i] * (e[i] - xc[mm + i]);
        xc_dot[mm + i] = de;
        xc_dot[i] = e[i];
        if (c.anti_windup == AntiWindup::kNone) continue;
        const T v = -c.G_P[i] * e[i] - c.G_D[i] * de - c.G_I[i] * xc[i];
        const T u = u_star ? T(v + u_star[i]) : v;  // the input before the clamp
        const T lo = T(-c.limit[i]), hi = T(c.limit[i]);
        const T us = u < lo ? lo : (hi < u ? hi : u);  // std::clamp(u, lo, hi)
        if (c.anti_windup == AntiWindup::kClamping) {
          // Stop integrating while saturated and integration would push deeper (du/dt = -G_I e).
          if ((u > c.limit[i] && -c.G_I[i] * e[i] > 0.0) ||
              (u < -c.limit[i] && -c.G_I[i] * e[i] < 0.0)) {
            xc_dot[i] = T(0.0);
          }
        } else {
          xc_dot[i] = e[i] - BackGain(c.G_I[i], c.tracking_time[i]) * (us - u);
        }
      }
      return;
  }
}

// GCC 12 flags RK4's stage arrays of dual numbers (which have no default value) passed on by
// pointer as "maybe uninitialized"; every entry read (the first StateSize()) is written first.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// The state after dt seconds with the error held at e (Controller::Advance: the exact update
// where one exists, else RK4 over `substeps` pieces); u_star as LawDerivative.
template <typename T>
inline void LawAdvance(const Controller& c, T* xc, const T* e, double dt, int substeps,
                       const double* u_star = nullptr) {
  const int mm = c.m();
  switch (c.type) {
    case ControllerType::kLag:
      for (int i = 0; i < mm; ++i) {
        xc[i] = e[i] + (xc[i] - e[i]) * std::exp(-c.lag.R_c[i] * c.lag.K_I[i] * dt);
      }
      return;
    case ControllerType::kSaturatedLag:
      for (int i = 0; i < mm; ++i) {
        const double b = c.beta_2[i];
        xc[i] = LawSaturatedUpdate(xc[i], e[i], b,
                                   std::exp(-c.lag.R_c[i] * c.lag.K_I[i] * c.alpha_2[i] * b * dt));
      }
      return;
    case ControllerType::kPid:
      if (c.anti_windup == AntiWindup::kNone) {
        for (int i = 0; i < mm; ++i) {
          xc[i] += e[i] * dt;
          xc[mm + i] = e[i] + (xc[mm + i] - e[i]) * std::exp(-c.derivative_cutoff[i] * dt);
        }
        return;
      }
      break;
  }
  // RK4 on the controller alone (the error is held, so it does not couple to the plant).
  const int ns = c.StateSize();
  const double h = dt / substeps;
  const auto derivative = [&](const T* y, T* ydot) { LawDerivative(c, y, e, ydot, u_star); };
  T k1[2 * kMaxDof];
  for (int s = 0; s < substeps; ++s) {
    LawDerivative(c, static_cast<const T*>(xc), e, k1, u_star);
    Rk4Step<2 * kMaxDof>(ns, static_cast<const T*>(xc), static_cast<const T*>(k1), h, derivative,
                         xc);
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace pbtune
