// Frequency analysis (analyze/analyze.hpp): the compensator's Bode data against the closed forms
// of (24), the phase-lag extremum against its formula, margins on loops with analytic answers,
// the linearisation against finite differences of the nonlinear closed loop, and the CLI.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "pbtune/analyze/analyze.hpp"
#include "pbtune/sim/linearise.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;
using test::V1;
using test::V2;
constexpr double kPi = 3.14159265358979323846;

// The paper's Experiment 2 saturated lag (its Section IV; configs/paper/exp2_satlag.yaml).
Controller PaperSaturatedLag() {
  LagShape s{V2(0.15, 1.2), V2(2.0, 1.0), V2(1.7, 1.01)};
  return MakeSaturatedLag(GainsFromShape(s), V2(1.7, 0.29), V2(4.0, 0.7), V2(0.8, 2.8),
                          V2(0.8, 2.8));
}
Controller PaperLag() {
  return MakeLag(GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)}));
}

double Rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

TEST(LagBode, MagnitudeAndPhaseMatchTheClosedFormAtManyFrequencies) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> logu(-3.0, 3.0);
  for (const auto& [K, T, alpha] :
       {std::tuple{0.4, 0.4, 1.7}, {0.6, 0.2, 1.01}, {1.2, 78.9, 1.0001717}, {3.0, 0.05, 40.0}}) {
    for (int k = 0; k < 400; ++k) {
      const double w = std::pow(10.0, logu(rng)) / T;
      const std::complex<double> g = LagResponse(K, T, alpha, w);
      const double mag =
          K * std::sqrt(1 + w * w * T * T) / std::sqrt(1 + w * w * alpha * alpha * T * T);
      // atan(w T) - atan(alpha w T), by the difference formula (no cancellation; |phase| < pi/2).
      const double phase = std::atan(-(alpha - 1) * w * T / (1 + alpha * w * w * T * T));
      EXPECT_LT(Rel(std::abs(g), mag), 1e-12) << K << " " << T << " " << alpha << " w=" << w;
      EXPECT_LT(Rel(std::arg(g), phase), 1e-12) << K << " " << T << " " << alpha << " w=" << w;
    }
    EXPECT_LT(Rel(std::abs(LagResponse(K, T, alpha, 1e-12 / T)), K), 1e-12) << "DC gain K";
    EXPECT_LT(Rel(std::abs(LagResponse(K, T, alpha, 1e12 / T)), K / alpha), 1e-9)
        << "HF gain K/alpha";
  }
}

TEST(LagBode, LargestLagMatchesItsFormulaAndADenseGrid) {
  for (const auto& [K, T, alpha] :
       {std::tuple{0.4, 0.4, 1.7}, {0.6, 0.2, 1.01}, {1.0, 1.0, 10.0}, {2.0, 3.0, 100.0}}) {
    const LagFeatures f = LagFeaturesOf(K, T, alpha);
    EXPECT_DOUBLE_EQ(f.max_lag_frequency, 1.0 / (T * std::sqrt(alpha)));
    EXPECT_DOUBLE_EQ(f.max_lag, -std::asin((alpha - 1) / (alpha + 1)));
    // The formula is the phase of (24) at its frequency.
    const std::complex<double> gm = LagResponse(K, T, alpha, f.max_lag_frequency);
    EXPECT_LT(Rel(std::arg(gm), f.max_lag), 1e-12);
    EXPECT_LT(Rel(std::abs(gm), f.gain_at_max_lag), 1e-12);
    // A dense grid (2000 points per decade) never lags more, and its most lagging point lies
    // within one grid step of w_m.
    const std::vector<double> grid = LogGrid(f.pole_frequency / 100, f.zero_frequency * 100, 2000);
    double worst = 0.0, at = 0.0;
    for (double w : grid) {
      const double ph = std::arg(LagResponse(K, T, alpha, w));
      EXPECT_GE(ph, f.max_lag - 1e-15);
      if (ph < worst) worst = ph, at = w;
    }
    EXPECT_LT(std::abs(std::log10(at / f.max_lag_frequency)), 1.0 / 2000 + 1e-12);
    EXPECT_LT(worst - f.max_lag, 1e-6);
  }
}

