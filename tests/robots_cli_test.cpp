// The shipped robots through the commands: the Pelican vertical 2-DoF direct-drive arm and the
// PUMA 560 with flexible joints 1-3 (configs/robots/), their hand-chosen saturated lags with
// gravity compensation (configs/gains/pelican_satlag.yaml, puma560_satlag.yaml) and simulate
// configs (configs/simulate/). What is checked is physics:
// - the ideal compensated Pelican comes to rest at its target (the only equilibrium of the loop
//   with u* = g(q*));
// - without compensation it comes to rest where gravity balances the saturated law, g(q) =
//   -K_P a1 tanh(b1 (q - q*)), solved here by Newton's method on the book's closed-form g(q)
//   (Kelly, Santibanez, Loria 2005), independently of the chain code;
// - the rig-like runs settle within the band dry friction leaves, |e| <= F_s / (K~_P - k_g);
// - verify passes both gain files, and without compensation fails C2 naming the joint and u*;
// - a broken URDF behind an overlay is an input error of verify and analyze naming the URDF's
//   file and line, with nothing written.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;

// The Pelican's gravity (Kelly et al., Table 5.1, as in pelican_2dof.urdf's comment):
// g(q) = [a sin q1 + b sin(q1 + q2); b sin(q1 + q2)], a = (m1 lc1 + m2 l1) g0, b = m2 lc2 g0.
constexpr double kM1 = 6.5225, kM2 = 2.0458, kL1 = 0.26, kLc1 = 0.0983, kLc2 = 0.0229, kG0 = 9.81;
constexpr double kA = (kM1 * kLc1 + kM2 * kL1) * kG0;  // N m
constexpr double kB = kM2 * kLc2 * kG0;                // N m

Eigen::Vector2d PelicanGravity(const Eigen::Vector2d& q) {
  return {kA * std::sin(q[0]) + kB * std::sin(q[0] + q[1]), kB * std::sin(q[0] + q[1])};
}

// The Pelican gains (configs/gains/pelican_satlag.yaml).
const Eigen::Vector2d kTarget(0.8, 0.6);              // rad
const Eigen::Vector2d kSat(250.0 * 0.4, 60.0 * 0.2);  // N m, K_P alpha_1
const Eigen::Vector2d kBeta1(1.0, 2.5);               // 1/rad

std::string Robots(const std::string& name) { return test::SourcePath("configs/" + name); }

// The last row of a trajectory CSV, by column name.
std::vector<double> LastRow(const std::string& csv, std::vector<std::string>* header) {
  std::ifstream in(csv);
  std::string line, last;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header->push_back(cell);
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') last = line;
  std::vector<double> row;
  std::stringstream rs(last);
  for (std::string cell; std::getline(rs, cell, ',');) row.push_back(std::stod(cell));
  return row;
}

double Column(const std::vector<double>& row, const std::vector<std::string>& header,
              const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return it == header.end() ? NAN : row[it - header.begin()];
}

class RobotsCli : public test::TempFolderTest {
 protected:
  test::CliRun Pbtune(const std::string& args) { return test::RunPbtune(args, dir_); }

  // A copy of a shipped config in the temporary folder, its relative plant path made absolute,
  // with `from` replaced by `to`.
  std::string Variant(const std::string& shipped, const std::string& from, const std::string& to,
                      const std::string& name) {
    std::string text = test::ReadFile(Robots(shipped));
    const std::size_t at = text.find("../robots/");
    EXPECT_NE(at, std::string::npos);
    text.replace(at, 10, Robots("robots/"));
    if (!from.empty()) {
      const std::size_t f = text.find(from);
      EXPECT_NE(f, std::string::npos) << from;
      text.replace(f, from.size(), to);
    }
    return Write(name, text);
  }

  // The rest position of the Pelican's simulated step (shoulder, elbow), rad.
  Eigen::Vector2d RestOf(const std::string& config) {
    const test::CliRun r = Pbtune("simulate " + config + " --quiet -o " + Path("t.csv"));
    EXPECT_EQ(r.status, 0) << r.err;
    std::vector<std::string> header;
    const std::vector<double> row = LastRow(Path("t.csv"), &header);
    return {Column(row, header, "q_shoulder[rad]"), Column(row, header, "q_elbow[rad]")};
  }
};

