// The simulator's trajectories of the shipped URDF robots against a stored reference
// (tests/data/chain_reference.txt), written before the chain's dynamics were rewritten for speed
// (docs/performance.md, "Chain dynamics"): every 250th recorded sample of the positions,
// velocities, inputs, controller states and H_d of the shipped robots' simulate configs (the
// PUMA 560 and the Pelican rig-like: sampled, friction per direction, quantisation, gravity
// compensation; the Pelican ideal: continuous), 17 significant digits, and each run's RK4 step
// and friction event counts. The rewrite keeps the model and the integrator and changes only the
// order of floating-point operations, so positions must agree to 1e-9 rad and the counts exactly.
//
// To rewrite the reference after a change of the physics (not of speed):
//   PBTUNE_WRITE_CHAIN_REFERENCE=tests/data/chain_reference.txt ./build/chain_reference_test
#include <gtest/gtest.h>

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
  const char* config;  // configs/simulate/<config>.yaml
  const char* scenario;
};
constexpr RefRun kRuns[] = {
    {"puma560_step", "step"}, {"pelican_step", "step"}, {"pelican_step_ideal", "step"}};

// The run's reference lines (reference_rows.hpp).
std::vector<std::string> Lines(const RefRun& run, const SimResult& r) {
  return test::ReferenceLines(run.config, run.scenario, r, kEvery, true);
}

// The reference was written with the continuous run at the 0.5 ms step the ideal config had then;
// it ships 1 ms now (tests/ideal_step_study_test.cpp), and this test pins the dynamics, not the
// config's step.
constexpr double kReferenceContinuousStep = 5e-4;  // s

SimResult RunOf(const RefRun& run) {
  SimulateConfig cfg =
      LoadSimulateConfig(test::SourcePath(std::string("configs/simulate/") + run.config + ".yaml"));
  if (cfg.options.mode == SimMode::kContinuous) cfg.options.step = kReferenceContinuousStep;
  Scenario scenario = cfg.FindScenario(run.scenario);
  if (std::string(run.config) == "puma560_step") {
    // The reference was written when this config gave the motors' target to 8 digits; it now
    // gives the links' (target_links), from which pbtune solves q_a* (4e-9 rad away). The
    // reference's target keeps the comparison one of the dynamics alone.
    const double motors[] = {0.5, -0.49832977, 0.50002370, 0.5, 0.5, 0.5};  // rad, q_a*
    EXPECT_NEAR((scenario.target - Vec::Map(motors, 6)).cwiseAbs().maxCoeff(), 0.0, 1e-8);
    scenario.target = Vec::Map(motors, 6);
  }
  return Simulate(cfg.plant, cfg.controller, scenario, cfg.options);
}

TEST(ChainReference, RobotTrajectoriesMatchTheStoredReference) {
  if (const char* path = std::getenv("PBTUNE_WRITE_CHAIN_REFERENCE")) {
    std::ofstream out(path);
    out << "# config scenario counts steps friction_events samples | config scenario k t q(n) "
           "v(n) u(m) xc(nc) Hd; SI units (s, rad, rad/s, N m, x_c in rad, H_d in J)\n";
    for (const RefRun& run : kRuns) {
      for (const std::string& line : Lines(run, RunOf(run))) out << line << '\n';
    }
    GTEST_SKIP() << "wrote " << path;
  }
  const std::map<std::string, std::vector<double>> stored = test::ReadReference(
      test::SourcePath("tests/data/chain_reference.txt"));  // "config scenario k" -> numbers
  ASSERT_FALSE(stored.empty());
  std::size_t compared = 0;
  for (const RefRun& run : kRuns) {
    const SimResult r = RunOf(run);
    ASSERT_EQ(r.summary.status, SimStatus::kOk) << run.config << ": " << r.summary.message;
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
      const std::size_t n = static_cast<std::size_t>(r.trajectory.n);
      for (std::size_t i = 0; i < got.size(); ++i) {
        // t, then q (rad): 1e-9; v, u, x_c: 1e-7 of their unit (rad/s, N m, rad); H_d (J, the
        // last entry, up to 130 J): 1e-9 relative.
        const double tol = i <= n               ? 1e-9
                           : i + 1 < got.size() ? 1e-7
                                                : 1e-9 * (1.0 + std::abs(want[i]));
        EXPECT_NEAR(got[i], want[i], tol) << key << " entry " << i;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared + std::size(kRuns), stored.size()) << "the reference has rows no run made";
}

}  // namespace
}  // namespace pbtune
