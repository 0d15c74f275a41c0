// Controllers: the maps (24) <-> (29), the frequency response (24), the storage function and
// law (10)-(11), the bound (32), the linearisation (34), the exact sampled update, validation.
#include "pbtune/control/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <random>

#include "control/continuous_law.hpp"
#include "control/law_math.h"
#include "pbtune/control/rk4.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

using test::ErrorOf;
using test::ExpectRoundTrip;
using test::V2;

TEST(LagMaps, ShapeAndGainsAreInverse) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> K(0.05, 5.0), T(0.05, 5.0), a(1.001, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    const LagShape s{V2(K(rng), K(rng)), V2(T(rng), T(rng)), V2(a(rng), a(rng))};
    const LagGains g = GainsFromShape(s);
    const LagShape back = ShapeFromGains(g);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(back.K[i], s.K[i], 1e-12 * s.K[i]);
      EXPECT_NEAR(back.T[i], s.T[i], 1e-10 * s.T[i]);
      EXPECT_NEAR(back.alpha[i], s.alpha[i], 1e-10 * s.alpha[i]);
      // (29) in closed form.
      EXPECT_DOUBLE_EQ(g.K_P[i], s.K[i]);
      EXPECT_NEAR(g.K_I[i], (s.alpha[i] - 1) / s.alpha[i] * s.K[i], 1e-15);
      EXPECT_NEAR(g.R_c[i], 1.0 / ((s.alpha[i] - 1) * s.T[i] * s.K[i]), 1e-9 * g.R_c[i]);
    }
  }
}

TEST(LagMaps, PaperExperimentOneRed) {
  // K = (0.4, 0.6), T = (0.4, 0.2), alpha = (1.7, 1.01): K_I = 0.7/1.7 * 0.4, R_c =
  // 1/(0.7*0.4*0.4).
  const LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  EXPECT_NEAR(g.K_I[0], 0.164705882352941, 1e-14);
  EXPECT_NEAR(g.R_c[0], 8.928571428571429, 1e-12);
  EXPECT_NEAR(g.K_I[1], 0.00594059405940594, 1e-15);
  EXPECT_NEAR(g.R_c[1], 833.333333333333, 1e-8);
}