TEST_F(RobotsCli, IdealPelicanWithCompensationRestsAtTheTarget) {
  const Eigen::Vector2d q = RestOf(Robots("simulate/pelican_step_ideal.yaml"));
  // The loop's only equilibrium with u* = g(q*) is q*: the lag's integrator holds no offset.
  EXPECT_LT((q - kTarget).cwiseAbs().maxCoeff(), 1e-4) << q.transpose();
}

TEST_F(RobotsCli, IdealPelicanWithoutCompensationSagsToTheClosedForm) {
  const Eigen::Vector2d q =
      RestOf(Variant("simulate/pelican_step_ideal.yaml", "gravity_compensation: true",
                     "gravity_compensation: false", "sag.yaml"));
  // At rest x_c = e, so the law gives u = -K_P a1 tanh(b1 e): g(q) + K_P a1 tanh(b1 e) = 0.
  Eigen::Vector2d x = kTarget;
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d e = x - kTarget;
    Eigen::Vector2d f = PelicanGravity(x);
    Eigen::Matrix2d J;
    const double c1 = std::cos(x[0]), c12 = std::cos(x[0] + x[1]);
    J << kA * c1 + kB * c12, kB * c12, kB * c12, kB * c12;
    for (int i = 0; i < 2; ++i) {
      const double t = std::tanh(kBeta1[i] * e[i]);
      f[i] += kSat[i] * t;
      J(i, i) += kSat[i] * kBeta1[i] * (1.0 - t * t);
    }
    x -= J.partialPivLu().solve(f);
  }
  ASSERT_LT((PelicanGravity(x) +
             (kSat.array() * (kBeta1.array() * (x - kTarget).array()).tanh()).matrix())
                .norm(),
            1e-12);
  // The sag is real (gravity pulls the arm down, both joints below their targets) ...
  EXPECT_LT(x[0], kTarget[0] - 0.05);
  // ... and the simulated arm rests there.
  EXPECT_LT((q - x).cwiseAbs().maxCoeff(), 1e-4) << q.transpose() << " vs " << x.transpose();
}

TEST_F(RobotsCli, RigLikePelicanSettlesInsideTheFrictionBand) {
  const test::CliRun r = Pbtune("simulate " + Robots("simulate/pelican_step.yaml") +
                                " --quiet --metrics-json " + Path("m.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(test::ReadFile(Path("m.json")));
  const auto& coords = m["scenarios"]["step"]["coordinates"];
  ASSERT_EQ(coords.size(), 2u);
  // Stuck at rest, |K~_P e - Hess V e| <= F_s: |e| <= F_s,max / (K~_P - k_g), k_g = 12.0 N m/rad
  // (the overlay's largest breakaway or Coulomb level per joint; K~_P = K_P a1 b1).
  const double fs[2] = {8.3, 1.75}, kp[2] = {100.0, 30.0}, kg = 12.0;
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    const double e = std::abs(coords[i]["steady_state_error_rad"].get<double>());
    EXPECT_LE(e, fs[i] / (kp[i] - kg));
    EXPECT_TRUE(coords[i]["settling_time_s"].is_number()) << coords[i].dump();
  }
}

TEST_F(RobotsCli, VerifyPassesTheShippedGainsAndFailsC2WithoutCompensation) {
  for (const char* gains : {"gains/pelican_satlag.yaml", "gains/puma560_satlag.yaml"}) {
    const test::CliRun r = Pbtune("verify " + Robots(gains));
    EXPECT_EQ(r.status, 0) << gains << "\n" << r.out << r.err;
    EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
  }
  const std::string off = Variant("gains/pelican_satlag.yaml", "gravity_compensation: true",
                                  "gravity_compensation: false", "off.yaml");
  const test::CliRun r = Pbtune("verify " + off);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  std::string c2_fail;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("FAIL", 0) == 0 && line.find("C2") != std::string::npos) c2_fail += line + "\n";
  EXPECT_NE(c2_fail.find("shoulder"), std::string::npos) << r.out;
  EXPECT_NE(c2_fail.find("u*"), std::string::npos) << r.out;
}

