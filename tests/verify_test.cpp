// pbtune verify: every check just inside (passes) and just outside (fails) its boundary, the
// messages, JUnit XML parsed back, and the shipped files' expected outcomes.
#include "pbtune/verify/verify.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <tinyxml2.h>
#include <Eigen/Eigenvalues>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "pbtune/io/config.hpp"
#include "pbtune/io/verify_output.hpp"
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

// The check `id` of `joint` (a coordinate, "all", a scenario, or "q_a*=..." for per-target
// checks: "*" matches any) whose quantity starts with `quantity`.
// A copy, not a reference: callers pass temporary reports.
Check Find(const VerifyReport& r, const std::string& id, const std::string& joint,
           const std::string& quantity = "") {
  for (const Check& c : r.checks) {
    if (c.id == id && (joint == "*" || c.joint == joint) && c.quantity.rfind(quantity, 0) == 0)
      return c;
  }
  ADD_FAILURE() << "no check " << id << " " << joint << " " << quantity;
  return Check{};
}

CheckStatus StatusOf(const Plant& p, const Controller& c, const std::string& id,
                     const std::string& joint, const std::string& quantity = "") {
  return Find(Verify(p, c, {V2(1.0, -1.0)}, Quick()), id, joint, quantity).status;
}

TEST(Verify, PaperExperimentOneRedPassesEverything) {
  Plant p = Rig();
  p.actuator.limit = V2(1.0, 1.0);  // Experiment 1's limits (configs/plants/quanser_2dsfj.yaml)
  const VerifyReport r = Verify(p, LagWithRc2(833.3333), {V2(1.0, -1.0)}, Quick());
  EXPECT_TRUE(r.passed()) << VerifyTable(r, {});
  EXPECT_EQ(Find(r, "energy_decrease", "all").status, CheckStatus::kPass);
  EXPECT_EQ(Find(r, "input_regime", "step to (1, -1)").status, CheckStatus::kPass);
}

TEST(Verify, Corollary1AndC1AtTheirBoundary) {
  const Plant p = Rig();
  const double one_over_da = 1.0 / 0.14;
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 + kEps)), "corollary1", "motor2"),
            CheckStatus::kPass);
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 - kEps)), "corollary1", "motor2"),
            CheckStatus::kFail);
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 + kEps)), "C1", "all"), CheckStatus::kPass);
  EXPECT_EQ(StatusOf(p, LagWithRc2(one_over_da * (1 - kEps)), "C1", "all"), CheckStatus::kFail);
  // The message names the check, the joint, the quantity, value and bound.
  const VerifyReport r = Verify(p, LagWithRc2(7.0), {V2(1.0, -1.0)}, Quick());
  const std::string table = VerifyTable(r, {{"corollary1", "on purpose"}});
  EXPECT_NE(table.find("FAIL  corollary1 "), std::string::npos) << table;
  EXPECT_NE(table.find(" motor2 "), std::string::npos) << table;
  EXPECT_NE(table.find("R_c = 7 rad/(N m s) is not > 1/D_a = 7.14286 rad/(N m s), "
                       "margin -0.142857 rad/(N m s)  (expected: on purpose)"),
            std::string::npos)
      << table;
  // A strict inequality stays strict at margin 0: R_c = 1/D_a exactly fails, and says so.
  Plant unit = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.5);
  const Controller at_edge = MakeLag({test::V1(2.0), test::V1(2.0 / 3.0), test::V1(2.0)});
  const Check& edge = Find(Verify(unit, at_edge, {test::V1(1.0)}, Quick()), "corollary1", "axis");
  EXPECT_EQ(edge.margin, 0.0);
  EXPECT_EQ(edge.status, CheckStatus::kFail);
  EXPECT_EQ(Find(Verify(unit, at_edge, {test::V1(1.0)}, Quick()), "C1", "all").status,
            CheckStatus::kFail);
}

TEST(Verify, C1ForANonDiagonalDamping) {
  // Coupled motor damping: Corollary 1 no longer applies, C1 itself decides. With
  // D_a = [[0.3, c], [c, 0.14]], R_c = diag(r, r): C1 holds iff R_c - D_a^{-1} > 0.
  Plant p = Rig();
  const double c = 0.1;
  p.params.damping(2, 3) = p.params.damping(3, 2) = c;
  Eigen::Matrix2d Da;
  Da << 0.3, c, c, 0.14;
  const double need =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(Da.inverse()).eigenvalues().maxCoeff();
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
  EXPECT_EQ(Find(r, "energy_decrease", "all").status, CheckStatus::kSkipped);
  // alpha = 1 exactly (K, T, alpha form): R_c is infinite; reported, not thrown.
  const Controller inf =
      MakeLag(GainsFromShapeUnchecked({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.0, 1.01)}));
  const VerifyReport ri = Verify(p, inf, {V2(1.0, -1.0)}, Quick());
  EXPECT_EQ(Find(ri, "lag", "motor1").status, CheckStatus::kFail);
  EXPECT_EQ(Find(ri, "C1", "all").status, CheckStatus::kFail);
}

