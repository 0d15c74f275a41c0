// Metrics against closed forms on synthetic trajectories.
#include "pbtune/sim/metrics.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace pbtune {
namespace {

// A 1-coordinate trajectory y(t) sampled at dt with input u(t).
SimResult Synthetic(const std::function<double(double)>& y, const std::function<double(double)>& u,
                    double duration, double dt, double target) {
  SimResult r;
  Trajectory& tr = r.trajectory;
  tr.n = 1, tr.m = 1, tr.nc = 0;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    tr.t.push_back(t);
    tr.q.push_back(y(t));
    tr.v.push_back((y(t + 1e-6) - y(t - 1e-6)) / 2e-6);
    tr.u.push_back(u(t));
  }
  r.q_star = test::V1(target);
  return r;
}

Plant Axis(double limit) {
  Plant p = MakeSingleAxis(JointKind::kRevolute, 1.0, 0.0);
  p.actuator.limit = test::V1(limit);
  return p;
}

TEST(Metrics, FirstOrderStepHasClosedForms) {
  const double tau = 0.5, T = 10.0;
  const SimResult r = Synthetic([&](double t) { return 1.0 - std::exp(-t / tau); },
                                [](double) { return 0.0; }, T, 1e-4, 1.0);
  Scenario sc;
  sc.target = test::V1(1.0);
  sc.duration = T;
  const Metrics m = ComputeMetrics(Axis(1.0), sc, r, MetricOptions{});
  const CoordinateMetrics& c = m.coordinates[0];
  EXPECT_NEAR(c.iae, tau * (1 - std::exp(-T / tau)), 1e-8);
  EXPECT_NEAR(*c.overshoot, 0.0, 1e-12);
  EXPECT_NEAR(*c.settling_time, tau * std::log(50.0), 1e-4);  // e^{-t/tau} = 0.02
  // Mean of e^{-t/tau} over [T-1, T].
  EXPECT_NEAR(c.steady_state_error, tau * (std::exp(-(T - 1) / tau) - std::exp(-T / tau)), 1e-12);
  EXPECT_NEAR(c.peak_error, 1.0, 1e-12);
}

TEST(Metrics, SecondOrderOvershootMatchesDampingRatio) {
  const double zeta = 0.3, wn = 4.0, wd = wn * std::sqrt(1 - zeta * zeta);
  const double phi = std::acos(zeta);
  auto y = [&](double t) {
    return -2.0 *
           (1 - std::exp(-zeta * wn * t) * std::sin(wd * t + phi) / std::sqrt(1 - zeta * zeta));
  };
  const SimResult r = Synthetic(
      y, [](double) { return 0.0; }, 10.0, 1e-4, -2.0);
  Scenario sc;
  sc.target = test::V1(-2.0);
  const Metrics m = ComputeMetrics(Axis(1.0), sc, r, MetricOptions{});
  const double expected = 100 * std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(*m.coordinates[0].overshoot, expected, 1e-3);
}

TEST(Metrics, SaturationAndEnergyIncrease) {
  // u at the limit for t in [1, 3) of 10 s: 20 % of the samples.
  const SimResult base =
      Synthetic([](double) { return 0.0; }, [](double t) { return t >= 1 && t < 3 ? -0.5 : 0.1; },
                10, 1e-3, 0.0);
  Scenario sc;
  sc.target = test::V1(0.0);
  Metrics m = ComputeMetrics(Axis(0.5), sc, base, MetricOptions{});
  EXPECT_NEAR(m.inputs[0].saturation_fraction, 0.2, 2e-3);
  EXPECT_DOUBLE_EQ(m.inputs[0].peak, 0.5);
  EXPECT_DOUBLE_EQ(*m.inputs[0].peak_ratio, 1.0);
  EXPECT_FALSE(m.coordinates[0].overshoot.has_value());  // no step
  // H_d: 3 -> 1 -> 1.5 -> 0.5: the largest rise above the running minimum is 0.5 J.
  SimResult r = base;
  r.trajectory.has_energy = true;
  r.trajectory.Hd.assign(r.trajectory.size(), 0.5);
  r.trajectory.Hd[0] = 3, r.trajectory.Hd[1] = 1, r.trajectory.Hd[2] = 1.5;
  m = ComputeMetrics(Axis(0.5), sc, r, MetricOptions{});
  EXPECT_DOUBLE_EQ(m.energy_max_increase, 0.5);
  EXPECT_DOUBLE_EQ(m.energy_initial, 3.0);
}