TEST(LagBode, AnalyzeGridsSpanTheCornersAndHoldTheClosedForm) {
  const Plant plant = MakeQuanser2Dsfj();
  AnalyzeOptions opt;
  opt.points_per_decade = 40;
  const Analysis a = Analyze(plant, PaperLag(), V2(1.0, -1.0), opt);
  ASSERT_EQ(a.bode.size(), 2u);
  const LagShape s = ShapeFromGains(PaperLag().lag);
  for (int i = 0; i < 2; ++i) {
    const CompensatorBode& b = a.bode[i];
    EXPECT_EQ(b.joint, i == 0 ? "motor1" : "motor2");
    ASSERT_TRUE(b.has_features);
    EXPECT_LT(Rel(b.omega.front(), 0.1 / (s.alpha[i] * s.T[i])), 1e-12)
        << "a decade below the pole";
    EXPECT_LT(Rel(b.omega.back(), 10.0 / s.T[i]), 1e-12) << "a decade above the zero";
    for (std::size_t k = 0; k < b.omega.size(); ++k) {
      const double w = b.omega[k], T = s.T[i], al = s.alpha[i];
      const double mag =
          s.K[i] * std::sqrt(1 + w * w * T * T) / std::sqrt(1 + w * w * al * al * T * T);
      EXPECT_LT(Rel(b.magnitude[k], mag), 1e-12);
      EXPECT_LT(Rel(b.magnitude_db[k], 20 * std::log10(mag)), 1e-11);
      EXPECT_LT(Rel(b.phase[k], std::atan(-(al - 1) * w * T / (1 + al * w * w * T * T))), 1e-12);
    }
  }
}

// The controller as the simulator runs it, linearised, has the transfer -G(s) of (24) (lag)
// and of the linearisation (34) (saturated lag): ties Controller to the closed forms.
TEST(LagBode, LinearisedControllerHasTheTransferOf24And34) {
  for (const Controller& c : {PaperLag(), PaperSaturatedLag()}) {
    const StateSpace k = LineariseController(c, false, 0.0);
    const LagShape s =
        ShapeFromGainsUnchecked(c.type == ControllerType::kSaturatedLag ? c.Linearised() : c.lag);
    for (int i = 0; i < 2; ++i) {
      StateSpace siso{k.A, k.B.col(i), k.C.row(i), k.D.block(i, i, 1, 1)};
      for (double w : LogGrid(1e-3, 1e3, 7)) {
        const std::complex<double> got = FrequencyResponse(siso, w);
        const std::complex<double> want = -LagResponse(s.K[i], s.T[i], s.alpha[i], w);
        EXPECT_LT(std::abs(got - want) / std::abs(want), 1e-7)
            << ToString(c.type) << " joint " << i << " w=" << w;
      }
    }
  }
}

TEST(LagBode, SaturatedDesignReportsNominalAndLinearisedShapes) {
  const Controller c = PaperSaturatedLag();
  const Analysis a = Analyze(MakeQuanser2Dsfj(), c, V2(1.0, -1.0));
  ASSERT_EQ(a.bode.size(), 4u);
  const LagShape lin = ShapeFromGains(c.Linearised());
  EXPECT_EQ(a.bode[0].law, "saturated lag: nominal (24)");
  EXPECT_EQ(a.bode[1].law, "saturated lag: linearisation (34)");
  EXPECT_DOUBLE_EQ(a.bode[0].features.K, 0.15);
  EXPECT_LT(Rel(a.bode[1].features.K, 0.15 * 1.7 * 0.8), 1e-12) << "K~ = K_P a1 b1";
  EXPECT_LT(Rel(a.bode[1].features.alpha, lin.alpha[0]), 1e-12);
  EXPECT_LT(Rel(a.bode[3].features.T, lin.T[1]), 1e-12);
}