TEST(Verify, C2AtItsBoundary) {
  // H_d's Hessian at xi* loses definiteness when K_P crosses 0 (direction q_u = q_a = x_c).
  const Plant p = Rig();
  LagGains g = GainsFromShape({V2(0.4, 0.6), V2(0.4, 0.2), V2(1.7, 1.01)});
  g.K_P[0] = 1e-3;
  EXPECT_EQ(StatusOf(p, MakeLag(g), "C2", "*", "lambda_min"), CheckStatus::kPass);
  EXPECT_EQ(StatusOf(p, MakeLag(g), "C3", "*"), CheckStatus::kPass);
  g.K_P[0] = -1e-3;
  EXPECT_EQ(StatusOf(p, MakeLag(g), "C2", "*", "lambda_min"), CheckStatus::kFail);
  // phi_1 is no longer strictly convex: C3's argument does not hold, and the line says why.
  const VerifyReport r = Verify(p, MakeLag(g), {V2(1.0, -1.0)}, Quick());
  const Check& c3 = Find(r, "C3", "*");
  EXPECT_EQ(c3.status, CheckStatus::kFail);
  EXPECT_EQ(c3.quantity, "least curvature of phi_1 (motor1)");
  EXPECT_DOUBLE_EQ(c3.value, -1e-3);
  EXPECT_NE(c3.note.find("does not establish (16)"), std::string::npos);
  // K_P = 0 exactly: the Hessian's smallest eigenvalue is 0, which central differences give as a
  // few 1e-16; it must not pass as positive.
  g.K_P[0] = 0.0;
  const Check& zero =
      Find(Verify(p, MakeLag(g), {V2(1.0, -1.0)}, Quick()), "C2", "*", "lambda_min");
  EXPECT_LT(std::abs(zero.value), 1e-12);
  EXPECT_EQ(zero.status, CheckStatus::kFail);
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

TEST(Verify, EnergyDecreaseExposesABrokenC1) {
  const Plant p = Rig();
  EXPECT_EQ(StatusOf(p, LagWithRc2(2.0 / 0.14), "energy_decrease", "all"), CheckStatus::kPass);
  // Far outside Corollary 1 on both joints: H_d rises along the runs.
  LagGains g = GainsFromShape({V2(0.4, 0.6), V2(2.0, 1.0), V2(2.0, 2.0)});
  const VerifyReport r = Verify(p, MakeLag(g), {V2(1.0, -1.0)}, VerifyOptions{});
  const Check& cert = Find(r, "energy_decrease", "all");
  EXPECT_EQ(cert.status, CheckStatus::kFail);
  EXPECT_GT(cert.value, 1e-6);
  EXPECT_NE(cert.note.find("falsification test, not a proof"), std::string::npos);
}

TEST(Verify, PidHasNoEnergyTestButItsFilterIsChecked) {
  Plant p = Rig();
  p.actuator.limit = V2(10.0, 10.0);  // the paper's PID stays inside these at a 1 rad step
  Controller pid = MakePid(V2(1.5, 4), V2(1, 0), V2(0.4, 1), V2(100, M_PI * 1000 * (1 - kEps)),
                           p.actuator.limit);
  VerifyReport r = Verify(p, pid, {V2(1.0, -1.0)}, Quick());
  EXPECT_TRUE(r.passed()) << VerifyTable(r, {});
  EXPECT_EQ(Find(r, "energy_decrease", "all").status, CheckStatus::kSkipped);
  EXPECT_NE(Find(r, "energy_decrease", "all").note.find("a PID has no H_d"), std::string::npos);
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
  const tinyxml2::XMLElement* suite =
      doc.FirstChildElement("testsuites")->FirstChildElement("testsuite");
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
      EXPECT_NE(std::string(f->Attribute("message")).find("K_P alpha_1 + K_I alpha_2"),
                std::string::npos);
    }
  }
  EXPECT_EQ(cases, static_cast<int>(r.checks.size()));
  EXPECT_EQ(failures,
            1);  // alpha_1 = 0.28: joint 2's bound 0.344 N m holds; joint 1's 0.502 does not
  EXPECT_EQ(failed.count("input_bound motor1: K_P alpha_1 + K_I alpha_2"), 1u);
}