// Drives the controller with e(t) = sin(w t) (exact RK4 on its own state) and measures the
// first harmonic of u over whole periods after the transient.
std::complex<double> MeasuredResponse(const Controller& c, int joint, double w) {
  const int m = c.m();
  const double period = 2 * M_PI / w;
  const double slowest = 1.0 / (c.lag.R_c[joint] * c.lag.K_I[joint]);  // pole time constant
  const int settle_periods = static_cast<int>(std::ceil(30 * slowest / period)) + 2;
  const int measure_periods = 4;
  const int steps_per_period = 4000;
  const double h = period / steps_per_period;
  std::vector<double> xc(c.StateSize(), 0.0), k1(xc.size()), k2(xc.size()), k3(xc.size()),
      k4(xc.size()), tmp(xc.size());
  std::vector<double> e(m, 0.0), u(m, 0.0);
  auto deriv = [&](const std::vector<double>& x, double t, std::vector<double>& out) {
    std::fill(e.begin(), e.end(), 0.0);
    e[joint] = std::sin(w * t);
    c.Derivative(x.data(), e.data(), out.data());
  };
  std::complex<double> acc = 0;
  const int total = (settle_periods + measure_periods) * steps_per_period;
  for (int k = 0; k < total; ++k) {
    const double t = k * h;
    if (k >= settle_periods * steps_per_period) {
      std::fill(e.begin(), e.end(), 0.0);
      e[joint] = std::sin(w * t);
      c.Output(xc.data(), e.data(), u.data());
      acc += u[joint] * std::exp(std::complex<double>(0, -w * t)) * h;
    }
    deriv(xc, t, k1);
    for (size_t i = 0; i < xc.size(); ++i) tmp[i] = xc[i] + 0.5 * h * k1[i];
    deriv(tmp, t + 0.5 * h, k2);
    for (size_t i = 0; i < xc.size(); ++i) tmp[i] = xc[i] + 0.5 * h * k2[i];
    deriv(tmp, t + 0.5 * h, k3);
    for (size_t i = 0; i < xc.size(); ++i) tmp[i] = xc[i] + h * k3[i];
    deriv(tmp, t + h, k4);
    for (size_t i = 0; i < xc.size(); ++i) xc[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  // u = Re(U e^{jwt}) with e = sin(wt) = Re(-j e^{jwt}): U/E = acc * 2 / (T_meas) / (-j).
  const std::complex<double> U = acc * 2.0 / (measure_periods * period);
  return U / std::complex<double>(0, -1);
}

TEST(LagFrequencyResponse, SimulatedSineMatchesTransferFunction24) {
  const LagShape shape{V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 3.0)};
  const Controller c = MakeLag(GainsFromShape(shape));
  for (int joint = 0; joint < 2; ++joint) {
    const double T = shape.T[joint], a = shape.alpha[joint], K = shape.K[joint];
    // Below the pole, between pole and zero, above the zero.
    for (double w : {0.1 / (a * T), 1.0 / (std::sqrt(a) * T), 10.0 / T}) {
      const std::complex<double> s(0, w);
      const std::complex<double> G = K * (T * s + 1.0) / (a * T * s + 1.0);
      const std::complex<double> measured = -MeasuredResponse(c, joint, w);  // U = -G E
      EXPECT_NEAR(std::abs(measured), std::abs(G), 1e-3 * std::abs(G)) << "w = " << w;
      EXPECT_NEAR(std::arg(measured), std::arg(G), 1e-3) << "w = " << w;
    }
  }
}

TEST(Storage, LawIsMinusGradientOfHbarAsIn11) {
  // u = -grad_{q_a} Hbar - 2 grad_{x_c} Hbar, xdot_c = -R_c grad_{x_c} Hbar (10)-(11).
  const LagGains g = GainsFromShape({V2(0.15, 1.2), V2(2.0, 1.0), V2(1.7, 1.01)});
  const std::vector<Controller> laws = {
      MakeLag(g), MakeSaturatedLag(g, V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8))};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  for (const Controller& c : laws) {
    for (int trial = 0; trial < 20; ++trial) {
      double e[2] = {d(rng), d(rng)}, xc[2] = {d(rng), d(rng)}, u[2], xdot[2];
      c.Output(xc, e, u);
      c.Derivative(xc, e, xdot);
      for (int i = 0; i < 2; ++i) {
        const double h = 1e-6;
        double ep[2] = {e[0], e[1]}, em[2] = {e[0], e[1]}, xp[2] = {xc[0], xc[1]},
               xm[2] = {xc[0], xc[1]};
        ep[i] += h, em[i] -= h, xp[i] += h, xm[i] -= h;
        const double dHde = (c.Storage(xc, ep) - c.Storage(xc, em)) / (2 * h);
        const double dHdx = (c.Storage(xp, e) - c.Storage(xm, e)) / (2 * h);
        EXPECT_NEAR(u[i], -dHde - 2 * dHdx, 1e-7) << ToString(c.type);
        EXPECT_NEAR(xdot[i], -c.lag.R_c[i] * dHdx, 1e-6 * (1 + std::abs(xdot[i])));
      }
    }
  }
}

TEST(SaturatedLag, OutputNeverExceedsBound32) {
  const LagGains g = GainsFromShape({V2(0.15, 1.2), V2(2.0, 1.0), V2(1.7, 1.01)});
  const Controller c = MakeSaturatedLag(g, V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8));
  const Vec bound = c.SaturationBound();
  // The paper's Exp. 2 values: 0.15*1.7 + 0.0618*4 = 0.502 and 1.2*0.29 + 0.0119*0.7 = 0.356 N m.
  EXPECT_NEAR(bound[0], 0.15 * 1.7 + 0.15 * 0.7 / 1.7 * 4.0, 1e-12);
  EXPECT_NEAR(bound[1], 1.2 * 0.29 + 1.2 * 0.01 / 1.01 * 0.7, 1e-12);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1e3, 1e3);
  for (int trial = 0; trial < 1000; ++trial) {
    double e[2] = {d(rng), d(rng)}, xc[2] = {d(rng), d(rng)}, u[2];
    c.Output(xc, e, u);
    for (int i = 0; i < 2; ++i) EXPECT_LE(std::abs(u[i]), bound[i] * (1 + 1e-15));
  }
}

