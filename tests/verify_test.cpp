// pbtune verify: every check just inside (passes) and just outside (fails) its boundary, the
// messages, JUnit XML parsed back, and the shipped files' expected outcomes.
#include "pbtune/verify.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <sys/wait.h>
#include <tinyxml2.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "pbtune/config.hpp"
#include "pbtune/output.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

using test::V2;

constexpr double kEps = 1e-6;  // relative distance to a boundary

Plant Rig() {
  Plant p = MakeQuanser2Dsfj();
  p.actuator.limit = V2(0.5, 0.35);
  return p;
}

// Exp. 1 red's gains with R_c of joint 2 replaced.
Controller LagWithRc2(double rc2) {
  LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  g.R_c[1] = rc2;
  return MakeLag(g);
}

Controller SatLag() {
  const LagGains g = GainsFromShape({V2(0.15, 1.2), V2(2.0, 1.0), V2(1.7, 1.01)});
  return MakeSaturatedLag(g, V2(1.7, 0.28), V2(4.0, 0.7), V2(0.8, 2.8), V2(0.8, 2.8));
}

VerifyOptions Quick() {
  VerifyOptions o;
  o.random_states = 2;
  o.duration = 3.0;
  return o;
}

const Check& Find(const VerifyReport& r, const std::string& id, const std::string& joint,
                  const std::string& quantity = "") {
  for (const Check& c : r.checks) {
    if (c.id == id && c.joint == joint && c.quantity.rfind(quantity, 0) == 0) return c;
  }
  ADD_FAILURE() << "no check " << id << " " << joint << " " << quantity;
  static const Check none;
  return none;
}

CheckStatus StatusOf(const Plant& p, const Controller& c, const std::string& id,
                     const std::string& joint, const std::string& quantity = "") {
  return Find(Verify(p, c, {V2(1.0, -1.0)}, Quick()), id, joint, quantity).status;
}

TEST(Verify, PaperExperimentOneRedPassesEverything) {
  const VerifyReport r = Verify(Rig(), LagWithRc2(833.3333), {V2(1.0, -1.0)}, Quick());
  EXPECT_TRUE(r.passed()) << VerifyTable(r, {});
  EXPECT_EQ(Find(r, "energy_certificate", "all").status, CheckStatus::kPass);
}

TEST(Verify, Corollary1AndC1AtTheirBoundary) {
  const Plant p = Rig();
  const double one_over_da = 1.0 / 0.14;
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 + kEps)), "corollary1", "motor2"), CheckStatus::kPass);
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 - kEps)), "corollary1", "motor2"), CheckStatus::kFail);
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 + kEps)), "C1", "all"), CheckStatus::kPass);
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 - kEps)), "C1", "all"), CheckStatus::kFail);
  // The message names the check, the joint, the quantity, value and bound.
  const VerifyReport r = Verify(p, LagWithRc2(7.0), {V2(1.0, -1.0)}, Quick());
  const std::string table = VerifyTable(r, {{"corollary1", "on purpose"}});
  EXPECT_NE(table.find("FAIL  corollary1         motor2   R_c vs 1/D_a = 7 rad/(N m s) > 7.14286 "
                       "rad/(N m s), margin -0.142857 rad/(N m s)  (expected: on purpose)"),
            std::string::npos)
      << table;
}

TEST(Verify, C1ForANonDiagonalDamping) {
  // Coupled motor damping: Corollary 1 no longer applies, C1 itself decides. With
  // D_a = [[0.3, c], [c, 0.14]], R_c = diag(r, r): C1 holds iff R_c - D_a^{-1} > 0.
  Plant p = Rig();
  const double c = 0.1;
  p.params.damping(2, 3) = p.params.damping(3, 2) = c;
  Eigen::Matrix2d Da;
  Da << 0.3, c, c, 0.14;
  const double need = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(Da.inverse()).eigenvalues().maxCoeff();
  LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  for (double factor : {1 + 1e-4, 1 - 1e-4}) {
    g.R_c = V2(need * factor, need * factor);
    const VerifyReport r = Verify(p, MakeLag(g), {V2(1.0, -1.0)}, Quick());
    EXPECT_EQ(Find(r, "corollary1", "motor1").status, CheckStatus::kSkipped);
    EXPECT_EQ(Find(r, "C1", "all").status, factor > 1 ? CheckStatus::kPass : CheckStatus::kFail);
  }
}

