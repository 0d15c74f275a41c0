// Closed-loop simulation: accuracy against a tight-tolerance reference, Theorem 1's energy
// decrease, the fixed point, the bound (32), sticking, Experiment 2, sampling and divergence.
#include "pbtune/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "pbtune/io/config.hpp"
#include "pbtune/sim/metrics.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

using test::SourcePath;
using test::V1;
using test::V2;

SimulateConfig Paper(const std::string& name) {
  return LoadSimulateConfig(SourcePath("configs/paper/" + name + ".yaml"));
}

double MaxPositionDifference(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    EXPECT_NEAR(a.t[k], b.t[k], 1e-9);
    for (int i = 0; i < a.n; ++i) worst = std::max(worst, std::abs(a.Q(k, i) - b.Q(k, i)));
  }
  return worst;
}

TEST(ContinuousMode, MatchesTightReferenceWithin1e6OverExperiment1) {
  for (const char* name : {"exp1_red_ideal", "exp1_blue_ideal", "exp2_satlag_ideal"}) {
    const SimulateConfig cfg = Paper(name);
    const Scenario& sc = cfg.scenarios.front();
    SimOptions reference = cfg.options;
    reference.step = cfg.options.step / 10;  // RK4: error 1e4 times smaller
    const SimResult r = Simulate(cfg.plant, cfg.controller, sc, cfg.options);
    const SimResult ref = Simulate(cfg.plant, cfg.controller, sc, reference);
    ASSERT_TRUE(r.summary.usable() && ref.summary.usable());
    const double err = MaxPositionDifference(r.trajectory, ref.trajectory);
    EXPECT_LT(err, 1e-6) << name;
    std::ostringstream value;
    value << err;
    RecordProperty(std::string(name) + "_max_position_error_rad", value.str());
  }
}

// Random initial states around the target for the ideal 2DSFJ in closed loop.
Scenario RandomStart(std::mt19937& rng, const Vec& target) {
  std::uniform_real_distribution<double> dq(-1.5, 1.5), dv(-2.0, 2.0);
  Scenario s;
  s.target = target;
  s.initial_q = Vec(4);
  s.initial_v = Vec(4);
  for (int i = 0; i < 4; ++i) s.initial_q[i] = dq(rng), s.initial_v[i] = dv(rng);
  s.duration = 6.0;
  return s;
}

TEST(Theorem1, EnergyNeverIncreasesOnTheIdealModel) {
  std::mt19937 rng(2020);
  for (const char* name : {"exp1_red_ideal", "exp1_blue_ideal", "exp2_satlag_ideal"}) {
    SimulateConfig cfg = Paper(name);
    // Theorem 1 covers the law itself: without actuator clamping.
    cfg.plant.actuator.limit.setConstant(std::numeric_limits<double>::infinity());
    std::vector<Scenario> runs = {cfg.scenarios.front()};
    for (int k = 0; k < 5; ++k) runs.push_back(RandomStart(rng, V2(1.0, -1.0)));
    for (const Scenario& sc : runs) {
      const SimResult r = Simulate(cfg.plant, cfg.controller, sc, cfg.options);
      ASSERT_TRUE(r.summary.usable());
      const std::vector<double>& H = r.trajectory.Hd;
      ASSERT_EQ(H.size(), r.trajectory.size());
      double worst_rise = 0.0;
      for (std::size_t k = 1; k < H.size(); ++k) worst_rise = std::max(worst_rise, H[k] - H[k - 1]);
      // RK4 at the configs' step (1 ms): energy drift below 1e-10 J per sample, with H_d(0) ~ 1 J.
      EXPECT_LT(worst_rise, 1e-10) << name;
      EXPECT_LT(H.back(), 0.05 * H.front()) << name << ": energy is dissipated";
    }
  }
}

TEST(Theorem1, EquilibriumIsAFixedPoint) {
  // On the rig-like model the target 1 rad is not a whole number of encoder counts: the
  // controller sees a constant error below half a count, and friction holds the motors still.
  for (const char* name : {"exp1_red_ideal", "exp2_satlag_ideal", "exp1_red", "exp2_satlag"}) {
    const bool ideal = std::string(name).find("ideal") != std::string::npos;
    const SimulateConfig cfg = Paper(name);
    Scenario sc = cfg.scenarios.front();
    sc.initial_q = cfg.plant.Equilibrium(sc.target);
    const SimResult r = Simulate(cfg.plant, cfg.controller, sc, cfg.options);
    ASSERT_TRUE(r.summary.usable());
    for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
      for (int i = 0; i < 4; ++i) {
        ASSERT_NEAR(r.trajectory.Q(k, i), sc.initial_q[i], 1e-12) << name;
        ASSERT_EQ(r.trajectory.V(k, i), 0.0) << name;
      }
      if (ideal) { ASSERT_EQ(r.trajectory.U(k, 0), 0.0); }
    }
  }
}