// L(s) = k / (s + 1)^3: phase -180 deg at w = sqrt(3), where |L| = k/8 (GM = 8/k); |L| = 1 at
// w_c = sqrt(k^(2/3) - 1), PM = pi - 3 atan(w_c), delay margin PM / w_c.
TEST(Margins, ThirdOrderLoopHasItsAnalyticMargins) {
  for (double k : {2.0, 4.0, 6.0, 12.0}) {
    const auto L = [k](double w) { return k / std::pow(std::complex<double>(1.0, w), 3); };
    const LoopMargins m = MarginsOf(L, LogGrid(1e-3, 1e3, 100), k < 8.0);  // stable iff GM > 1
    ASSERT_TRUE(m.has_phase_crossover && m.has_gain_crossover) << k;
    EXPECT_LT(Rel(m.phase_crossover, std::sqrt(3.0)), 1e-12) << k;
    EXPECT_LT(Rel(m.gain_margin, 8.0 / k), 1e-12) << k;
    const double wc = std::sqrt(std::pow(k, 2.0 / 3.0) - 1.0);
    const double pm = kPi - 3 * std::atan(wc);
    EXPECT_LT(Rel(m.gain_crossover, wc), 1e-12) << k;
    EXPECT_LT(std::abs(m.phase_margin - pm), 1e-12) << k;
    if (pm > 0) {
      EXPECT_LT(Rel(m.delay_margin, pm / wc), 1e-12) << k;
    } else {
      EXPECT_EQ(m.delay_margin, 0.0) << "an unstable closed loop has no delay margin";
    }
  }
  // k < 1: |L| < 1 everywhere, no gain crossover (PM infinite).
  const LoopMargins small =
      MarginsOf([](double w) { return 0.5 / std::pow(std::complex<double>(1.0, w), 3); },
                LogGrid(1e-3, 1e3, 100), true);
  EXPECT_FALSE(small.has_gain_crossover);
  EXPECT_TRUE(small.has_phase_crossover);
  // A first-order loop never reaches -180 deg (GM infinite); w_c = sqrt(k^2 - 1), PM = pi -
  // atan(w_c).
  const LoopMargins first = MarginsOf([](double w) { return 5.0 / std::complex<double>(1.0, w); },
                                      LogGrid(1e-3, 1e3, 100), true);
  EXPECT_FALSE(first.has_phase_crossover);
  ASSERT_TRUE(first.has_gain_crossover);
  EXPECT_LT(Rel(first.gain_crossover, std::sqrt(24.0)), 1e-12);
  EXPECT_LT(std::abs(first.phase_margin - (kPi - std::atan(std::sqrt(24.0)))), 1e-12);
}

// An integrator with the zero-order hold and a gain k: L(z) = k h / (z - 1). On z = e^{j theta}
// (theta = w h), z - 1 = 2 j sin(theta/2) e^{j theta/2}, so |L| = k h / (2 sin(theta/2)) and
// arg L = -pi/2 - theta/2: w_c = 2 asin(k h / 2) / h, PM = pi/2 - w_c h/2, DM = PM / w_c, and the
// phase reaches -pi at Nyquist, where L = -k h/2: GM = 2/(k h) (the closed-loop pole 1 - k h
// leaves the unit circle at k h = 2).
TEST(SampledMargins, IntegratorWithZeroOrderHoldHasItsAnalyticMargins) {
  const double h = 0.01;
  for (double kh : {0.1, 0.5, 1.0, 1.5}) {
    const double k = kh / h;
    const StateSpace P{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1),
                       Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1)};
    StateSpace L = DiscretiseZoh(P, h);
    EXPECT_NEAR(L.A(0, 0), 1.0, 1e-15);
    EXPECT_NEAR(L.B(0, 0), h, 1e-15);
    L.C *= k;
    const double nyquist = kPi / h;
    const LoopMargins m =
        SampledMarginsOf([&](double w) { return SampledFrequencyResponse(L, w, h); },
                         LogGrid(1e-3, nyquist, 100), true, h);
    const double wc = 2.0 * std::asin(kh / 2.0) / h, pm = kPi / 2.0 - wc * h / 2.0;
    ASSERT_TRUE(m.has_gain_crossover && m.has_phase_crossover) << kh;
    EXPECT_LT(Rel(m.gain_crossover, wc), 1e-12) << kh;
    EXPECT_LT(std::abs(m.phase_margin - pm), 1e-12) << kh;
    EXPECT_LT(Rel(m.delay_margin, pm / wc), 1e-12) << kh;
    EXPECT_LT(Rel(m.delay_margin_samples, pm / (wc * h)), 1e-12) << kh;
    EXPECT_LT(Rel(m.phase_crossover, nyquist), 1e-12) << kh;
    EXPECT_LT(Rel(m.gain_margin, 2.0 / kh), 1e-12) << kh;
  }
}