TEST(Verify, LagAndPositivityAtTheirBoundary) {
  const Plant p = Rig();
  LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  g.K_I[0] = g.K_P[0] * (1 - kEps);
  EXPECT_EQ(StatusOf(p, MakeLag(g), "lag", "motor1"), CheckStatus::kPass);
  g.K_I[0] = g.K_P[0] * (1 + kEps);
  EXPECT_EQ(StatusOf(p, MakeLag(g), "lag", "motor1"), CheckStatus::kFail);

  g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  g.K_I[1] = kEps;
  EXPECT_EQ(StatusOf(p, MakeLag(g), "positive", "motor2", "K_I"), CheckStatus::kPass);
  g.K_I[1] = -kEps;
  const VerifyReport r = Verify(p, MakeLag(g), {V2(1.0, -1.0)}, Quick());
  EXPECT_EQ(Find(r, "positive", "motor2", "K_I").status, CheckStatus::kFail);
  EXPECT_EQ(Find(r, "energy_certificate", "all").status, CheckStatus::kSkipped);
  // alpha = 1 exactly (K, T, alpha form): R_c is infinite; reported, not thrown.
  const Controller inf = MakeLag(GainsFromShapeUnchecked({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.0, 1.01)}));
  const VerifyReport ri = Verify(p, inf, {V2(1.0, -1.0)}, Quick());
  EXPECT_EQ(Find(ri, "lag", "motor1").status, CheckStatus::kFail);
  EXPECT_EQ(Find(ri, "C1", "all").status, CheckStatus::kFail);
}

TEST(Verify, C2AtItsBoundary) {
  // H_d's Hessian at xi* loses definiteness when K_P crosses 0 (direction q_u = q_a = x_c).
  const Plant p = Rig();
  LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  g.K_P[0] = 1e-3;
  EXPECT_EQ(StatusOf(p, MakeLag(g), "C2", "all"), CheckStatus::kPass);
  g.K_P[0] = -1e-3;
  EXPECT_EQ(StatusOf(p, MakeLag(g), "C2", "all"), CheckStatus::kFail);
  // Every q_a* is an assignable equilibrium of both families (q_u* = q_a*): the residual is 0.
  const VerifyReport report = Verify(p, MakeLag(g), {V2(0.3, 2.0)}, Quick());  // outlives `a`
  const Check& a = Find(report, "assignable", "all");
  EXPECT_EQ(a.status, CheckStatus::kPass);
  EXPECT_EQ(a.value, 0.0);
}

TEST(Verify, SaturatedLawBoundsAtTheirBoundary) {
  Plant p = Rig();
  const Controller c = SatLag();
  const Vec bound = c.SaturationBound();
  p.actuator.limit = bound * (1 + kEps);
  EXPECT_EQ(StatusOf(p, c, "input_bound", "motor2"), CheckStatus::kPass);
  p.actuator.limit = bound * (1 - kEps);
  EXPECT_EQ(StatusOf(p, c, "input_bound", "motor2"), CheckStatus::kFail);
  p.actuator.limit.setConstant(std::numeric_limits<double>::infinity());
  EXPECT_EQ(StatusOf(p, c, "input_bound", "motor2"), CheckStatus::kSkipped);
  // K_P a1 b1 = K_I a2 b2 at beta_2 = K_P a1 b1 / (K_I a2): move just below / above.
  Controller s = SatLag();
  const double edge = s.lag.K_P[0] * s.alpha_1[0] * s.beta_1[0] / (s.lag.K_I[0] * s.alpha_2[0]);
  s.beta_2[0] = edge * (1 - kEps);
  EXPECT_EQ(StatusOf(Rig(), s, "linearised_lag", "motor1"), CheckStatus::kPass);
  s.beta_2[0] = edge * (1 + kEps);
  EXPECT_EQ(StatusOf(Rig(), s, "linearised_lag", "motor1"), CheckStatus::kFail);
}

TEST(Verify, EnergyCertificateExposesABrokenC1) {
  const Plant p = Rig();
  EXPECT_EQ(StatusOf(p, LagWithRc2(2.0 / 0.14), "energy_certificate", "all"), CheckStatus::kPass);
  // Far outside Corollary 1 on both joints: H_d rises along the runs.
  LagGains g = GainsFromShape({V2(0.4, 0.6), V2(2.0, 1.0), V2(2.0, 2.0)});
  const VerifyReport r = Verify(p, MakeLag(g), {V2(1.0, -1.0)}, VerifyOptions{});
  const Check& cert = Find(r, "energy_certificate", "all");
  EXPECT_EQ(cert.status, CheckStatus::kFail);
  EXPECT_GT(cert.value, 1e-6);
}