TEST(SaturatedLag, SmallSignalsFollowTheLinearisation34) {
  const LagGains g = GainsFromShape({V2(0.15, 1.2), V2(2.0, 1.0), V2(1.7, 1.01)});
  const Controller sat =
      MakeSaturatedLag(g, V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8));
  const Controller lin = MakeLag(sat.Linearised());
  EXPECT_NEAR(lin.lag.K_P[0], 0.15 * 1.7 * 0.8, 1e-15);
  double e[2] = {1e-5, -2e-5}, xc[2] = {3e-5, 1e-5}, us[2], ul[2], xs[2], xl[2];
  sat.Output(xc, e, us), lin.Output(xc, e, ul);
  sat.Derivative(xc, e, xs), lin.Derivative(xc, e, xl);
  // tanh(z) = z (1 - z^2/3 + ...): relative error (beta z)^2 / 3 <= (2.8 * 4e-5)^2 / 3 = 4e-9.
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(us[i], ul[i], 5e-9 * std::abs(ul[i]));
    EXPECT_NEAR(xs[i], xl[i], 5e-9 * std::abs(xl[i]));
  }
}

// Advance (the sampled controller's update) against fine RK4 on the same held error.
TEST(Advance, ExactUpdateMatchesFineIntegration) {
  const LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  std::vector<Controller> laws = {
      MakeLag(g), MakeSaturatedLag(g, V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8)),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35)),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35),
              AntiWindup::kBackCalculation)};
  for (const Controller& c : laws) {
    const double e[2] = {0.3, -0.7};
    std::vector<double> exact = {0.1, -0.2, 0.05, 0.0}, fine = exact;
    exact.resize(c.StateSize()), fine.resize(c.StateSize());
    const double dt = 1e-3;  // one period of the 1 kHz loop
    c.Advance(exact.data(), e, dt);
    c.Advance(fine.data(), e, dt, 2000);  // 2000 RK4 substeps for the non-closed-form cases
    // Reference: the explicit midpoint rule on Derivative with a tiny step.
    std::vector<double> x = {0.1, -0.2, 0.05, 0.0}, k(4);
    x.resize(c.StateSize());
    const int steps = 20000;
    for (int s = 0; s < steps; ++s) {
      c.Derivative(x.data(), e, k.data());
      std::vector<double> mid = x;
      for (int i = 0; i < c.StateSize(); ++i) mid[i] += 0.5 * dt / steps * k[i];
      c.Derivative(mid.data(), e, k.data());
      for (int i = 0; i < c.StateSize(); ++i) x[i] += dt / steps * k[i];
    }
    for (int i = 0; i < c.StateSize(); ++i) {
      EXPECT_NEAR(exact[i], x[i], 1e-9) << ToString(c.type) << " state " << i;
      EXPECT_NEAR(fine[i], x[i], 1e-9) << ToString(c.type) << " state " << i;
    }
  }
}

// The sampled law (decay factors once per run, tanh(b1 e) reused, the saturated output's expm1
// reused by the update of the same state) is Output and Advance bit for bit, over a random
// sequence of quantised errors in which a joint's reading often repeats; every third sample
// advances without an output first, so the update cannot lean on a stale expm1.
TEST(SampledController, IsOutputAndAdvanceBitForBit) {
  const LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  const std::vector<Controller> laws = {
      MakeLag(g), MakeSaturatedLag(g, V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8)),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35)),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35), AntiWindup::kClamping),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35),
              AntiWindup::kBackCalculation)};
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> counts(-3, 3);
  const double dt = 1e-3, r = 2 * M_PI / 4096;
  for (const Controller& c : laws) {
    SampledController sampled(c, dt);
    std::vector<double> x(c.StateSize(), 0.02), y = x;
    for (int k = 0; k < 500; ++k) {
      const double e[2] = {r * counts(rng), r * counts(rng) - 0.5};
      double u_ref[2], u[2];
      if (k % 3 != 1) {
        c.Output(x.data(), e, u_ref);
        sampled.Output(y.data(), e, u);
        for (int i = 0; i < 2; ++i) ASSERT_EQ(u[i], u_ref[i]) << ToString(c.type) << " k " << k;
      }
      c.Advance(x.data(), e, dt);
      sampled.Advance(y.data(), e);
      for (int i = 0; i < c.StateSize(); ++i)
        ASSERT_EQ(y[i], x[i]) << ToString(c.type) << " k " << k;
    }
  }
}