// A single revolute axis with a constant load: V = -load q, so grad V(q*) = -load != 0.
Plant LoadedAxis(double load) {
  Plant p = MakeSingleAxis(JointKind::kRevolute, 0.02, 1.0);  // 1/D_a = 1 rad/(N m s)
  p.params.load_force = load;
  p.actuator.limit = test::V1(2.0);
  return p;
}

// K = 2 N m/rad, T = 0.5 s, alpha = 1.5: K_P = 2, K_I = 2/3, R_c = 2 > 1/D_a.
Controller AxisLag() {
  return MakeLag(GainsFromShape({test::V1(2.0), test::V1(0.5), test::V1(1.5)}));
}

TEST(Verify, C2AndC3FailOnALoadedAxisWithTheOffsetTheLagHolds) {
  const double load = 0.5;
  const VerifyReport r = Verify(LoadedAxis(load), AxisLag(), {test::V1(1.0)}, Quick());
  const Check& grad = Find(r, "C2", "*", "|grad");
  EXPECT_EQ(grad.status, CheckStatus::kFail);
  EXPECT_DOUBLE_EQ(grad.value, load);  // |grad V(q*)| = load
  // The loop settles where K_P e = load (x_c = e): the offset load / K.
  EXPECT_NE(grad.note.find("load_force 0.5 N m"), std::string::npos) << grad.note;
  EXPECT_NE(grad.note.find("settles at q - q* = (0.25) rad"), std::string::npos) << grad.note;
  const Check& c3 = Find(r, "C3", "*");
  EXPECT_EQ(c3.status, CheckStatus::kFail);
  EXPECT_NEAR(c3.value, load / 2.0, 1e-12);
  // The Hessian alone is positive definite: the old check passed this design. In (q, p, x_c) it
  // is [[K_P + K_I, 0, -K_I], [0, 1/J, 0], [-K_I, 0, K_I]], whatever the load.
  const Check& hess = Find(r, "C2", "*", "lambda_min");
  EXPECT_EQ(hess.status, CheckStatus::kPass);
  Eigen::Matrix3d H;
  const double kp = 2.0, ki = 2.0 / 3.0;
  H << kp + ki, 0, -ki, 0, 1 / 0.02, 0, -ki, 0, ki;
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(H).eigenvalues().minCoeff();
  EXPECT_NEAR(hess.margin, lmin, 1e-6 * lmin);
  // C1's margin is lambda_min([[d, 1], [1, R_c]]) = (d + R_c - sqrt((d - R_c)^2 + 4)) / 2.
  EXPECT_NEAR(Find(r, "C1", "all").margin, (1.0 + 2.0 - std::sqrt(1.0 + 4.0)) / 2, 1e-12);
  // The simulated loop agrees: it settles at e = load / K.
  Scenario s;
  s.target = test::V1(1.0);
  s.duration = 30.0;
  SimOptions o;
  o.mode = SimMode::kContinuous;
  const SimResult sim = Simulate(LoadedAxis(load), AxisLag(), s, o);
  EXPECT_NEAR(sim.trajectory.q.back() - 1.0, load / 2.0, 1e-6);
  // Without the load every target check holds, with margins of exactly the tolerance.
  const VerifyReport ok = Verify(LoadedAxis(0.0), AxisLag(), {test::V1(0.5)}, Quick());
  EXPECT_EQ(Find(ok, "C2", "*", "|grad").value, 0.0);
  EXPECT_EQ(Find(ok, "C3", "*").value, 0.0);
  EXPECT_TRUE(ok.passed()) << VerifyTable(ok, {});
}

TEST(Verify, ASaturatedLawThatCannotHoldTheLoadHasNoEquilibrium) {
  // K_P alpha_1 = 2 * 0.2 = 0.4 N m < load 0.5 N m: no state where the loop can rest.
  const LagGains g = GainsFromShape({test::V1(2.0), test::V1(0.5), test::V1(1.5)});
  const Controller sat =
      MakeSaturatedLag(g, test::V1(0.2), test::V1(0.2), test::V1(1.0), test::V1(1.0));
  const VerifyReport r = Verify(LoadedAxis(0.5), sat, {test::V1(1.0)}, Quick());
  EXPECT_NE(Find(r, "C2", "*", "|grad").note.find("may not be able to hold the constant force"),
            std::string::npos);
  EXPECT_EQ(Find(r, "C3", "*").status, CheckStatus::kFail);
  EXPECT_FALSE(std::isfinite(Find(r, "C3", "*").value));
  // With alpha_1 = 0.3 (0.6 N m > 0.5) it rests at tanh(b1 e) = load / (K_P a1): e = atanh(5/6).
  const Controller hold =
      MakeSaturatedLag(g, test::V1(0.3), test::V1(0.2), test::V1(1.0), test::V1(1.0));
  const Check& c3 = Find(Verify(LoadedAxis(0.5), hold, {test::V1(1.0)}, Quick()), "C3", "*");
  EXPECT_NEAR(c3.value, std::atanh(0.5 / 0.6), 1e-9);
}

