// The accuracy study of the continuous mode's RK4 step: every shipped ideal config
// (configs/paper/*_ideal.yaml, configs/simulate/*_ideal.yaml), every scenario, run at the step
// the config ships and at a step ten times finer (the reference). The metrics `pbtune simulate`
// prints (e_ss, overshoot, settling, IAE, peak |u|, peak/limit, at limit, H_d's first and last
// value, actuator work) must read the same to the digits its table prints (or sit on a rounding
// tie, below): the config's step changes no printed result. The largest differences are printed
// (docs/simulate.md gives them as scripts/results.py computes them with the CLI).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pbtune/io/config.hpp"
#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

std::vector<std::string> IdealConfigs() {
  std::vector<std::string> out;
  for (const char* folder : {"configs/paper", "configs/simulate"}) {
    for (const auto& entry : std::filesystem::directory_iterator(test::SourcePath(folder))) {
      const std::string name = entry.path().filename().string();
      if (name.size() > 11 && name.compare(name.size() - 11, 11, "_ideal.yaml") == 0) {
        out.push_back(entry.path().string());
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A number as the simulate table prints it (`digits` significant digits, %g style).
std::string Printed(double x, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

// The same printed number, or a rounding tie: the two values agree to 1e-12 relative and sit on
// either side of a printed digit's boundary. Settling times are sample instants (k x 1 ms), and
// k steps of h and 10 k steps of h / 10 differ in the last bits (7.235 s prints 7.23 or 7.24).
bool SamePrinted(double a, double b, int digits) {
  return Printed(a, digits) == Printed(b, digits) ||
         std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}
bool SamePrinted(const std::optional<double>& a, const std::optional<double>& b, int digits) {
  return a.has_value() == b.has_value() && (!a || SamePrinted(*a, *b, digits));
}

// Every number of MetricsTable (src/io/simulate_output.cpp) at the digits it prints, but H_d's
// "largest increase": on the ideal model that is the energy's rounding noise, not a metric.
void ExpectSamePrintedMetrics(const Metrics& a, const Metrics& b) {
  ASSERT_EQ(a.coordinates.size(), b.coordinates.size());
  for (std::size_t i = 0; i < a.coordinates.size(); ++i) {
    const CoordinateMetrics &x = a.coordinates[i], &y = b.coordinates[i];
    SCOPED_TRACE(x.name);
    EXPECT_TRUE(SamePrinted(x.steady_state_error, y.steady_state_error, 3))
        << "e_ss " << x.steady_state_error << " vs " << y.steady_state_error;
    EXPECT_TRUE(SamePrinted(x.overshoot, y.overshoot, 3))
        << "overshoot " << x.overshoot.value_or(-1) << " vs " << y.overshoot.value_or(-1);
    EXPECT_TRUE(SamePrinted(x.settling_time, y.settling_time, 3))
        << "settling " << x.settling_time.value_or(-1) << " vs " << y.settling_time.value_or(-1);
    EXPECT_TRUE(SamePrinted(x.iae, y.iae, 3)) << "IAE " << x.iae << " vs " << y.iae;
  }
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (std::size_t j = 0; j < a.inputs.size(); ++j) {
    const InputMetrics &x = a.inputs[j], &y = b.inputs[j];
    SCOPED_TRACE(x.name);
    EXPECT_TRUE(SamePrinted(x.peak, y.peak, 4)) << "peak |u| " << x.peak << " vs " << y.peak;
    EXPECT_TRUE(SamePrinted(x.peak_ratio, y.peak_ratio, 3)) << "peak/limit";
    EXPECT_TRUE(SamePrinted(100.0 * x.saturation_fraction, 100.0 * y.saturation_fraction, 3))
        << "at limit " << x.saturation_fraction << " vs " << y.saturation_fraction;
  }
  EXPECT_EQ(a.has_energy, b.has_energy);
  EXPECT_TRUE(SamePrinted(a.energy_initial, b.energy_initial, 4)) << "H_d initial";
  EXPECT_TRUE(SamePrinted(a.energy_final, b.energy_final, 4))
      << "H_d final " << a.energy_final << " vs " << b.energy_final;
  EXPECT_TRUE(SamePrinted(a.actuator_work, b.actuator_work, 4))
      << "actuator work " << a.actuator_work << " vs " << b.actuator_work;
}

// Whether any printed number differs (for the test that the comparison can fail).
bool AnyPrintedDifference(const Metrics& a, const Metrics& b) {
  for (std::size_t i = 0; i < a.coordinates.size(); ++i) {
    const CoordinateMetrics &x = a.coordinates[i], &y = b.coordinates[i];
    if (!SamePrinted(x.steady_state_error, y.steady_state_error, 3) ||
        !SamePrinted(x.overshoot, y.overshoot, 3) ||
        !SamePrinted(x.settling_time, y.settling_time, 3) || !SamePrinted(x.iae, y.iae, 3)) {
      return true;
    }
  }
  return false;
}

struct StudyRun {
  SimResult result;
  Metrics metrics;
};

StudyRun RunAt(const SimulateConfig& cfg, const Scenario& sc, double step) {
  SimOptions options = cfg.options;
  options.step = step;
  StudyRun run;
  run.result = Simulate(cfg.plant, cfg.controller, sc, options);
  EXPECT_TRUE(run.result.summary.usable()) << run.result.summary.message;
  run.metrics = ComputeMetrics(cfg.plant, sc, run.result, cfg.metrics);
  return run;
}

// Largest |a - b| of a metric over the coordinates (optional ones where both have a value).
template <typename Get>
double LargestDifference(const Metrics& a, const Metrics& b, Get get) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.coordinates.size(); ++i) {
    const auto x = get(a.coordinates[i]), y = get(b.coordinates[i]);
    if (x && y) d = std::max(d, std::abs(*x - *y));
  }
  return d;
}

TEST(IdealStepStudy, PrintedMetricsEqualATenTimesFinerReference) {
  const std::vector<std::string> configs = IdealConfigs();
  ASSERT_GE(configs.size(), 5u);  // the paper's four ideal configs and the Pelican's
  for (const std::string& path : configs) {
    const SimulateConfig cfg = LoadSimulateConfig(path);
    ASSERT_EQ(cfg.options.mode, SimMode::kContinuous) << path;
    const double step = cfg.options.step;
    for (const Scenario& sc : cfg.scenarios) {
      SCOPED_TRACE(path + ", scenario " + sc.name);
      const StudyRun at = RunAt(cfg, sc, step), ref = RunAt(cfg, sc, step / 10.0);
      // The same recorded instants (record_interval is a multiple of both steps; the
      // times are sums of steps, equal to rounding).
      const std::vector<double>&ta = at.result.trajectory.t, &tr = ref.result.trajectory.t;
      ASSERT_EQ(ta.size(), tr.size());
      for (std::size_t k = 0; k < ta.size(); ++k) ASSERT_NEAR(ta[k], tr[k], 1e-9) << k;
      ExpectSamePrintedMetrics(at.metrics, ref.metrics);
      double dq = 0.0;
      const Trajectory& a = at.result.trajectory;
      for (std::size_t k = 0; k < a.q.size(); ++k) {
        dq = std::max(dq, std::abs(a.q[k] - ref.result.trajectory.q[k]));
      }
      using C = CoordinateMetrics;
      auto opt = [](double x) { return std::optional<double>(x); };
      double sat = 0.0;
      for (std::size_t j = 0; j < at.metrics.inputs.size(); ++j) {
        sat = std::max(sat, std::abs(at.metrics.inputs[j].saturation_fraction -
                                     ref.metrics.inputs[j].saturation_fraction));
      }
      std::printf(
          "%s %s: step %g s vs %g s: largest |difference| q %.2g, e_ss %.2g, overshoot %.2g %%, "
          "settling %.2g s, IAE %.2g, at limit %.2g %%\n",
          std::filesystem::path(path).filename().c_str(), sc.name.c_str(), step, step / 10.0, dq,
          LargestDifference(at.metrics, ref.metrics,
                            [&](const C& c) { return opt(c.steady_state_error); }),
          LargestDifference(at.metrics, ref.metrics, [](const C& c) { return c.overshoot; }),
          LargestDifference(at.metrics, ref.metrics, [](const C& c) { return c.settling_time; }),
          LargestDifference(at.metrics, ref.metrics, [&](const C& c) { return opt(c.iae); }),
          100.0 * sat);
    }
  }
}

// The comparison can fail: at a step 40 times the shipped one, Exp. 1 red's ideal run prints
// other metrics than the reference.
TEST(IdealStepStudy, ACoarseStepChangesThePrintedMetrics) {
  const SimulateConfig cfg =
      LoadSimulateConfig(test::SourcePath("configs/paper/exp1_red_ideal.yaml"));
  const Scenario& sc = cfg.FindScenario("step");
  const StudyRun coarse = RunAt(cfg, sc, 0.04), ref = RunAt(cfg, sc, cfg.options.step / 10.0);
  EXPECT_TRUE(AnyPrintedDifference(coarse.metrics, ref.metrics));
}

}  // namespace
}  // namespace pbtune