// The continuous mode's law (one inline evaluation per RK4 stage, the saturated law's tanh(b2 z)
// shared by u and xdot_c) is Output and Derivative bit for bit (and its Storage, Hbar), for every
// family, with and without u*, on random states and errors that reach the saturations (|b z| beyond
// 20 and 709, PID inputs beyond the limit), with the number of joints known at compile time (2) and
// not (3).
TEST(ContinuousLaw, IsOutputAndDerivativeBitForBit) {
  const Vec three = Vec::Constant(3, 1.0);
  const LagGains g2 = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  const LagGains g3 = GainsFromShape(
      {Vec::LinSpaced(3, 0.3, 2.0), Vec::LinSpaced(3, 0.1, 0.5), Vec::LinSpaced(3, 1.2, 3.0)});
  const Vec cut = Vec::Constant(3, 100.0), lim = Vec::LinSpaced(3, 0.3, 0.9);
  const std::vector<Controller> laws = {
      MakeLag(g2),
      MakeSaturatedLag(g2, V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8)),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35)),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35), AntiWindup::kClamping),
      MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35),
              AntiWindup::kBackCalculation),
      MakeLag(g3),
      MakeSaturatedLag(g3, 1.5 * three, 0.5 * three, 30.0 * three, 400.0 * three),
      MakePid(three, 0.1 * three, 0.5 * three, cut, lim, AntiWindup::kBackCalculation)};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  const auto same = [](double a, double b) {
    return a == b && std::signbit(a) == std::signbit(b) && std::isfinite(a);
  };
  for (const Controller& c : laws) {
    const ContinuousLaw law(c);
    const int m = c.m(), nc = c.StateSize();
    const double u_star[3] = {0.2, -0.3, 0.1};
    for (int k = 0; k < 2000; ++k) {
      double xc[6], e[3], u_ref[3], d_ref[6], u[3], d[6];
      for (int i = 0; i < nc; ++i) xc[i] = value(rng);
      for (int i = 0; i < m; ++i) e[i] = k % 7 == 0 ? xc[i] : value(rng);  // z = 0 too
      const double* us = k % 2 ? u_star : nullptr;
      c.Output(xc, e, u_ref);
      c.Derivative(xc, e, d_ref, us);
      if (m == 2) {
        law.Evaluate<2>(xc, e, us, u, d);
      } else {
        law.Evaluate<0>(xc, e, us, u, d);
      }
      for (int i = 0; i < m; ++i) ASSERT_TRUE(same(u[i], u_ref[i])) << ToString(c.type) << " " << k;
      for (int i = 0; i < nc; ++i)
        ASSERT_TRUE(same(d[i], d_ref[i])) << ToString(c.type) << " " << k;
      if (!c.IsPassive()) continue;
      const double h = m == 2 ? law.Storage<2>(xc, e) : law.Storage<0>(xc, e);
      ASSERT_TRUE(same(h, c.Storage(xc, e))) << ToString(c.type) << " " << k;
    }
  }
}

// The saturated law's own functions (control/law_math.h) against long double, in ulp of the
// correctly rounded value, over 4e-18 .. 1e3 (log-uniform, both signs where the function is odd):
// the bounds its header states.
double Ulps(double x, long double exact) {
  const double r = static_cast<double>(exact);
  const double ulp = std::nextafter(std::abs(r), INFINITY) - std::abs(r);
  return static_cast<double>(std::abs(static_cast<long double>(x) - exact) / ulp);
}