// The same integrator with one sample of computational delay: L(z) = k h / (z (z - 1)),
// arg L = -pi/2 - 3 theta/2: the phase crossover at theta = pi/3 (w_p = pi/(3 h)), where
// |L| = k h: GM = 1/(k h) (z^2 - z + k h is stable iff k h < 1); w_c = 2 asin(k h/2)/h,
// PM = pi/2 - 3 w_c h/2.
TEST(SampledMargins, DelayedIntegratorHasItsAnalyticMargins) {
  const double h = 1e-3;
  for (double kh : {0.1, 0.3, 0.5, 0.8}) {
    const double k = kh / h;
    Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
    A << 1.0, h, 0.0, 0.0;  // x1' = x1 + h x2 (ZOH integrator), x2' = w (one sample)
    B << 0.0, 1.0;
    C << k, 0.0;
    const StateSpace L{A, B, C, Eigen::MatrixXd::Zero(1, 1)};
    const LoopMargins m =
        SampledMarginsOf([&](double w) { return SampledFrequencyResponse(L, w, h); },
                         LogGrid(1e-2, kPi / h, 50), true, h);
    const double wc = 2.0 * std::asin(kh / 2.0) / h, pm = kPi / 2.0 - 1.5 * wc * h;
    ASSERT_TRUE(m.has_gain_crossover && m.has_phase_crossover) << kh;
    EXPECT_LT(Rel(m.phase_crossover, kPi / (3.0 * h)), 1e-12) << kh;
    EXPECT_LT(Rel(m.gain_margin, 1.0 / kh), 1e-12) << kh;
    EXPECT_LT(Rel(m.gain_crossover, wc), 1e-12) << kh;
    EXPECT_LT(std::abs(m.phase_margin - pm), 1e-12) << kh;
    EXPECT_LT(Rel(m.delay_margin_samples, pm / (wc * h)), 1e-12) << kh;
  }
}

// As the rate grows, the sampled loop's margins tend to the continuous loop's, to first order in
// the period (the hold and the controller's sampled update each lag by O(w_c h)).
TEST(SampledMargins, TendToTheContinuousOnesAsTheRateGrows) {
  const Plant plant = MakeQuanser2Dsfj();
  for (const Controller& c : {PaperLag(), PaperSaturatedLag()}) {
    double previous_error = std::numeric_limits<double>::infinity();
    for (double rate : {1e3, 1e4, 1e5}) {
      AnalyzeOptions opt;
      opt.sample_rate = rate;
      const Analysis a = Analyze(plant, c, V2(1.0, -1.0), opt);
      ASSERT_EQ(a.sampled_loops.size(), a.loops.size());
      double error = 0.0;
      for (std::size_t j = 0; j < a.loops.size(); ++j) {
        const LoopMargins &ct = a.loops[j], &sd = a.sampled_loops[j];
        ASSERT_TRUE(ct.has_gain_crossover && sd.has_gain_crossover) << j;
        EXPECT_LT(Rel(sd.omega.back(), kPi * rate), 1e-15) << "the grid ends at Nyquist";
        EXPECT_LT(sd.phase_margin, ct.phase_margin) << "sampling adds lag";
        EXPECT_LT(Rel(sd.delay_margin_samples, sd.delay_margin * rate), 1e-12);
        error = std::max({error, std::abs(sd.phase_margin - ct.phase_margin),
                          Rel(sd.gain_crossover, ct.gain_crossover),
                          Rel(sd.delay_margin, ct.delay_margin)});
      }
      EXPECT_LT(error, previous_error / 5.0) << ToString(c.type) << " " << rate << " Hz";
      previous_error = error;
    }
    EXPECT_LT(previous_error, 1e-4) << ToString(c.type) << " at 100 kHz";
  }
}

std::vector<Controller> EveryLaw();  // below: every law and anti-windup