TEST(Theorem3, SaturatedLawStaysWithinBound32) {
  SimulateConfig cfg = Paper("exp2_satlag_ideal");
  cfg.plant.actuator.limit.setConstant(std::numeric_limits<double>::infinity());
  const Vec bound = cfg.controller.SaturationBound();
  std::mt19937 rng(32);
  for (int k = 0; k < 5; ++k) {
    Scenario sc = RandomStart(rng, V2(1.0, -1.0));
    sc.initial_q *= 3.0;  // far from the target, deep in the saturated region
    const SimResult r = Simulate(cfg.plant, cfg.controller, sc, cfg.options);
    ASSERT_TRUE(r.summary.usable());
    for (std::size_t s = 0; s < r.trajectory.size(); ++s) {
      for (int j = 0; j < 2; ++j) ASSERT_LE(std::abs(r.trajectory.U(s, j)), bound[j]);
    }
  }
}

// A single revolute axis with dry friction and a constant load force below / above breakaway.
Plant FrictionAxis(double load, double Fs) {
  Plant p = MakeSingleAxis(JointKind::kRevolute, 0.01, 0.05);
  p.params.load_force = load;
  p.params.friction[0] = {0.8 * Fs, Fs, 0.05, 0.0};
  return p;
}

TEST(Sticking, AtRestInsideTheBandItDoesNotMove) {
  const double Fs = 0.05;
  const Controller c = MakeLag(GainsFromShape({V1(0.4), V1(0.4), V1(1.7)}));
  Scenario sc;
  sc.target = V1(0.0);  // at the target: u = 0, only the load acts
  sc.duration = 10.0;
  for (SimMode mode : {SimMode::kSampled, SimMode::kContinuous}) {
    SimOptions opt;
    opt.mode = mode;
    for (double load : {0.99 * Fs, -0.99 * Fs, 0.5 * Fs}) {
      const SimResult r = Simulate(FrictionAxis(load, Fs), c, sc, opt);
      double worst = 0;
      for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
        worst = std::max(worst, std::abs(r.trajectory.Q(k, 0)));
      }
      EXPECT_LT(worst, 1e-12) << "load " << load;
    }
    // Outside the band it slides (and the lag law then catches it within F_s / K_P).
    const SimResult r = Simulate(FrictionAxis(1.01 * Fs, Fs), c, sc, opt);
    EXPECT_GT(r.trajectory.Q(r.trajectory.size() - 1, 0), 1e-4);
  }
}

TEST(Sticking, TheBandIsAsymmetricWhenTheFrictionIs) {
  // F_s^+ = 0.05, F_s^- = 0.02 N m: a load of +0.04 is held, -0.04 breaks it away in -q,
  // -0.015 is held.
  const Controller c = MakeLag(GainsFromShape({V1(0.4), V1(0.4), V1(1.7)}));
  Scenario sc;
  sc.target = V1(0.0);
  sc.duration = 5.0;
  SimOptions opt;
  opt.mode = SimMode::kContinuous;
  auto run = [&](double load) {
    Plant p = FrictionAxis(load, 0.05);
    p.params.friction[0].asymmetric = true;
    p.params.friction[0].negative = {0.015, 0.02, 0.05, 2.0, 0.0};
    const SimResult r = Simulate(p, c, sc, opt);
    return r.trajectory.Q(r.trajectory.size() - 1, 0);
  };
  EXPECT_EQ(run(0.04), 0.0);
  EXPECT_EQ(run(-0.015), 0.0);
  EXPECT_LT(run(-0.04), -1e-4);
}