TEST(Verify, AFrictionOffsetIsAConstantForceThatC2Names) {
  Plant p = LoadedAxis(0.0);
  p.params.friction[0] = {0.03, 0.04, 0.1, 0.005};
  const Check& grad = Find(Verify(p, AxisLag(), {test::V1(1.0)}, Quick()), "C2", "*", "|grad");
  EXPECT_EQ(grad.status, CheckStatus::kFail);
  EXPECT_DOUBLE_EQ(grad.value, 0.005);
  EXPECT_NE(grad.note.find("friction offset 0.005 N m"), std::string::npos) << grad.note;
}

TEST(Verify, AssignableChecksTheTargetAsGiven) {
  const Plant p = Rig();
  const Controller c = LagWithRc2(833.3333);
  // q* = (links, motors) with link 1 half a radian off its motor: the spring pulls it,
  // grad_{q_u1} V = K_s1 (q_u1 - q_a1) = 9.4 * 0.5 N m.
  Vec q(4);
  q << 0.5, -1.0, 1.0, -1.0;
  const VerifyReport r = Verify(p, c, {{V2(1.0, -1.0), q}}, {}, Quick());
  const Check& a = Find(r, "assignable", "*");
  EXPECT_EQ(a.status, CheckStatus::kFail);
  EXPECT_DOUBLE_EQ(a.value, 9.4 * 0.5);
  EXPECT_NE(a.note.find("not at rest there: link1: spring force 4.7 N m at q*"), std::string::npos)
      << a.note;
  EXPECT_EQ(a.note.find("link2:"), std::string::npos) << a.note;
  // The same q* with the link at its motor is on the set (5).
  q[0] = 1.0;
  EXPECT_EQ(Find(Verify(p, c, {{V2(1.0, -1.0), q}}, {}, Quick()), "assignable", "*").status,
            CheckStatus::kPass);
  // A target given as q_a* gets q_u* from (5), which a link's constant force moves off the set.
  Plant off = p;
  off.params.friction[0].offset = 0.01;
  const Check& b = Find(Verify(off, c, {V2(1.0, -1.0)}, Quick()), "assignable", "*");
  EXPECT_EQ(b.status, CheckStatus::kFail);
  EXPECT_NE(b.note.find("friction offset 0.01 N m"), std::string::npos) << b.note;
}

TEST(Verify, EnergyDecreaseToleranceScalesWithTheSizeOfHdNotItsSign) {
  // With a load, V = -load q is negative at the target 1 rad: H_d(0) < 0. The old tolerance
  // (relative to the signed H_d(0)) was negative there and failed a run that never rises.
  Scenario s;
  s.target = test::V1(1.0);
  s.initial_q = test::V1(0.9);
  s.duration = 5.0;
  SimOptions o;
  o.mode = SimMode::kContinuous;
  const SimResult sim = Simulate(LoadedAxis(2.0).Ideal(), AxisLag(), s, o);
  ASSERT_LT(sim.trajectory.Hd.front(), 0.0);
  const Check& e =
      Find(Verify(LoadedAxis(2.0), AxisLag(), {test::V1(1.0)}, Quick()), "energy_decrease", "all");
  EXPECT_EQ(e.status, CheckStatus::kPass) << e.note;
  EXPECT_GT(e.bound, 1e-12);
}