TEST(LawMath, WithinTheStatedUlpOfTheExactFunctions) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> lg(std::log(4e-18), std::log(1e3));
  double expm1_err = 0, log1p_err = 0, tanh_err = 0, sinh_err = 0, tanh_of_err = 0, asinh_err = 0;
  for (int n = 0; n < 200000; ++n) {
    const double a = std::exp(lg(rng)), x = n % 2 ? -a : a;
    const long double al = a, xl = x;
    const double t = pbtune_expm1(pbtune_sinh_arg(x));
    expm1_err = std::max(expm1_err,
                         Ulps(pbtune_expm1(std::min(a, 709.0)), std::expm1(std::min(al, 709.0L))));
    log1p_err = std::max(log1p_err, Ulps(pbtune_log1p(a), std::log1p(al)));
    tanh_err = std::max(tanh_err, Ulps(pbtune_tanh(x), std::tanh(xl)));
    if (a <= 709.0) sinh_err = std::max(sinh_err, Ulps(pbtune_sinh_from(t), std::sinh(al)));
    tanh_of_err = std::max(tanh_of_err, Ulps(pbtune_tanh_of(x, t), std::tanh(xl)));
    asinh_err = std::max(asinh_err, Ulps(pbtune_log1p(pbtune_asinh_arg(a)), std::asinh(al)));
  }
  EXPECT_LE(expm1_err, 2.0);
  EXPECT_LE(log1p_err, 1.5);
  EXPECT_LE(tanh_err, 2.5);
  EXPECT_LE(sinh_err, 3.0);
  EXPECT_LE(tanh_of_err, 3.5);
  EXPECT_LE(asinh_err, 3.0);
  std::cout << "law_math ulp: expm1 " << expm1_err << ", log1p " << log1p_err << ", tanh "
            << tanh_err << ", sinh " << sinh_err << ", tanh of the state " << tanh_of_err
            << ", asinh " << asinh_err << "\n";
  // Exact where the functions are: 0 maps to 0, saturation to +-1, the odd symmetry.
  EXPECT_EQ(pbtune_expm1(0.0), 0.0);
  EXPECT_EQ(pbtune_log1p(0.0), 0.0);
  EXPECT_EQ(pbtune_tanh(25.0), 1.0);
  EXPECT_EQ(pbtune_tanh(-1e300), -1.0);
  EXPECT_EQ(pbtune_tanh(-0.3), -pbtune_tanh(0.3));
  // sinh beyond 709 is sinh(709) (finite), and asinh of it log(2 sinh(709)) = 709 to 1 ulp.
  const double big = pbtune_sinh_from(pbtune_expm1(pbtune_sinh_arg(800.0)));
  EXPECT_TRUE(std::isfinite(big));
  EXPECT_NEAR(pbtune_log1p(pbtune_asinh_arg(big)), 709.0, 2e-13);
  EXPECT_TRUE(std::isnan(pbtune_tanh(NAN)));
}

// The sampled laws whose arithmetic is pbtune's own are the textbook expressions to rounding:
// the saturated lag's output and update against glibc's tanh, sinh and asinh, the
// back-calculation PID's RK4 against Rk4Step on the slope with a division by G_I T_t.
TEST(LawMath, SampledLawsAreTheTextbookExpressionsToRounding) {
  const LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  const Controller sat =
      MakeSaturatedLag(g, V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8));
  const Controller pid = MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 400), V2(0.5, 0.35),
                                 AntiWindup::kBackCalculation);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  const double dt = 1e-3;
  double du = 0, dx = 0, dpid = 0;
  int saturated = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double e[2] = {d(rng), d(rng)};
    double x[2] = {d(rng), d(rng)}, u[2];
    sat.Output(x, e, u);
    double ref[2];
    for (int i = 0; i < 2; ++i) {
      const double b = sat.beta_2[i];
      const double u_ref = -sat.lag.K_P[i] * sat.alpha_1[i] * std::tanh(sat.beta_1[i] * e[i]) -
                           sat.lag.K_I[i] * sat.alpha_2[i] * std::tanh(b * (x[i] - e[i]));
      du = std::max(du, std::abs(u[i] - u_ref));
      ref[i] =
          e[i] + std::asinh(std::sinh(b * (x[i] - e[i])) *
                            std::exp(-sat.lag.R_c[i] * sat.lag.K_I[i] * sat.alpha_2[i] * b * dt)) /
                     b;
    }
    sat.Advance(x, e, dt);
    for (int i = 0; i < 2; ++i) dx = std::max(dx, std::abs(x[i] - ref[i]) / (1 + std::abs(ref[i])));
    // PID: states from far inside to far beyond the limit.
    double xp[4] = {5 * d(rng), 5 * d(rng), d(rng), d(rng)}, xr[4];
    std::copy(xp, xp + 4, xr);
    const auto slope = [&](const double* y, double* ydot) {
      for (int i = 0; i < 2; ++i) {
        const double de = pid.derivative_cutoff[i] * (e[i] - y[2 + i]);
        const double v = -pid.G_P[i] * e[i] - pid.G_D[i] * de - pid.G_I[i] * y[i];
        const double vs = std::clamp(v, -pid.limit[i], pid.limit[i]);
        saturated += vs != v;
        ydot[i] = e[i] - (vs - v) / (pid.G_I[i] * pid.tracking_time[i]);
        ydot[2 + i] = de;
      }
    };
    const double h = dt / Controller::kAdvanceSubsteps;
    for (int s = 0; s < Controller::kAdvanceSubsteps; ++s) {
      double k1[4];
      slope(xr, k1);
      Rk4Step<4>(4, xr, k1, h, slope, xr);
    }
    pid.Advance(xp, e, dt);
    for (int j = 0; j < 4; ++j)
      dpid = std::max(dpid, std::abs(xp[j] - xr[j]) / (1 + std::abs(xr[j])));
  }
  EXPECT_GT(saturated, 10000);  // the anti-windup term is exercised
  EXPECT_LE(du, 1e-15);
  EXPECT_LE(dx, 2e-15);
  EXPECT_LE(dpid, 2e-15);
  std::cout << "against the textbook expressions: saturated lag |du| " << du << " N m, |dx| " << dx
            << " (relative), back-calculation PID |dx| " << dpid << " (relative)\n";
}