// What a tuner skips (coordinates outside its cost, the actuator work) is skipped, and the rest
// is unchanged to the bit.
TEST(Metrics, SelectedCoordinatesAreTheFullMetricsBitForBit) {
  const Plant plant = MakeQuanser2Dsfj();
  Scenario sc;
  sc.target = test::V2(1.0, -1.0);
  sc.duration = 2.0;
  const SimResult r = Simulate(
      plant, MakeLag(GainsFromShape({test::V2(0.4, 0.6), test::V2(0.4, 0.2), test::V2(1.7, 1.01)})),
      sc, SimOptions{});
  const Metrics all = ComputeMetrics(plant, sc, r, MetricOptions{});
  MetricSelection some;
  some.coordinates = {0, 1};
  some.actuator_work = false;
  const Metrics part = ComputeMetrics(plant, sc, r, MetricOptions{}, some);
  ASSERT_EQ(part.coordinates.size(), 4u);
  for (int i : {0, 1}) {
    EXPECT_EQ(part.coordinates[i].iae, all.coordinates[i].iae);
    EXPECT_EQ(part.coordinates[i].steady_state_error, all.coordinates[i].steady_state_error);
    EXPECT_EQ(part.coordinates[i].overshoot, all.coordinates[i].overshoot);
    EXPECT_EQ(part.coordinates[i].settling_time, all.coordinates[i].settling_time);
  }
  EXPECT_GT(all.coordinates[2].iae, 0.0);
  EXPECT_EQ(part.coordinates[2].iae, 0.0);
  EXPECT_EQ(part.coordinates[3].name, "motor2");
  EXPECT_EQ(part.inputs[1].final_variation, all.inputs[1].final_variation);
  EXPECT_EQ(part.inputs[0].saturation_fraction, all.inputs[0].saturation_fraction);
  EXPECT_GT(all.actuator_work, 0.0);
  EXPECT_EQ(part.actuator_work, 0.0);
}

TEST(Metrics, ClampCountsFromRelease) {
  // Held at 0 until 2 s, then a first-order rise: settling counted from the release.
  const double tau = 0.4;
  const SimResult r =
      Synthetic([&](double t) { return t < 2 ? 0.0 : 1 - std::exp(-(t - 2) / tau); },
                [](double) { return 0.0; }, 10, 1e-4, 1.0);
  Scenario sc;
  sc.type = ScenarioType::kClamp;
  sc.release_time = 2.0;
  sc.target = test::V1(1.0);
  const Metrics m = ComputeMetrics(Axis(1.0), sc, r, MetricOptions{});
  EXPECT_NEAR(*m.coordinates[0].settling_time, tau * std::log(50.0), 1e-4);
  // IAE from the release: the 2 s hold at error 1 is not the controller's.
  EXPECT_NEAR(m.coordinates[0].iae, tau * (1 - std::exp(-8.0 / tau)), 1e-6);
}

// A final window that reaches back before the motion start (release at 9.5 s, window [9, 10] s)
// takes the hold's error too; the IAE does not. The input's variation and the actuator work:
// u = 0.5 t + 1 (so 0.5 N m/s), qdot = 2 (t - 9.5) after the release: work = int |u qdot| dt,
// exact for the trapezoid up to the kink's sample and the quadratic's O(dt^2).
TEST(Metrics, WindowBeforeTheReleaseVariationAndWorkHaveClosedForms) {
  const double tau = 0.2, tr = 9.5, dt = 1e-4;
  SimResult r = Synthetic([&](double t) { return t < tr ? 0.0 : 1 - std::exp(-(t - tr) / tau); },
                          [](double t) { return 0.5 * t + 1.0; }, 10, dt, 1.0);
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {  // qdot_a = 2 (t - 9.5) after 9.5 s
    const double t = r.trajectory.t[k];
    r.trajectory.v[k] = t < tr ? 0.0 : 2.0 * (t - tr);
  }
  Scenario sc;
  sc.type = ScenarioType::kClamp;
  sc.release_time = tr;
  sc.target = test::V1(1.0);
  const Metrics m = ComputeMetrics(Axis(10.0), sc, r, MetricOptions{});
  const double decay = tau * (1 - std::exp(-0.5 / tau));
  EXPECT_NEAR(m.coordinates[0].steady_state_error, 0.5 + decay, 2e-8);
  EXPECT_NEAR(m.coordinates[0].iae, decay, 2e-8);
  EXPECT_NEAR(m.inputs[0].final_variation, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(m.inputs[0].peak, 6.0);
  // int_9.5^10 (0.5 t + 1) 2 (t - 9.5) dt = [t^3/3 + (1 - 4.75) t^2 - 19 t]_9.5^10
  const auto F = [](double t) { return t * t * t / 3.0 - 3.75 * t * t - 19.0 * t; };
  EXPECT_NEAR(m.actuator_work, F(10.0) - F(9.5), 1e-6);
}

TEST(Metrics, NeverSettledHasNoSettlingTime) {
  const SimResult r =
      Synthetic([](double t) { return 0.1 * t; }, [](double) { return 0.0; }, 5, 1e-3, 1.0);
  Scenario sc;
  sc.target = test::V1(1.0);
  const Metrics m = ComputeMetrics(Axis(1.0), sc, r, MetricOptions{});
  EXPECT_FALSE(m.coordinates[0].settling_time.has_value());
  EXPECT_FALSE(m.coordinates[0].settled);
}

// The final window must fit in a scenario: the rule loaders apply to every scenario of a file.
TEST(MetricOptions, FinalWindowMustFitTheScenario) {
  MetricOptions o;
  o.final_window = 2.0;
  Scenario s;
  s.duration = 2.0;
  EXPECT_NO_THROW(o.ValidateFor(s));  // the window may be the whole run
  s.duration = 1.5;
  EXPECT_EQ(test::KeyOf([&] { o.ValidateFor(s); }), "duration[-1]");
  EXPECT_NE(test::ErrorOf([&] {
              o.ValidateFor(s);
            }).find("duration is shorter than metrics.final_window"),
            std::string::npos);
}

}  // namespace
}  // namespace pbtune