TEST(Verify, LagInputRegimeIsTheSublevelSetOfHdWhereUStaysInsideTheLimits) {
  const Plant p = Rig();  // limits (0.5, 0.35) N m
  const Controller c = LagWithRc2(833.3333);
  const Vec kpi = c.lag.K_P + c.lag.K_I;
  const double c_max = std::min(0.25 / (2 * kpi[0]), 0.35 * 0.35 / (2 * kpi[1]));
  // A step from rest along (1, -1) has H_d(0) = 1/2 sum (K_P + K_I) s^2: at the boundary
  // s = sqrt(2 c_max / sum(K_P + K_I)).
  const double edge = std::sqrt(2 * c_max / kpi.sum());
  for (double f : {1 - kEps, 1 + kEps}) {
    const Check& r = Find(Verify(p, c, {V2(edge * f, -edge * f)}, Quick()), "input_regime", "*");
    EXPECT_NEAR(r.bound, c_max, 1e-15);
    EXPECT_NEAR(r.value, 0.5 * kpi.sum() * edge * edge * f * f, 1e-15);
    EXPECT_EQ(r.status, f < 1 ? CheckStatus::kPass : CheckStatus::kFail);
  }
  // The bound is sound: on the ideal loop at the boundary step the input never leaves the limits.
  Scenario s;
  s.target = V2(edge, -edge);
  SimOptions o;
  o.mode = SimMode::kContinuous;
  const SimResult sim = Simulate(p.Ideal(), c, s, o);
  for (std::size_t k = 0; k < sim.trajectory.size(); ++k) {
    EXPECT_LE(std::abs(sim.trajectory.U(k, 0)), 0.5);
    EXPECT_LE(std::abs(sim.trajectory.U(k, 1)), 0.35);
  }
  // Set points: at each change by delta the bound grows to (sqrt(c) + sqrt(1/2 sum (K_P+K_I)
  // delta^2))^2.
  Scenario sp;
  sp.name = "sp";
  sp.type = ScenarioType::kSetPoints;
  sp.set_points = {{0.0, V2(0.1, 0.0)}, {1.0, V2(0.1, 0.1)}};
  sp.target = V2(0.1, 0.1);
  const Check& r = Find(Verify(p, c, {{V2(0.1, 0.1), Vec()}}, {sp}, Quick()), "input_regime", "sp");
  const double c0 = 0.5 * kpi[0] * 0.01, jump = 0.5 * kpi[1] * 0.01;
  EXPECT_NEAR(r.value, std::pow(std::sqrt(c0) + std::sqrt(jump), 2), 1e-15);
  // Unlimited actuators: nothing to check.
  Plant free = p;
  free.actuator.limit.setConstant(std::numeric_limits<double>::infinity());
  EXPECT_EQ(Find(Verify(free, c, {V2(1.0, -1.0)}, Quick()), "input_regime", "*").status,
            CheckStatus::kSkipped);
}

TEST(Verify, PidInputRegimeIsThePeakCommandedInput) {
  const Plant p = Rig();
  // No derivative kick (the filter starts at e0), no integral yet: u(0) = G_P |e0|; the paper's
  // PID commands 1.5 and 4 N m at a 1 rad step, 3x and 11.4x the limits.
  const Controller pid = MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), p.actuator.limit);
  const Check& r = Find(Verify(p, pid, {V2(1.0, -1.0)}, Quick()), "input_regime", "*");
  EXPECT_EQ(r.status, CheckStatus::kFail);
  EXPECT_GE(r.value, 4.0 / 0.35);
  // A step small enough for the limits passes.
  const Check& small = Find(Verify(p, pid, {V2(0.01, -0.01)}, Quick()), "input_regime", "*");
  EXPECT_EQ(small.status, CheckStatus::kPass);
  EXPECT_GE(small.value, 4.0 * 0.01 / 0.35);  // at least u(0) = G_P |e0| on motor 2
  EXPECT_LE(small.value, 1.0);
  // A derivative kick at a set-point change that falls between two recorded milliseconds is
  // still seen: at 4 kHz every sample is recorded. u jumps by G_D w_c delta = 0.08 * 3000 * 0.01.
  Plant axis = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.05);
  axis.actuator.limit = test::V1(2.0);
  const Controller pd =
      MakePid(test::V1(2.0), test::V1(0.08), test::V1(0.0), test::V1(3000.0), axis.actuator.limit);
  VerifyOptions fast = Quick();
  fast.sample_rate = 4000.0;
  Scenario kick;
  kick.name = "kick";
  kick.type = ScenarioType::kSetPoints;
  kick.duration = 1.0;
  kick.set_points = {{0.0, test::V1(0.0)}, {0.50025, test::V1(0.01)}};
  kick.target = test::V1(0.01);
  const Check& k =
      Find(Verify(axis, pd, {{test::V1(0.01), Vec()}}, {kick}, fast), "input_regime", "kick");
  EXPECT_GT(k.value, 0.08 * 3000 * 0.01 / 2.0 * 0.9);
  EXPECT_EQ(k.status, CheckStatus::kFail);
}

TEST(Verify, PidEquilibriumGivesTheOffsetAPdHoldsAgainstALoad) {
  Plant axis = LoadedAxis(0.5);
  const Controller pd =
      MakePid(test::V1(2.0), test::V1(0.1), test::V1(0.0), test::V1(300.0), axis.actuator.limit);
  const Check& e = Find(Verify(axis, pd, {test::V1(0.1)}, Quick()), "equilibrium", "*");
  EXPECT_EQ(e.status, CheckStatus::kFail);
  EXPECT_NEAR(e.value, 0.5 / 2.0, 1e-12);  // load / G_P
  // With integral action the offset is gone.
  const Controller pid =
      MakePid(test::V1(2.0), test::V1(0.1), test::V1(0.5), test::V1(300.0), axis.actuator.limit);
  const Check& i = Find(Verify(axis, pid, {test::V1(0.1)}, Quick()), "equilibrium", "*");
  EXPECT_EQ(i.status, CheckStatus::kPass);
  EXPECT_EQ(i.value, 0.0);
}