// Analyze evaluates the broken loops through a Hessenberg form; on its grids the responses are
// the plain LU evaluation (TransferAt) of the loops built from the public pieces.
TEST(SampledMargins, BrokenLoopResponsesAreTheStateSpaceTransfers) {
  const Plant plant = MakeQuanser2Dsfj();
  for (const Controller& c : {PaperLag(), PaperSaturatedLag(), EveryLaw().back()}) {
    const Analysis a = Analyze(plant, c, V2(1.0, -1.0));
    const double h = 1.0 / a.sample_rate;
    const StateSpace p = LinearisePlant(plant, a.q_star);
    const StateSpace k = LineariseController(c, false, 0.0);
    const StateSpace pd = DiscretiseZoh(p, h), kd = LineariseController(c, true, h);
    for (int j = 0; j < 2; ++j) {
      const StateSpace L = BrokenLoop(p, k, j), Ld = BrokenLoop(pd, kd, j);
      const LoopMargins &ct = a.loops[j], &sd = a.sampled_loops[j];
      for (std::size_t i = 0; i < ct.omega.size(); i += 7) {
        const std::complex<double> want = FrequencyResponse(L, ct.omega[i]);
        EXPECT_LT(std::abs(ct.response[i] - want), 1e-10 * std::abs(want)) << ct.omega[i];
      }
      for (std::size_t i = 0; i < sd.omega.size(); i += 7) {
        const std::complex<double> want = SampledFrequencyResponse(Ld, sd.omega[i], h);
        // Near z = 1 (w h ~ 1e-7 at the grid's low end) z I - A is nearly singular for the
        // loop's integrators: either evaluation carries ~cond * eps relative error there.
        EXPECT_LT(std::abs(sd.response[i] - want), 1e-7 * std::abs(want)) << sd.omega[i];
      }
    }
  }
}

// A single axis J qddot + d qdot = u with the lag law: L(s) = G(s) / (J s^2 + d s) exactly.
TEST(Margins, BrokenLoopOfASingleAxisIsGOverTheAxis) {
  const double J = 0.05, d = 0.2;
  const Plant plant = MakeSingleAxis(JointKind::kRevolute, J, d);
  const double K = 3.0, T = 0.5, alpha = 4.0;
  const Controller c = MakeLag(GainsFromShape({V1(K), V1(T), V1(alpha)}));
  const Analysis a = Analyze(plant, c, V1(0.3));
  ASSERT_EQ(a.loops.size(), 1u);
  const auto exact = [&](double w) {
    const std::complex<double> s(0.0, w);
    return LagResponse(K, T, alpha, w) / (J * s * s + d * s);
  };
  const LoopMargins& m = a.loops[0];
  for (std::size_t k = 0; k < m.omega.size(); k += 17) {
    EXPECT_LT(std::abs(m.response[k] - exact(m.omega[k])) / std::abs(exact(m.omega[k])), 1e-9)
        << m.omega[k];
  }
  const LoopMargins want = MarginsOf(exact, m.omega, true);
  ASSERT_TRUE(m.has_gain_crossover);
  EXPECT_LT(Rel(m.gain_crossover, want.gain_crossover), 1e-9);
  EXPECT_LT(Rel(m.phase_margin, want.phase_margin), 1e-9);
  EXPECT_LT(Rel(m.delay_margin, want.delay_margin), 1e-9);
  EXPECT_EQ(m.has_phase_crossover, want.has_phase_crossover);
  // |L(j w_c)| = 1 and the phase margin is its phase plus pi.
  EXPECT_LT(std::abs(std::abs(exact(m.gain_crossover)) - 1.0), 1e-12);
  EXPECT_LT(std::abs(std::arg(exact(m.gain_crossover)) + kPi - m.phase_margin), 1e-9);
}

// The nonlinear closed loop (plant without dry friction, the controller's law) as a vector
// field of x = (q, qdot, x_c).
Eigen::VectorXd ClosedLoopField(const Plant& plant, const Controller& c, const Vec& q_star,
                                const Eigen::VectorXd& x) {
  const int n = plant.n(), m = plant.m(), nc = c.StateSize();
  const Vec q = x.head(n), v = x.segment(n, n);
  Eigen::VectorXd xc = x.tail(nc), e = (q - q_star).tail(m), u(m), xcd(nc);
  c.Output(xc.data(), e.data(), u.data());
  c.Derivative(xc.data(), e.data(), xcd.data());
  Vec tau = Vec::Zero(n);
  tau.tail(m) = u;
  Eigen::VectorXd f(2 * n + nc);
  f << v, ForwardDynamics(plant.Ideal().params, q, v, tau), xcd;
  return f;
}

std::vector<std::complex<double>> Sorted(const Eigen::VectorXcd& ev) {
  std::vector<std::complex<double>> s(ev.data(), ev.data() + ev.size());
  std::sort(s.begin(), s.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a.imag() < b.imag();
  });
  return s;
}