TEST(Verify, PidHasNoCertificateButItsFilterIsChecked) {
  const Plant p = Rig();
  Controller pid = MakePid(V2(1.5, 4), V2(1, 0), V2(0.4, 1), V2(100, M_PI * 1000 * (1 - kEps)),
                           p.actuator.limit);
  VerifyReport r = Verify(p, pid, {V2(1.0, -1.0)}, Quick());
  EXPECT_TRUE(r.passed()) << VerifyTable(r, {});
  EXPECT_EQ(Find(r, "energy_certificate", "all").status, CheckStatus::kSkipped);
  EXPECT_NE(Find(r, "energy_certificate", "all").note.find("no passivity certificate"), std::string::npos);
  EXPECT_EQ(Find(r, "positive", "motor2", "G_D").status, CheckStatus::kPass);  // 0 is allowed
  pid.derivative_cutoff[1] = M_PI * 1000 * (1 + kEps);
  pid.G_D[1] = -kEps;
  r = Verify(p, pid, {V2(1.0, -1.0)}, Quick());
  EXPECT_EQ(Find(r, "derivative_filter", "motor2").status, CheckStatus::kFail);
  EXPECT_EQ(Find(r, "positive", "motor2", "G_D").status, CheckStatus::kFail);
}

TEST(Verify, JunitParsesBackWithOneTestcasePerCheck) {
  const VerifyReport r = Verify(Rig(), SatLag(), {V2(1.0, -1.0)}, Quick());
  const std::string xml = VerifyJunit(r, "gains.yaml");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS) << xml;
  const tinyxml2::XMLElement* suite = doc.FirstChildElement("testsuites")->FirstChildElement("testsuite");
  ASSERT_NE(suite, nullptr);
  EXPECT_EQ(suite->IntAttribute("tests"), static_cast<int>(r.checks.size()));
  EXPECT_EQ(suite->IntAttribute("failures"), r.failures());
  int cases = 0, failures = 0;
  std::set<std::string> failed;
  for (const tinyxml2::XMLElement* tc = suite->FirstChildElement("testcase"); tc;
       tc = tc->NextSiblingElement("testcase")) {
    ++cases;
    if (const tinyxml2::XMLElement* f = tc->FirstChildElement("failure")) {
      ++failures;
      failed.insert(tc->Attribute("name"));
      EXPECT_NE(std::string(f->Attribute("message")).find("K_P alpha_1 + K_I alpha_2"), std::string::npos);
    }
  }
  EXPECT_EQ(cases, static_cast<int>(r.checks.size()));
  EXPECT_EQ(failures, 1);  // alpha_1 = 0.28: joint 2's bound 0.344 N m holds; joint 1's 0.502 does not
  EXPECT_EQ(failed.count("input_bound motor1: K_P alpha_1 + K_I alpha_2"), 1u);
}

// CI's use: every shipped gain file and config is verified; a file that is meant to fail says
// which checks in `expected_failures`, and exactly those must fail.
TEST(ShippedFiles, VerifyOutcomeMatchesWhatEachFileStates) {
  namespace fs = std::filesystem;
  const fs::path out = fs::path(::testing::TempDir()) / "pbtune_verify_shipped.json";
  int files = 0;
  for (const char* folder : {"configs/paper", "configs/gains", "configs/identify"}) {
    for (const auto& entry : fs::directory_iterator(test::SourcePath(folder))) {
      // configs/identify holds simulate configs (excitation runs) and identify configs.
      if (std::string(folder) == "configs/identify" && !IsSimulateConfig(entry.path().string())) continue;
      SCOPED_TRACE(entry.path().string());
      ++files;
      const std::string cmd = std::string(PBTUNE_CLI) + " verify " + entry.path().string() +
                              " --json " + out.string() + " > /dev/null";
      const int raw = std::system(cmd.c_str());
      ASSERT_TRUE(WIFEXITED(raw));
      std::ifstream in(out);
      const nlohmann::json j = nlohmann::json::parse(in);
      std::set<std::string> failed, expected;
      for (const auto& c : j["checks"]) {
        if (c["status"] == "FAIL") failed.insert(c["id"].get<std::string>());
      }
      for (const auto& [id, reason] : j["expected_failures"].items()) expected.insert(id);
      EXPECT_EQ(failed, expected);
      EXPECT_EQ(WEXITSTATUS(raw), expected.empty() ? 0 : 1);
      fs::remove(out);
    }
  }
  EXPECT_EQ(files, 17);  // 8 paper configs, 7 gain files, 2 excitation runs
}

TEST(ShippedFiles, ASimulateConfigCanNameAGainFile) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/sim.yaml") << "plant: " << test::SourcePath("configs/plants/quanser_2dsfj.yaml")
                                   << "\ncontroller: " << test::SourcePath("configs/gains/paper_exp1_red.yaml")
                                   << "\nscenarios:\n  step: {type: step, target: [1.0, -1.0]}\n";
  const SimulateConfig cfg = LoadSimulateConfig(dir + "/sim.yaml");
  EXPECT_EQ(cfg.controller.type, ControllerType::kLag);
  EXPECT_DOUBLE_EQ(cfg.controller.lag.K_P[1], 0.6);
}

}  // namespace
}  // namespace pbtune