TEST(Verify, LagInputRegimeSkipsWhatItsArgumentDoesNotCover) {
  // A clamp scenario keeps H_d(0): the clamp only lowers Hbar while the plant is held.
  const Plant p = Rig();
  const Controller c = LagWithRc2(833.3333);
  Scenario clamp;
  clamp.name = "clamp";
  clamp.type = ScenarioType::kClamp;
  clamp.release_time = 2.0;
  clamp.target = V2(0.1, -0.1);
  Scenario step = clamp;
  step.name = "step";
  step.type = ScenarioType::kStep;
  step.release_time = 0.0;
  const VerifyReport r = Verify(p, c, {{V2(0.1, -0.1), Vec()}}, {clamp, step}, Quick());
  EXPECT_EQ(Find(r, "input_regime", "clamp").value, Find(r, "input_regime", "step").value);
  EXPECT_EQ(Find(r, "input_regime", "clamp").status, CheckStatus::kPass);
  // An external force step is outside the model.
  Scenario force = step;
  force.name = "push";
  force.type = ScenarioType::kForceStep;
  force.force_coordinate = 0;
  force.force = 0.1;
  force.force_time = 1.0;
  EXPECT_EQ(
      Find(Verify(p, c, {{V2(0.1, -0.1), Vec()}}, {force}, Quick()), "input_regime", "push").status,
      CheckStatus::kSkipped);
  // Constant forces break V(q) >= V(q*), on which the bound rests.
  const Check& loaded =
      Find(Verify(LoadedAxis(0.5), AxisLag(), {test::V1(0.1)}, Quick()), "input_regime", "*");
  EXPECT_EQ(loaded.status, CheckStatus::kSkipped);
  EXPECT_NE(loaded.note.find("constant forces"), std::string::npos);
}

TEST(Verify, GainChecksReportTheirMargins) {
  Plant p = Rig();
  const Controller s = SatLag();
  const VerifyReport r = Verify(p, s, {V2(1.0, -1.0)}, Quick());
  EXPECT_DOUBLE_EQ(Find(r, "positive", "motor1", "K_P").margin, 0.15);
  EXPECT_NEAR(Find(r, "lag", "motor1").margin, 0.7, 1e-12);
  const Vec bound = s.SaturationBound();
  EXPECT_NEAR(Find(r, "input_bound", "motor2").margin, 0.35 - bound[1], 1e-15);
  const LagGains lin = s.Linearised();
  EXPECT_NEAR(Find(r, "linearised_lag", "motor1").margin, lin.K_P[0] - lin.K_I[0], 1e-15);
  const Controller pid = MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 200), p.actuator.limit);
  EXPECT_NEAR(Find(Verify(p, pid, {V2(1.0, -1.0)}, Quick()), "derivative_filter", "motor2").margin,
              M_PI * 1000 - 200, 1e-9);
}

TEST(Verify, LoopStabilityAgreesWithTheClosedFormOfALagOnAnAxis) {
  // J s^2 + d s + K (T s + 1)/(alpha T s + 1) = 0, i.e. the cubic
  // alpha T J s^3 + (J + alpha T d) s^2 + (d + K T) s + K = 0.
  const double J = 0.02, d = 1.0, K = 2.0, T = 0.5, alpha = 1.5;
  Plant p = LoadedAxis(0.0);
  p.actuator.limit.setConstant(std::numeric_limits<double>::infinity());
  Eigen::Matrix3d companion = Eigen::Matrix3d::Zero();
  const double a3 = alpha * T * J;
  companion.row(0) << -(J + alpha * T * d) / a3, -(d + K * T) / a3, -K / a3;
  companion(1, 0) = companion(2, 1) = 1.0;
  const double expected =
      Eigen::EigenSolver<Eigen::Matrix3d>(companion).eigenvalues().real().maxCoeff();
  VerifyOptions cont = Quick();
  cont.mode = SimMode::kContinuous;
  const Check& c = Find(Verify(p, AxisLag(), {test::V1(1.0)}, cont), "loop_stability", "*");
  EXPECT_NEAR(c.value, -expected, 1e-6 * std::abs(expected));  // value -max Re(lambda)
  EXPECT_NEAR(c.margin, -expected - 1e-10, 1e-6 * std::abs(expected));
  // Sampled at 1 kHz the slowest mode is the same to first order in the period: rho ~ exp(lambda
  // T).
  const Check& s = Find(Verify(p, AxisLag(), {test::V1(1.0)}, Quick()), "loop_stability", "*");
  EXPECT_NEAR(std::log(1.0 - s.value) * 1000.0, expected, 1e-2 * std::abs(expected));
}