TEST(Modes, EigenvaluesMatchAFiniteDifferenceJacobianOfTheClosedLoop) {
  const Plant plant = MakeQuanser2Dsfj();
  for (const Controller& c : {PaperLag(), PaperSaturatedLag()}) {
    for (const Vec& target : {V2(1.0, -1.0), V2(0.0, 0.0), V2(-0.4, 2.0)}) {
      const Vec q_star = plant.Equilibrium(target);
      const int N = 2 * plant.n() + c.StateSize();
      Eigen::VectorXd x0 = Eigen::VectorXd::Zero(N);
      x0.head(plant.n()) = q_star;
      Eigen::MatrixXd J(N, N);
      const double h = 1e-6;
      for (int j = 0; j < N; ++j) {
        Eigen::VectorXd xp = x0, xm = x0;
        xp[j] += h, xm[j] -= h;
        J.col(j) = (ClosedLoopField(plant, c, q_star, xp) - ClosedLoopField(plant, c, q_star, xm)) /
                   (2 * h);
      }
      const auto want = Sorted(Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues());
      const Analysis a = Analyze(plant, c, target);
      ASSERT_EQ(a.continuous.size(), want.size());
      for (std::size_t r = 0; r < want.size(); ++r) {
        EXPECT_LT(std::abs(a.continuous[r].s - want[r]), 1e-6 * std::max(1.0, std::abs(want[r])))
            << ToString(c.type) << " mode " << r << ": " << a.continuous[r].s << " vs " << want[r];
        const Mode& md = a.continuous[r];
        EXPECT_NEAR(md.natural_frequency, std::abs(md.s), 1e-12 * std::abs(md.s));
        EXPECT_NEAR(md.damping, -md.s.real() / std::abs(md.s), 1e-12);
      }
    }
  }
}

TEST(Modes, PlantJacobianByAutomaticDifferentiationMatchesFiniteDifferences) {
  const Plant plant = MakeQuanser2Dsfj();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    Vec q(4);
    q << u(rng), u(rng), u(rng), u(rng);
    const StateSpace p = LinearisePlant(plant, q);
    const auto accel = [&](const Vec& qq, const Vec& v, const Vec& in) {
      Vec tau = Vec::Zero(4);
      tau.tail(2) = in;
      return ForwardDynamics(plant.Ideal().params, qq, v, tau);
    };
    const Vec z4 = Vec::Zero(4), z2 = Vec::Zero(2);
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      Vec qp = q, qm = q, vp = z4, vm = z4;
      qp[j] += h, qm[j] -= h, vp[j] += h, vm[j] -= h;
      const Vec dq = (accel(qp, z4, z2) - accel(qm, z4, z2)) / (2 * h);
      const Vec dv = (accel(q, vp, z2) - accel(q, vm, z2)) / (2 * h);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(p.A(4 + i, j), dq[i], 1e-6 * (1 + std::abs(dq[i])));
        EXPECT_NEAR(p.A(4 + i, 4 + j), dv[i], 1e-6 * (1 + std::abs(dv[i])));
      }
    }
  }
}

// Every law the linearisation meets: the lag, the saturated lag, the PID plain and with each
// anti-windup (their RK4 update when sampled).
std::vector<Controller> EveryLaw() {
  std::vector<Controller> laws = {PaperLag(), PaperSaturatedLag()};
  for (AntiWindup mode : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    laws.push_back(
        MakePid(V2(4.0, 2.0), V2(0.3, 0.1), V2(1.5, 0.7), V2(200.0, 150.0), V2(0.5, 0.35), mode));
  }
  return laws;
}

