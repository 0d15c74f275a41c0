// The simulator's trajectories against a stored reference (tests/data/sim_reference.txt),
// written by the simulator before its hot loop was rewritten for speed (docs/performance.md):
// every 250th recorded sample of the positions, velocities, inputs and controller states of
// the shipped paper configs, rig-like (sampled, friction, quantisation) and ideal (continuous),
// 17 significant digits, and each run's RK4 step and friction event counts. The rewrite keeps the
// integrator and the arithmetic, so positions must agree to 1e-9 rad and the counts exactly (a
// change of arithmetic that is not of the physics keeps this reference and this tolerance). The
// test prints how far the runs are from the reference.
//
// To rewrite the reference after a change of the physics (not of speed):
//   PBTUNE_WRITE_SIM_REFERENCE=tests/data/sim_reference.txt ./build/tests/sim_reference_test
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pbtune/io/config.hpp"
#include "pbtune/sim/simulator.hpp"
#include "reference_rows.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

constexpr std::size_t kEvery = 250;  // recorded samples between stored rows

struct RefRun {
  const char* config;
  const char* scenario;
};
constexpr RefRun kRuns[] = {{"exp1_red", "step"},          {"exp1_red_ideal", "step"},
                            {"exp1_blue", "step"},         {"exp2_satlag", "step"},
                            {"exp2_satlag", "clamp"},      {"exp2_pid", "clamp"},
                            {"exp2_satlag_ideal", "clamp"}};

// The run's reference lines (reference_rows.hpp).
std::vector<std::string> Lines(const RefRun& run, const SimResult& r) {
  return test::ReferenceLines(run.config, run.scenario, r, kEvery, false);
}

// The reference was written with the continuous runs at the 0.5 ms step the ideal configs had
// then; they ship 1 ms now (tests/ideal_step_study_test.cpp), and this test pins the simulator's
// arithmetic, not the configs' step.
constexpr double kReferenceContinuousStep = 5e-4;  // s

SimResult RunOf(const RefRun& run) {
  SimulateConfig cfg =
      LoadSimulateConfig(test::SourcePath(std::string("configs/paper/") + run.config + ".yaml"));
  if (cfg.options.mode == SimMode::kContinuous) cfg.options.step = kReferenceContinuousStep;
  return Simulate(cfg.plant, cfg.controller, cfg.FindScenario(run.scenario), cfg.options);
}

TEST(SimReference, TrajectoriesMatchTheStoredReference) {
  if (const char* path = std::getenv("PBTUNE_WRITE_SIM_REFERENCE")) {
    std::ofstream out(path);
    out << "# config scenario counts steps friction_events samples | config scenario k t q(n) "
           "v(n) u(m) xc(nc); SI units (s, rad, rad/s, N m, x_c in rad, a PID's integral in rad "
           "s)\n";
    for (const RefRun& run : kRuns) {
      for (const std::string& line : Lines(run, RunOf(run))) out << line << '\n';
    }
    GTEST_SKIP() << "wrote " << path;
  }
  const std::map<std::string, std::vector<double>> stored = test::ReadReference(
      test::SourcePath("tests/data/sim_reference.txt"));  // "config scenario k" -> numbers
  ASSERT_FALSE(stored.empty());
  std::size_t compared = 0;
  double worst_q = 0.0;       // rad, the largest position difference seen
  double worst_other = 0.0;   // the largest difference of v, u, x_c (each in its unit)
  std::size_t differing = 0;  // rows with any entry not equal to the stored one
  for (const RefRun& run : kRuns) {
    const SimResult r = RunOf(run);
    for (const std::string& now : Lines(run, r)) {
      const test::ReferenceRow row = test::SplitReferenceLine(now);
      const std::string& key = row.key;
      const auto it = stored.find(key);
      ASSERT_NE(it, stored.end()) << key << " is not in the reference";
      const std::vector<double>& want = it->second;
      const std::vector<double>& got = row.numbers;
      ASSERT_EQ(want.size(), got.size()) << key;
      if (row.k == "counts") {
        EXPECT_EQ(want, got) << key << ": RK4 steps, friction events, samples";
        continue;
      }
      const int n = r.trajectory.n;
      for (std::size_t i = 0; i < got.size(); ++i) {
        // t, then q (rad): 1e-9; v, u, x_c: 1e-7 of their unit (rad/s, N m, rad).
        const double tol = i <= static_cast<std::size_t>(n) ? 1e-9 : 1e-7;
        EXPECT_NEAR(got[i], want[i], tol) << key << " entry " << i;
        if (i >= 1 && i <= static_cast<std::size_t>(n)) {
          worst_q = std::max(worst_q, std::abs(got[i] - want[i]));
        } else if (i > static_cast<std::size_t>(n)) {
          worst_other = std::max(worst_other, std::abs(got[i] - want[i]));
        }
      }
      if (got != want) ++differing;
      ++compared;
    }
  }
  EXPECT_EQ(compared + std::size(kRuns), stored.size()) << "the reference has rows no run made";
  std::printf(
      "largest position difference from the reference: %.3g rad; of v, u, x_c: %.3g; "
      "%zu of %zu rows differ\n",
      worst_q, worst_other, differing, compared);
}

}  // namespace
}  // namespace pbtune