TEST(Sticking, BreakawayBelowCoulombSlipsAndStopsAgain) {
  // F_s = 0.02 < F_c = 0.05 N m: a load of 0.03 breaks the axis away, the rising level stops it,
  // and it slips again while the net force exceeds F_s; once the lag law (u -> -K_P q) has
  // taken enough of the load, it stays at rest: 0.03 - K_P q <= F_s, q >= 0.025 rad.
  const Controller c = MakeLag(GainsFromShape({V1(0.4), V1(0.4), V1(1.7)}));
  Scenario sc;
  sc.target = V1(0.0);
  sc.duration = 30.0;
  SimOptions opt;
  opt.mode = SimMode::kContinuous;
  Plant p = FrictionAxis(0.03, 0.05);
  p.params.friction[0] = {0.05, 0.02, 0.01, 0.0};
  const SimResult r = Simulate(p, c, sc, opt);
  const std::size_t last = r.trajectory.size() - 1;
  EXPECT_GE(r.trajectory.Q(last, 0), (0.03 - 0.02) / 0.4 - 1e-9);
  EXPECT_LT(r.trajectory.Q(last, 0), 0.03 / 0.4 + 1e-9);  // the lag law's spring holds it
  EXPECT_EQ(r.trajectory.Q(last, 0), r.trajectory.Q(last - last / 10, 0));
}

TEST(Sticking, ALagControlledMotorStopsWithinBreakawayOverKP) {
  // Single axis: the stuck error satisfies |e| <= F_s / K_P once x_c has converged.
  const double Fs = 0.02, KP = 0.4;
  Plant plant = FrictionAxis(0.0, Fs);
  const Controller c = MakeLag(GainsFromShape({V1(KP), V1(0.4), V1(1.7)}));
  Scenario sc;
  sc.duration = 40.0;
  // 0.06: the DC gain needs the whole of x_c's convergence to break away (K_P 0.06 > F_s).
  for (double target : {1.0, -0.3, 0.06, 2.0}) {
    sc.target = V1(target);
    const SimResult r = Simulate(plant, c, sc, SimOptions{});
    const std::size_t last = r.trajectory.size() - 1;
    EXPECT_EQ(r.trajectory.V(last, 0), 0.0) << "stuck at the end";
    const double err = std::abs(r.trajectory.Q(last, 0) - target);
    EXPECT_LE(err, Fs / KP * (1 + 1e-9)) << "target " << target;
    EXPECT_GT(r.summary.friction_events, 0);
  }
  // The rig-like 2DSFJ under Exp. 1 red: each motor ends within F_s / K_P of its target (+ half
  // an encoder count), and at rest.
  SimulateConfig cfg = Paper("exp1_red");
  Scenario s2 = cfg.scenarios.front();
  s2.duration = 40.0;
  const SimResult r = Simulate(cfg.plant, cfg.controller, s2, cfg.options);
  const std::size_t last = r.trajectory.size() - 1;
  for (int j = 0; j < 2; ++j) {
    const double bound = cfg.plant.params.friction[2 + j].breakaway / cfg.controller.lag.K_P[j] +
                         0.5 * cfg.plant.encoder.resolution[2 + j];
    EXPECT_LE(std::abs(r.trajectory.Q(last, 2 + j) - s2.target[j]), bound) << "motor " << j + 1;
    EXPECT_EQ(r.trajectory.V(last, 2 + j), 0.0);
  }
}

TEST(Experiment2, PidOvershootsAfterReleaseSaturatedLagDoesNot) {
  // Measured (docs/results.md): PID ~54 % (link1) and ~51 % (link2) overshoot after the 2 s clamp,
  // the saturated lag < 1 %, on both models.
  for (const char* suffix : {"", "_ideal"}) {
    const SimulateConfig lag = Paper(std::string("exp2_satlag") + suffix);
    const SimulateConfig pid = Paper(std::string("exp2_pid") + suffix);
    const Scenario& clamp = lag.FindScenario("clamp");
    const Metrics ml = ComputeMetrics(
        lag.plant, clamp, Simulate(lag.plant, lag.controller, clamp, lag.options), lag.metrics);
    const Metrics mp = ComputeMetrics(
        pid.plant, clamp, Simulate(pid.plant, pid.controller, clamp, pid.options), pid.metrics);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GT(*mp.coordinates[i].overshoot, 40.0) << suffix << " " << mp.coordinates[i].name;
      EXPECT_LT(*ml.coordinates[i].overshoot, 1.0) << suffix << " " << ml.coordinates[i].name;
    }
    // Windup: the PID sits at both limits for seconds; the lag never reaches them.
    EXPECT_GT(mp.inputs[0].saturation_fraction, 0.2);
    EXPECT_EQ(ml.inputs[0].saturation_fraction, 0.0);
  }
}

