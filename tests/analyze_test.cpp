// Frequency analysis (analyze/analyze.hpp): the compensator's Bode data against the closed forms
// of (24), the phase-lag extremum against its formula, margins on loops with analytic answers,
// the linearisation against finite differences of the nonlinear closed loop, and the CLI.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <filesystem>
#include <fstream>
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