// Proportional control of J s^2 + d s sampled with the zero-order hold: the closed form of the
// critical gain (Jury's test on the discrete characteristic polynomial), passed just below and
// failed just above. A one-sample timing slip or a wrong hold would move it.
TEST(Verify, LoopStabilityMeetsTheCriticalGainOfASampledProportionalLoop) {
  const double J = 0.02, d = 0.05, T = 1e-3, a = d / J, beta = std::exp(-a * T);
  // G(z) = (b1 z + b0) / (d (z - 1)(z - beta)), b1 = T - (1 - beta)/a, b0 = (1 - beta)/a - T beta.
  const double b1 = T - (1 - beta) / a, b0 = (1 - beta) / a - T * beta;
  // Boundaries: a root at z = -1, K = 2 d (1 + beta)/(b1 - b0); complex roots on |z| = 1,
  // K = d (1 - beta)/b0.
  const double k_crit = std::min(2 * d * (1 + beta) / (b1 - b0), d * (1 - beta) / b0);
  Plant p = MakeSingleAxis(JointKind::kRevolute, J, d);
  for (double f : {0.999, 1.001}) {
    const Controller pid =
        MakePid(test::V1(f * k_crit), test::V1(0.0), test::V1(0.0), test::V1(100.0),
                test::V1(std::numeric_limits<double>::infinity()));
    const Check& s = Find(Verify(p, pid, {test::V1(1.0)}, Quick()), "loop_stability", "*");
    EXPECT_EQ(s.status, f < 1 ? CheckStatus::kPass : CheckStatus::kFail) << s.note;
    EXPECT_LT(std::abs(s.value), 1e-3);  // near the boundary either way
  }
}

TEST(Verify, LoopStabilityCallsAMarginalLoopMarginal) {
  // A PD without position gain leaves the position mode at exactly |z| = 1.
  Plant p = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.05);
  const Controller pd0 = MakePid(test::V1(0.0), test::V1(0.5), test::V1(0.0), test::V1(300.0),
                                 test::V1(std::numeric_limits<double>::infinity()));
  const Check& s = Find(Verify(p, pd0, {test::V1(1.0)}, Quick()), "loop_stability", "*");
  EXPECT_EQ(s.status, CheckStatus::kFail);
  EXPECT_LT(std::abs(s.value), 1e-10);
}

TEST(Verify, LoopStabilityFailsASampledPidThatDiverges) {
  // A derivative gain that the continuous loop tolerates but 1 kHz sampling does not: motor 2's
  // inertia is 0.007 kg m^2, and G_D w_c T / I_2 >> 2.
  const Plant p = Rig();
  const Controller pid = MakePid(V2(1.5, 4), V2(1, 20), V2(0.4, 1), V2(100, 1000), V2(1e3, 1e3));
  const Check& s = Find(Verify(p, pid, {V2(1.0, -1.0)}, Quick()), "loop_stability", "*");
  EXPECT_EQ(s.status, CheckStatus::kFail);
  EXPECT_LT(s.value, -0.1);  // 1 - spectral radius: |z| > 1.1, growth in a few samples
  EXPECT_NE(s.note.find("grows at"), std::string::npos) << s.note;
  VerifyOptions cont = Quick();
  cont.mode = SimMode::kContinuous;
  EXPECT_EQ(Find(Verify(p, pid, {V2(1.0, -1.0)}, cont), "loop_stability", "*").status,
            CheckStatus::kPass);
  // The simulator agrees: the sampled loop diverges.
  Scenario sc;
  sc.target = V2(1.0, -1.0);
  SimOptions o;
  Plant free = p.Ideal();
  const SimResult sim = Simulate(free, pid, sc, o);
  EXPECT_FALSE(sim.summary.usable());
  // The paper's PID at 1 kHz is stable.
  const Controller paper = MakePid(V2(1.5, 4), V2(1, 2), V2(0.4, 1), V2(100, 100), V2(1e3, 1e3));
  const Check& ok = Find(Verify(p, paper, {V2(1.0, -1.0)}, Quick()), "loop_stability", "*");
  EXPECT_EQ(ok.status, CheckStatus::kPass);
  EXPECT_GT(ok.value, 1e-4);
}