// The Pelican's tune on a short budget, as a user runs it: the constraints it prints include the
// sampled loop's stability at both targets, it says that no C3 constraint applies to the
// saturated lag and why, and the gains it writes pass verify (loop_stability included).
TEST_F(RobotsCli, TuneConstrainsTheSampledLoopAndSaysWhyNoC3) {
  const std::string spec = Variant("tune/pelican_satlag.yaml", "max_evaluations: 3000",
                                   "max_evaluations: 30", "spec.yaml");
  const test::CliRun r = Pbtune("tune " + spec + " -o " + Path("gains.yaml") + " --quiet");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(" loop_stability up -"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" loop_stability out -"), std::string::npos) << r.out;
  const std::size_t from = r.out.find("constraints (g <= 0 holds):");
  ASSERT_NE(from, std::string::npos) << r.out;
  const std::string constraints = r.out.substr(from, r.out.find('\n', from) - from);
  EXPECT_EQ(constraints.find(" C3 "), std::string::npos) << constraints;
  EXPECT_NE(r.out.find("note: no C3 constraint: for the saturated lag (30) verify makes only C2's "
                       "local statement"),
            std::string::npos)
      << r.out;
  const test::CliRun v = Pbtune("verify " + Path("gains.yaml"));
  EXPECT_EQ(v.status, 0) << v.out << v.err;
  EXPECT_NE(v.out.find("PASS  loop_stability"), std::string::npos) << v.out;
}

// An overlay whose URDF is broken, as verify and analyze read it: exit 2, one line naming the
// URDF's file and line, nothing written.
TEST_F(RobotsCli, BrokenUrdfBehindAnOverlayIsAnInputErrorOfVerifyAndAnalyze) {
  const std::string good = test::ReadFile(Robots("robots/pelican_2dof.urdf"));
  struct Case {
    std::string name, from, to, what;
  };
  const std::string loop =
      "  <joint name=\"loop\" type=\"fixed\">\n"
      "    <parent link=\"tool0\"/><child link=\"link1\"/>\n"
      "  </joint>\n</robot>";
  const std::vector<Case> cases = {
      {"closed chain", "</robot>", loop, "closed"},
      {"joint missing", "name=\"elbow\" type=\"revolute\"", "name=\"knee\" type=\"revolute\"",
       "elbow"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::string urdf = good;
    const std::size_t at = urdf.find(c.from);
    ASSERT_NE(at, std::string::npos);
    urdf.replace(at, c.from.size(), c.to);
    const std::string arm = Write("arm.urdf", urdf);
    std::string overlay = test::ReadFile(Robots("robots/pelican_2dof.yaml"));
    overlay.replace(overlay.find("urdf: pelican_2dof.urdf"), 23, "urdf: " + arm);
    const std::string plant = Write("arm.yaml", overlay);
    std::string gains = test::ReadFile(Robots("gains/pelican_satlag.yaml"));
    gains.replace(gains.find("../robots/pelican_2dof.yaml"), 27, plant);
    const std::string gain_file = Write("gains.yaml", gains);
    for (const std::string& cmd : {"verify " + gain_file + " --junit " + Path("v.xml"),
                                   "analyze " + gain_file + " --json " + Path("a.json")}) {
      SCOPED_TRACE(cmd);
      const test::CliRun r = Pbtune(cmd);
      EXPECT_EQ(r.status, 2) << r.out << r.err;
      EXPECT_EQ(r.err.rfind("pbtune: ", 0), 0u) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      // "<file>:<line>:" of the URDF (a joint missing from the URDF is named at the overlay's
      // joints, with the URDF's path in the message).
      const std::string named = c.what == "closed" ? arm + ":" : "arm.yaml:";
      EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(arm), std::string::npos) << r.err;
      if (c.what == "closed") {  // the line of the joint that closes the loop
        const std::size_t loop_at = urdf.find("<joint name=\"loop\"");
        const int line =
            1 + static_cast<int>(std::count(urdf.begin(), urdf.begin() + loop_at, '\n'));
        EXPECT_NE(r.err.find(arm + ":" + std::to_string(line) + ":"), std::string::npos) << r.err;
      }
      EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(Path("v.xml")));
      EXPECT_FALSE(fs::exists(Path("a.json")));
    }
  }
}

}  // namespace
}  // namespace pbtune