TEST(Pid, ProportionalDerivativeIntegralTermsAndSaturationAwareness) {
  const Controller c = MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(0.5, 0.35));
  // Filter at e (no derivative kick), integral 2: u = -G_P e - G_I * 2.
  const double e[2] = {-1.0, 1.0};
  const Vec x0 = c.InitialState(V2(-1.0, 1.0));
  double xc[4] = {2.0, -2.0, x0[2], x0[3]}, u[2];
  c.Output(xc, e, u);
  EXPECT_DOUBLE_EQ(u[0], 1.5 - 0.8);
  EXPECT_DOUBLE_EQ(u[1], -4.0 + 2.0);
  // Clamping anti-windup stops integrating while saturated in the direction of the error.
  Controller clamp = c;
  clamp.anti_windup = AntiWindup::kClamping;
  double big_e[2] = {-1.0, 1.0}, xdot[4];
  double wound[4] = {-2.0, 2.0, -1.0, 1.0};  // u = 1.5 + 0.8 > 0.5, integrating e < 0 raises u
  clamp.Derivative(wound, big_e, xdot);
  EXPECT_EQ(xdot[0], 0.0);
  c.Derivative(wound, big_e, xdot);
  EXPECT_EQ(xdot[0], -1.0);
}

TEST(Validation, RulesNameJointAndRule) {
  EXPECT_NE(ErrorOf<InvalidParameter>([] {
              GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 0.9)});
            }).find("alpha of joint 2 is 0.9; a lag compensator needs alpha > 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf<InvalidParameter>([] {
              GainsFromShape({V2(-0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.1)});
            }).find("K of joint 1 is -0.4; it must be positive"),
            std::string::npos);
  EXPECT_NE(ErrorOf<InvalidParameter>([] {
              GainsFromShape({V2(0.4, 0.6), V2(0.0, 0.2), V2(1.7, 1.1)});
            }).find("T of joint 1 is 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf<InvalidParameter>([] {
              MakeLag({V2(0.4, 0.6), V2(0.5, 0.1), V2(1, 1)}).Validate();
            }).find("K_I of joint 1 is 0.5; a lag compensator needs K_P > K_I"),
            std::string::npos);
  EXPECT_NE(ErrorOf<InvalidParameter>([] {
              const LagGains g{V2(0.4, 0.6), V2(0.1, 0.1), V2(1, 1)};
              MakeSaturatedLag(g, V2(1, 1), V2(1, -1), V2(1, 1), V2(1, 1)).Validate();
            }).find("alpha_2 of joint 2 is -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf<InvalidParameter>([] {
              MakePid(V2(1, -1), V2(1, 1), V2(1, 1), V2(100, 100), V2(1, 1)).Validate();
            }).find("G_P of joint 2 is -1; it must be >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf<InvalidParameter>([] {
              MakePid(V2(1, 1), V2(1, 1), V2(1, 1), V2(0, 100), V2(1, 1)).Validate();
            }).find("derivative_cutoff of joint 1 is 0"),
            std::string::npos);
}

TEST(EnumNames, ControllerFamiliesAndAntiWindupRoundTrip) {
  ExpectRoundTrip(kControllerTypeNames, static_cast<const char* (*)(ControllerType)>(&ToString),
                  &ParseControllerType);
  ExpectRoundTrip(kAntiWindupNames, static_cast<const char* (*)(AntiWindup)>(&ToString),
                  &ParseAntiWindup);
  // Three families and three modes: the last enumerator is in each table.
  EXPECT_EQ(std::size(kControllerTypeNames), 3u);
  EXPECT_STREQ(ToString(ControllerType::kPid), "pid");
  EXPECT_EQ(std::size(kAntiWindupNames), 3u);
  EXPECT_STREQ(ToString(AntiWindup::kBackCalculation), "back_calculation");
  EXPECT_EQ(NamesIn(kControllerTypeNames), "lag, saturated_lag or pid");
  EXPECT_EQ(NamesIn(kAntiWindupNames), "none, clamping or back_calculation");
}

}  // namespace
}  // namespace pbtune