// The controller's Jacobians by automatic differentiation against central differences of the
// calls the simulator makes (Controller::Derivative, Advance and Output).
TEST(Linearise, ControllerJacobianByAutomaticDifferentiationMatchesFiniteDifferences) {
  const double period = 1e-3, h = 1e-6;
  for (const Controller& c : EveryLaw()) {
    for (bool sampled : {false, true}) {
      const StateSpace k = LineariseController(c, sampled, period);
      const int m = c.m(), nc = c.StateSize();
      ASSERT_EQ(k.A.rows(), nc) << ToString(c.type) << ": no state is dropped here";
      auto update = [&](Eigen::VectorXd xc, const Eigen::VectorXd& e) {
        Eigen::VectorXd out = xc;
        if (sampled) {
          c.Advance(out.data(), e.data(), period);
        } else {
          c.Derivative(xc.data(), e.data(), out.data());
        }
        return out;
      };
      auto output = [&](const Eigen::VectorXd& xc, const Eigen::VectorXd& e) {
        Eigen::VectorXd u(m);
        c.Output(xc.data(), e.data(), u.data());
        return u;
      };
      const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(nc), e0 = Eigen::VectorXd::Zero(m);
      for (int j = 0; j < nc + m; ++j) {
        Eigen::VectorXd xp = x0, xm = x0, ep = e0, em = e0;
        if (j < nc) {
          xp[j] += h, xm[j] -= h;
        } else {
          ep[j - nc] += h, em[j - nc] -= h;
        }
        const Eigen::VectorXd du = (update(xp, ep) - update(xm, em)) / (2 * h);
        const Eigen::VectorXd dy = (output(xp, ep) - output(xm, em)) / (2 * h);
        for (int r = 0; r < nc; ++r) {
          const double ad = j < nc ? k.A(r, j) : k.B(r, j - nc);
          EXPECT_NEAR(ad, du[r], 1e-7 * (1 + std::abs(du[r])))
              << ToString(c.type) << (sampled ? " sampled" : " continuous") << " row " << r
              << " seed " << j;
        }
        for (int r = 0; r < m; ++r) {
          const double ad = j < nc ? k.C(r, j) : k.D(r, j - nc);
          EXPECT_NEAR(ad, dy[r], 1e-7 * (1 + std::abs(dy[r])))
              << ToString(c.type) << " output " << r << " seed " << j;
        }
      }
    }
  }
}

// The lag law (22) is linear: x_c' = -R_c K_I x_c + R_c K_I e, u = -K_I x_c - (K_P - K_I) e, and
// its exact update over h has A_d = exp(-R_c K_I h), B_d = 1 - A_d. The saturated law (30) at 0
// is the same with the gains of (34).
TEST(Linearise, LagControllerBlockIsItsStateSpaceInClosedForm) {
  const double period = 1e-3;
  for (const Controller& c : {PaperLag(), PaperSaturatedLag()}) {
    const LagGains g = c.type == ControllerType::kSaturatedLag ? c.Linearised() : c.lag;
    const StateSpace k = LineariseController(c, false, 0.0);
    const StateSpace kd = LineariseController(c, true, period);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        if (i == j) continue;
        for (const Eigen::MatrixXd* M : {&k.A, &k.B, &k.C, &k.D, &kd.A, &kd.B}) {
          EXPECT_EQ((*M)(i, j), 0.0) << "joints are decoupled";
        }
      }
      const double rate = g.R_c[i] * g.K_I[i];  // 1/(alpha T), 1/s
      EXPECT_LT(Rel(k.A(i, i), -rate), 1e-14) << ToString(c.type) << " joint " << i;
      EXPECT_LT(Rel(k.B(i, i), rate), 1e-14);
      EXPECT_LT(Rel(k.C(i, i), -g.K_I[i]), 1e-14);
      EXPECT_LT(Rel(k.D(i, i), -(g.K_P[i] - g.K_I[i])), 1e-12);
      EXPECT_LT(Rel(kd.A(i, i), std::exp(-rate * period)), 1e-14);
      EXPECT_LT(Rel(kd.B(i, i), -std::expm1(-rate * period)), 1e-9);
      EXPECT_EQ(kd.C(i, i), k.C(i, i));
      EXPECT_EQ(kd.D(i, i), k.D(i, i));
    }
  }
}

TEST(Modes, SampledModesMapToContinuousOnesAsTheRateGrows) {
  const Plant plant = MakeQuanser2Dsfj();
  AnalyzeOptions opt;
  opt.sample_rate = 1e6;
  const Analysis a = Analyze(plant, PaperLag(), V2(1.0, -1.0), opt);
  ASSERT_EQ(a.sampled.size(), a.continuous.size());
  for (std::size_t r = 0; r < a.sampled.size(); ++r) {
    EXPECT_LT(std::abs(a.sampled[r].s - a.continuous[r].s),
              1e-3 * std::max(1.0, std::abs(a.continuous[r].s)))
        << r;
    // s = ln(z) / h exactly as reported.
    EXPECT_LT(std::abs(std::exp(a.sampled[r].s / opt.sample_rate) - a.sampled[r].z), 1e-12);
  }
  // At 1 kHz every mode of this design is stable in both loops.
  const Analysis b = Analyze(plant, PaperLag(), V2(1.0, -1.0));
  for (const Mode& m : b.sampled) EXPECT_LT(std::abs(m.z), 1.0);
  for (const Mode& m : b.continuous) EXPECT_LT(m.s.real(), 0.0);
}

