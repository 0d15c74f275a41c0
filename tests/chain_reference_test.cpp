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

// One line per stored row: "config scenario k t q... v... u... xc... Hd", and one
// "config scenario counts steps events samples" line per run.
std::vector<std::string> Lines(const RefRun& run, const SimResult& r) {
  std::vector<std::string> lines;
  const Trajectory& tr = r.trajectory;
  char buf[64];
  auto put = [&](std::ostringstream& s, double x) {
    std::snprintf(buf, sizeof buf, " %.17g", x);
    s << buf;
  };
  {
    std::ostringstream s;
    s << run.config << ' ' << run.scenario << " counts " << r.summary.steps << ' '
      << r.summary.friction_events << ' ' << tr.size();
    lines.push_back(s.str());
  }
  for (std::size_t k = 0; k < tr.size(); k += kEvery) {
    std::ostringstream s;
    s << run.config << ' ' << run.scenario << ' ' << k;
    put(s, tr.t[k]);
    for (int i = 0; i < tr.n; ++i) put(s, tr.Q(k, i));
    for (int i = 0; i < tr.n; ++i) put(s, tr.V(k, i));
    for (int j = 0; j < tr.m; ++j) put(s, tr.U(k, j));
    for (int j = 0; j < tr.nc; ++j) put(s, tr.xc[k * tr.nc + j]);
    put(s, tr.has_energy ? tr.Hd[k] : 0.0);
    lines.push_back(s.str());
  }
  return lines;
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

std::vector<double> Numbers(std::istringstream& s) {
  std::vector<double> out;
  double x;
  while (s >> x) out.push_back(x);
  return out;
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
  std::ifstream in(test::SourcePath("tests/data/chain_reference.txt"));
  ASSERT_TRUE(in.good());
  std::map<std::string, std::string> stored;  // "config scenario k" -> the numbers
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string config, scenario, k;
    s >> config >> scenario >> k;
    std::string rest;
    std::getline(s, rest);
    stored[config + ' ' + scenario + ' ' + k] = rest;
  }
  std::size_t compared = 0;
  for (const RefRun& run : kRuns) {
    const SimResult r = RunOf(run);
    ASSERT_EQ(r.summary.status, SimStatus::kOk) << run.config << ": " << r.summary.message;
    for (const std::string& now : Lines(run, r)) {
      std::istringstream s(now);
      std::string config, scenario, k;
      s >> config >> scenario >> k;
      const std::string key = config + ' ' + scenario + ' ' + k;
      const auto it = stored.find(key);
      ASSERT_NE(it, stored.end()) << key << " is not in the reference";
      std::istringstream ref(it->second);
      const std::vector<double> want = Numbers(ref), got = Numbers(s);
      ASSERT_EQ(want.size(), got.size()) << key;
      if (k == "counts") {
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