TEST(Verify, FailuresReadAsTrueStatements) {
  const VerifyReport r = Verify(Rig(), LagWithRc2(7.0), {V2(1.0, -1.0)}, Quick());
  const std::string table = VerifyTable(r, {});
  EXPECT_NE(
      table.find("R_c = 7 rad/(N m s) is not > 1/D_a = 7.14286 rad/(N m s), margin -0.142857"),
      std::string::npos)
      << table;
  EXPECT_NE(
      table.find("lambda_min([[D, G], [G^T, R_c]]) = -0.00280002 is not > 0, margin -0.00280002"),
      std::string::npos)
      << table;
  // A passing line states the relation plainly.
  EXPECT_NE(table.find("R_c = 8.92857 rad/(N m s) > 1/D_a = 3.33333 rad/(N m s), margin 5.59524"),
            std::string::npos)
      << table;
  // A value within 1e-8 of its bound is printed with the digits that tell them apart.
  const VerifyReport close =
      Verify(Rig(), LagWithRc2((1.0 / 0.14) * (1 + 1e-8)), {V2(1.0, -1.0)}, Quick());
  const std::string t2 = VerifyTable(close, {});
  EXPECT_NE(t2.find("R_c = 7.1428572 rad/(N m s) > 1/D_a = 7.1428571 rad/(N m s)"),
            std::string::npos)
      << t2;
}

TEST(Verify, UnknownExpectedFailureIsAnInputErrorNamingIt) {
  const test::TempFolder folder;
  const std::string dir = folder.path().string();
  std::ofstream(dir + "/bad_expect.yaml")
      << "plant: " << test::SourcePath("configs/plants/quanser_2dsfj.yaml")
      << "\nexpected_failures:\n  corolary1: typo\ncontroller: {type: lag, K: [0.4, 0.6], T: [0.4, "
         "0.2], "
         "alpha: [1.7, 1.01]}\n";
  const std::string msg =
      test::ErrorOf([&] { LoadGainFile(dir + "/bad_expect.yaml", Rig(), GainRules::kReport); });
  EXPECT_NE(msg.find("bad_expect.yaml:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected_failures.corolary1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'corolary1' is not a check of pbtune verify"), std::string::npos) << msg;
}

// CI's use: every shipped gain file and config is verified; a file that is meant to fail says
// which checks in `expected_failures`, and exactly those must fail.
TEST(ShippedFiles, VerifyOutcomeMatchesWhatEachFileStates) {
  namespace fs = std::filesystem;
  const test::TempFolder temp;
  const fs::path out = temp.path() / "verify.json";
  int files = 0;
  for (const char* folder :
       {"configs/paper", "configs/gains", "configs/identify", "configs/simulate"}) {
    for (const auto& entry : fs::directory_iterator(test::SourcePath(folder))) {
      // configs/identify holds simulate configs (excitation runs), identify configs and the
      // example friction map (a CSV).
      if (std::string(folder) == "configs/identify" &&
          (entry.path().extension() != ".yaml" || !IsSimulateConfig(entry.path().string())))
        continue;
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
  // 8 paper configs, 11 gain files, 4 excitation runs, 5 robot simulate configs
  EXPECT_EQ(files, 28);
}

TEST(ShippedFiles, ASimulateConfigCanNameAGainFile) {
  const test::TempFolder folder;
  const std::string dir = folder.path().string();
  std::ofstream(dir + "/sim.yaml")
      << "plant: " << test::SourcePath("configs/plants/quanser_2dsfj.yaml")
      << "\ncontroller: " << test::SourcePath("configs/gains/paper_exp1_red.yaml")
      << "\nscenarios:\n  step: {type: step, target: [1.0, -1.0]}\n";
  const SimulateConfig cfg = LoadSimulateConfig(dir + "/sim.yaml");
  EXPECT_EQ(cfg.controller.type, ControllerType::kLag);
  EXPECT_DOUBLE_EQ(cfg.controller.lag.K_P[1], 0.6);
}

TEST(EnumNames, CheckStatusesAreNamedOnce) {
  test::ExpectRoundTrip(
      kCheckStatusNames, static_cast<const char* (*)(CheckStatus)>(&ToString),
      +[](const std::string& name, CheckStatus& s) { return ValueIn(kCheckStatusNames, name, s); });
  EXPECT_EQ(std::size(kCheckStatusNames), 3u);
  EXPECT_STREQ(ToString(CheckStatus::kSkipped), "SKIP");
}

// random_states is bounded: each is a simulation (the CLI's --random-states checks with it).
TEST(VerifyOptions, RandomStatesAreBounded) {
  VerifyOptions o;
  o.random_states = 10000;
  EXPECT_NO_THROW(o.Validate());
  for (int bad : {-1, 10001}) {
    o.random_states = bad;
    EXPECT_EQ(test::KeyOf([&] { o.Validate(); }), "random_states[-1]");
    EXPECT_NE(test::ErrorOf([&] { o.Validate(); }).find("it must lie in [0, 10000]"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace pbtune