TEST(Clamp, CoordinatesAreHeldUntilRelease) {
  const SimulateConfig cfg = Paper("exp2_pid");
  const Scenario& sc = cfg.FindScenario("clamp");
  const SimResult r = Simulate(cfg.plant, cfg.controller, sc, cfg.options);
  bool moved_after = false;
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    for (int i = 0; i < 4; ++i) {
      if (r.trajectory.t[k] <= sc.release_time) {
        ASSERT_EQ(r.trajectory.Q(k, i), 0.0);
      } else if (std::abs(r.trajectory.Q(k, i)) > 0.01) {
        moved_after = true;
      }
    }
  }
  EXPECT_TRUE(moved_after);
  // The integrator winds up while held: x_c,1 = int e dt = -2 rad s at release.
  const std::size_t k_release = static_cast<std::size_t>(sc.release_time / 1e-3);
  EXPECT_NEAR(r.trajectory.xc[k_release * r.trajectory.nc + 0], -2.0, 1e-9);
}

TEST(ForceStep, LagHoldsAConstantLoadWithDcGainK) {
  // Ideal single axis, no friction: the steady deflection under a force F is F / K_P (G(0) = K).
  Plant plant = MakeSingleAxis(JointKind::kRevolute, 0.01, 0.05);
  const Controller c = MakeLag(GainsFromShape({V1(2.0), V1(0.1), V1(2.0)}));
  Scenario sc;
  sc.type = ScenarioType::kForceStep;
  sc.target = V1(0.0);
  sc.force = 0.3;
  sc.force_time = 1.0;
  sc.duration = 30.0;
  SimOptions opt;
  opt.mode = SimMode::kContinuous;
  const SimResult r = Simulate(plant, c, sc, opt);
  EXPECT_NEAR(r.trajectory.Q(r.trajectory.size() - 1, 0), 0.3 / 2.0, 1e-6);
  EXPECT_EQ(r.trajectory.Q(999, 0), 0.0);  // t < 1 s: nothing acts yet
}

TEST(SetPoints, TheTargetChangesAtEachSetPointTime) {
  // Ideal axis under a lag: before 3 s the axis settles at the first set point (to 1e-6 rad,
  // after 2.5 s of transient), after it at the second; the metrics' target is the last one.
  const Plant plant = MakeSingleAxis(JointKind::kRevolute, 0.01, 0.3);
  const Controller c = MakeLag(GainsFromShape({V1(2.0), V1(0.05), V1(2.0)}));
  Scenario sc;
  sc.type = ScenarioType::kSetPoints;
  sc.set_points = {{0.0, V1(0.5)}, {3.0, V1(-0.2)}};
  sc.target = V1(-0.2);
  sc.duration = 6.0;
  SimOptions opt;
  opt.mode = SimMode::kContinuous;
  ASSERT_NO_THROW(sc.Validate(plant));
  const SimResult r = Simulate(plant, c, sc, opt);
  ASSERT_TRUE(r.summary.usable());
  EXPECT_NEAR(r.trajectory.Q(2999, 0), 0.5, 1e-6);  // t = 2.999 s
  EXPECT_NEAR(r.trajectory.Q(r.trajectory.size() - 1, 0), -0.2, 1e-6);
  EXPECT_NEAR(r.q_star[0], -0.2, 0.0);
  sc.set_points[1].first = 6.0;
  EXPECT_NE(test::ErrorOf<InvalidParameter>([&] { sc.Validate(plant); }).find("set point times"),
            std::string::npos);
}

TEST(SampledMode, ControllerSeesQuantisedMeasurement) {
  Plant plant = MakeSingleAxis(JointKind::kRevolute, 0.01, 0.05);
  plant.encoder.resolution = V1(0.1);
  const LagGains g = GainsFromShape({V1(2.0), V1(0.1), V1(2.0)});
  Scenario sc;
  sc.target = V1(0.0);
  sc.initial_q = V1(0.123);  // measured as 0.1
  sc.duration = 0.01;
  const SimResult r = Simulate(plant, MakeLag(g), sc, SimOptions{});
  // u_0 = -K_P e - K_I (0 - e) = -(K_P - K_I) e with e = 0.1 (not 0.123).
  EXPECT_DOUBLE_EQ(r.trajectory.U(0, 0), -(g.K_P[0] - g.K_I[0]) * 0.1);
  // Held for a whole period: the recorded input at 1 ms is computed from the state at 1 ms.
  SimOptions exact;
  exact.quantise = false;
  const SimResult r2 = Simulate(plant, MakeLag(g), sc, exact);
  EXPECT_DOUBLE_EQ(r2.trajectory.U(0, 0), -(g.K_P[0] - g.K_I[0]) * 0.123);
}