TEST(Validation, EveryRuleNamesItsQuantity) {
  const Plant plant = MakeQuanser2Dsfj();
  AnalyzeOptions opt;
  opt.points_per_decade = 1;
  EXPECT_NE(test::ErrorOf([&] {
              Analyze(plant, PaperLag(), V2(1, -1), opt);
            }).find("points_per_decade is 1"),
            std::string::npos);
  opt = {};
  opt.decades = 0.0;
  EXPECT_NE(test::ErrorOf([&] { Analyze(plant, PaperLag(), V2(1, -1), opt); }).find("decades is 0"),
            std::string::npos);
  opt = {};
  opt.sample_rate = -5;
  EXPECT_NE(test::ErrorOf([&] {
              Analyze(plant, PaperLag(), V2(1, -1), opt);
            }).find("sample_rate is -5 Hz"),
            std::string::npos);
  EXPECT_NE(
      test::ErrorOf([&] { Analyze(plant, PaperLag(), V1(1)); }).find("the target has 1 entries"),
      std::string::npos);
  EXPECT_NE(
      test::ErrorOf([&] { LogGrid(10.0, 1.0, 10); }).find("frequency grid from 10 to 1 rad/s"),
      std::string::npos);
  EXPECT_NE(test::ErrorOf([&] { LagFeaturesOf(-1.0, 1.0, 2.0); }).find("K is -1 N m/rad"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf([&] { LagFeaturesOf(1.0, 0.0, 2.0); }).find("T is 0 s"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf([&] { LagFeaturesOf(1.0, 1.0, -2.0); }).find("alpha is -2"),
            std::string::npos);
}

// ---- CLI -------------------------------------------------------------------------------------

struct CliRun {
  int status;
  std::string out, err;
};

class AnalyzeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("pbtune_analyze_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  CliRun Pbtune(const std::string& args) {
    const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
    const std::string cmd = std::string(PBTUNE_CLI) + " " + args + " >" + out + " 2>" + err;
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Read(out), Read(err)};
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static int Lines(const std::string& s) {
    return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Gains(const std::string& name) {
    return test::SourcePath("configs/gains/" + name + ".yaml");
  }
  fs::path dir_;
};

TEST_F(AnalyzeCli, TableAndJsonWithUnits) {
  const CliRun r = Pbtune("analyze " + Gains("tuned_satlag") + " " + Gains("paper_exp2_pid") +
                          " --json " + Path("a.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("phi_m [deg]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("phase margin [deg]"), std::string::npos);
  EXPECT_NE(r.out.find("sampled at 1000 Hz"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(Read(Path("a.json")));
  ASSERT_EQ(j["designs"].size(), 2u);
  const auto& d = j["designs"][0];
  EXPECT_EQ(d["units"]["phase_margin"], "rad");
  EXPECT_EQ(d["units"]["magnitude"], "N m/rad");
  EXPECT_EQ(d["compensator"].size(), 4u) << "nominal and linearised per joint";
  EXPECT_EQ(d["loops"].size(), 2u);
  EXPECT_EQ(d["modes"]["continuous"].size(), 10u) << "8 plant states, 2 controller states";
  EXPECT_EQ(j["designs"][1]["controller"], "pid");
}

TEST_F(AnalyzeCli, UserErrorsAreOneLineAndExit2) {
  // A gain file without a plant.
  std::ofstream(Path("noplant.yaml"))
      << "controller: {type: lag, K: [0.4, 0.6], T: [0.4, 0.2], alpha: [1.7, 1.01]}\n";
  CliRun r = Pbtune("analyze " + Path("noplant.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("needs --plant PLANT"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  r = Pbtune("analyze " + Gains("tuned_lag") + " --points-per-decade 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--points-per-decade: points_per_decade is 1"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  r = Pbtune("analyze " + Gains("tuned_lag") + " --decades 9");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--decades: decades is 9"), std::string::npos) << r.err;
  r = Pbtune("analyze " + test::SourcePath("configs/paper/exp1_red.yaml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is a simulate config; analyze takes gain files"), std::string::npos)
      << r.err;
  // The JSON may not replace an input.
  r = Pbtune("analyze " + Gains("tuned_lag") + " --json " + Gains("tuned_lag"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
}

}  // namespace
}  // namespace pbtune