TEST(SampledMode, OneKilohertzIsCloseToContinuousOnTheIdealModel) {
  SimulateConfig cfg = Paper("exp1_red_ideal");
  SimOptions sampled;  // 1 kHz, no quantisation on the ideal plant
  const Scenario& sc = cfg.scenarios.front();
  const double diff =
      MaxPositionDifference(Simulate(cfg.plant, cfg.controller, sc, cfg.options).trajectory,
                            Simulate(cfg.plant, cfg.controller, sc, sampled).trajectory);
  // A zero-order hold of 1 ms delays the input by ~0.5 ms: differences of order 1e-3 rad.
  EXPECT_LT(diff, 5e-3);
  EXPECT_GT(diff, 1e-7);  // and it is not the continuous loop in disguise
}

TEST(Progress, CalledEveryKProgressStepsAndChangesNothing) {
  const SimulateConfig cfg = Paper("exp1_red");
  Scenario sc = cfg.scenarios.front();
  sc.duration = 200.0;  // 200 000 steps at 1 kHz: calls at steps 0, 65536, 131072, 196608
  const SimResult plain = Simulate(cfg.plant, cfg.controller, sc, cfg.options);
  SimOptions watched = cfg.options;
  std::vector<double> seen;
  watched.progress = [&seen](double t) { seen.push_back(t); };
  const SimResult r = Simulate(cfg.plant, cfg.controller, sc, watched);
  const double h = cfg.options.Step();
  ASSERT_EQ(seen.size(), 4u);
  for (std::size_t j = 0; j < seen.size(); ++j) {
    EXPECT_EQ(seen[j], static_cast<double>(static_cast<long>(j) * SimOptions::kProgressSteps) * h);
  }
  ASSERT_EQ(r.trajectory.size(), plain.trajectory.size());
  EXPECT_EQ(r.trajectory.q, plain.trajectory.q);  // bit-identical: watching is not steering
  EXPECT_EQ(r.trajectory.u, plain.trajectory.u);
}

TEST(Divergence, UnstableIntegrationIsReportedNotReturnedAsNaN) {
  // A stiff loop (K_P = 1e6 N m/rad on 1e-3 kg m^2, w = 3e4 rad/s) is beyond RK4's stability at
  // 1 ms: the run stops with a message.
  Plant plant = MakeSingleAxis(JointKind::kRevolute, 1e-3, 0.0);
  const Controller c = MakeLag(GainsFromShape({V1(1e6), V1(1.0), V1(1.5)}));
  Scenario sc;
  sc.target = V1(1.0);
  const SimResult r = Simulate(plant, c, sc, SimOptions{});
  EXPECT_FALSE(r.summary.usable());
  EXPECT_NE(r.summary.message.find("simulation diverged at t = "), std::string::npos)
      << r.summary.message;
  EXPECT_NE(r.summary.message.find("axis"), std::string::npos);
  for (double q : r.trajectory.q) EXPECT_TRUE(std::isfinite(q));
}

TEST(EnumNames, ScenarioTypesAndModesRoundTrip) {
  test::ExpectRoundTrip(kScenarioTypeNames, static_cast<const char* (*)(ScenarioType)>(&ToString),
                        &ParseScenarioType);
  test::ExpectRoundTrip(kSimModeNames, static_cast<const char* (*)(SimMode)>(&ToString),
                        &ParseSimMode);
  // Complete: four types and two modes, the last enumerator of each named.
  EXPECT_EQ(std::size(kScenarioTypeNames), 4u);
  EXPECT_STREQ(ToString(ScenarioType::kSetPoints), "set_points");
  EXPECT_EQ(std::size(kSimModeNames), 2u);
  EXPECT_STREQ(ToString(SimMode::kContinuous), "continuous");
  EXPECT_EQ(NamesIn(kScenarioTypeNames), "step, clamp, force_step or set_points");
  EXPECT_EQ(NamesIn(kSimModeNames), "sampled or continuous");
}

// The work bounds' rule (the CLI's --max-samples and --max-steps check with it).
TEST(WorkLimits, ValidateNamesTheBound) {
  EXPECT_NO_THROW(WorkLimits{}.Validate());
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    SCOPED_TRACE(bad);
    WorkLimits samples, steps;
    samples.max_samples = bad;
    steps.max_steps = bad;
    EXPECT_EQ(test::KeyOf([&] { samples.Validate(); }), "max_samples[-1]");
    EXPECT_NE(test::ErrorOf([&] { samples.Validate(); }).find("it must be positive and finite"),
              std::string::npos);
    EXPECT_EQ(test::KeyOf([&] { steps.Validate(); }), "max_steps[-1]");
  }
}

}  // namespace
}  // namespace pbtune
