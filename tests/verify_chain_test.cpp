// verify's input_regime for the lag (22) on a chain whose gravity has curvature (the Pelican,
// configs/robots/pelican_2dof.yaml, without friction and quantisation, with its limits 150 and
// 15 N m): the bound over the sublevel set of H_d with the fraction theta of K_P that keeps the
// shaped potential convex (src/verify/verify_regime.cpp, docs/verify.md). theta against its
// closed form from gravity_bound.hpp's B, the bound against a simulation of the closed loop, a
// failure with its margin, and the skips where the argument does not reach.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pbtune/control/compensation.hpp"
#include "pbtune/io/robot_plant.hpp"
#include "pbtune/model/gravity_bound.hpp"
#include "pbtune/sim/simulator.hpp"
#include "pbtune/verify/verify.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

using test::V2;

Plant Pelican() {
  Plant p = LoadRobotPlant(test::SourcePath("configs/robots/pelican_2dof.yaml"));
  const Vec limit = p.actuator.limit;  // (150, 15) N m
  p = p.Ideal();
  p.actuator.limit = limit;
  return p;
}

// K_P, K_I = K_P/2 (N m/rad), R_c = (2, 20) rad/(N m s) above 1/D_a = (0.51, 5.7): C1 holds.
Controller PelicanLag(const Vec& K_P) {
  Controller c = MakeLag({K_P, K_P / 2.0, V2(2.0, 20.0)});
  c.gravity_compensation = true;
  return c;
}

VerifyOptions Quick() {
  VerifyOptions o;
  o.random_states = 0;
  o.duration = 1.0;
  o.gravity_poses = 0;
  return o;
}

Scenario StepFrom(const Vec& q0, const Vec& target) {
  Scenario s;
  s.name = "step";
  s.target = target;
  s.initial_q = q0;
  s.initial_v = Vec::Zero(2);
  s.duration = 20.0;
  return s;
}

Check Regime(const Plant& p, const Controller& c, const Scenario& s) {
  const VerifyReport r = Verify(p, c, {{s.target, Vec()}}, {s}, Quick());
  for (const Check& k : r.checks) {
    if (k.id == "input_regime") return k;
  }
  ADD_FAILURE() << "no input_regime line";
  return Check();
}

// The least theta with lambda_min(theta diag(K_P) - B) >= 0 for a rigid 2-link chain: the larger
// root of det(theta K - B) = (theta K_1 - B_11)(theta K_2 - B_22) - B_12^2 = 0.
double ClosedFormTheta(const Eigen::MatrixXd& B, const Vec& K) {
  const double a = K[0] * K[1], b = -(K[0] * B(1, 1) + K[1] * B(0, 0));
  const double c = B(0, 0) * B(1, 1) - B(0, 1) * B(0, 1);
  return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

// The per-joint bounds "|u| <= ...: 12.3 N m at shoulder (U_max 150), 4.5 N m at elbow" of the
// note.
double NoteBound(const std::string& note, const std::string& joint) {
  const std::size_t at = note.find(" N m at " + joint + " (U_max");
  EXPECT_NE(at, std::string::npos) << note;
  if (at == std::string::npos) return 0.0;
  const std::size_t start = note.rfind(' ', at - 1) + 1;
  return std::atof(note.substr(start, at - start).c_str());
}

TEST(VerifyChainRegime, PassesWithTheClosedFormThetaAndTheLoopStaysInsideTheBound) {
  const Plant p = Pelican();
  const Vec K_P = V2(300.0, 40.0);
  const Controller c = PelicanLag(K_P);
  const Scenario s = StepFrom(V2(0.27, 0.37), V2(0.3, 0.4));
  const Check r = Regime(p, c, s);
  ASSERT_EQ(r.status, CheckStatus::kPass) << r.note;
  EXPECT_NE(r.note.find("u stays exactly (11)"), std::string::npos) << r.note;
  // theta and c_max in closed form from the proven B (model/gravity_bound.hpp).
  const GravityBound g = BoundGravityStiffness(p.params.chain.chain);
  const double theta = ClosedFormTheta(g.B, K_P);
  ASSERT_GT(theta, 0.0);
  ASSERT_LT(theta, 1.0);
  const std::size_t at = r.note.find("theta = ");
  ASSERT_NE(at, std::string::npos) << r.note;
  EXPECT_NEAR(std::atof(r.note.c_str() + at + 8), theta, 1e-5 * theta) << r.note;  // 6 digits
  const Vec u_star = CompensationAt(c, p, s.target);
  double c_max = INFINITY;
  for (int i = 0; i < 2; ++i) {
    const double room = p.actuator.limit[i] - std::abs(u_star[i]);
    c_max = std::min(c_max, room * room / (2 * (K_P[i] / (1 - theta) + c.lag.K_I[i])));
  }
  EXPECT_NEAR(r.bound, c_max, 1e-9 * c_max);
  EXPECT_GT(r.margin, 0.0);
  std::printf("theta %.6g, c %.6g J, c_max %.6g J\n", theta, r.value, r.bound);
  // The physical check: the closed loop without limits and friction from that state. c is H_d at
  // the start less V(q*), the H_d the loop comes to rest at; |u| never exceeds the stated bound
  // (nor U_max) at any RK4 step.
  SimOptions o;
  o.mode = SimMode::kContinuous;
  o.record_interval = o.Step();
  const SimResult run = Simulate(p.Ideal(), c, s, o);
  ASSERT_TRUE(run.summary.usable()) << run.summary.message;
  const std::vector<double>& Hd = run.trajectory.Hd;
  EXPECT_NEAR(r.value, Hd.front() - Hd.back(), 1e-6 * std::abs(r.value));
  for (int i = 0; i < 2; ++i) {
    const std::string joint = p.coordinates[i];
    const double bound = NoteBound(r.note, joint);
    double peak = 0.0;
    for (std::size_t k = 0; k < run.trajectory.size(); ++k)
      peak = std::max(peak, std::abs(run.trajectory.U(k, i)));
    EXPECT_LE(peak, bound) << joint;
    EXPECT_LT(bound, p.actuator.limit[i]) << joint;
    EXPECT_GT(peak, 0.2 * bound) << joint << ": the bound is not vacuous";
    std::printf("%s: peak |u| %.4g N m, bound %.4g N m, U_max %.4g N m\n", joint.c_str(), peak,
                bound, p.actuator.limit[i]);
  }
}

TEST(VerifyChainRegime, FailsWithItsMarginWhenTheStartLeavesTheCertifiedSet) {
  const Plant p = Pelican();
  const Controller c = PelicanLag(V2(300.0, 40.0));
  const Check r = Regime(p, c, StepFrom(V2(-0.6, -0.6), V2(0.3, 0.4)));
  ASSERT_EQ(r.status, CheckStatus::kFail) << r.note;
  EXPECT_LT(r.margin, 0.0);
  EXPECT_EQ(r.margin, r.bound - r.value);
  EXPECT_EQ(r.quantity, "bound on H_d along the run");
  EXPECT_EQ(r.unit, "J");
  EXPECT_NE(r.bound_name.find("K_P/(1 - theta)"), std::string::npos) << r.bound_name;
  EXPECT_NE(r.note.find("the clamp may act"), std::string::npos) << r.note;
  EXPECT_NE(r.note.find("theta = "), std::string::npos) << r.note;
}

TEST(VerifyChainRegime, StaysSkippedWhereTheShapedPotentialIsNotShownConvex) {
  const Plant p = Pelican();
  // K_P below gravity's stiffness at the shoulder: C3's lambda_min(diag(K_P) - B) <= 0.
  const GravityBound g = BoundGravityStiffness(p.params.chain.chain);
  const Controller soft = PelicanLag(V2(0.5 * g.B(0, 0), 40.0));
  const Check r = Regime(p, soft, StepFrom(V2(0.05, 0.1), V2(0.3, 0.4)));
  EXPECT_EQ(r.status, CheckStatus::kSkipped) << r.note;
  EXPECT_NE(r.note.find("lambda_min(diag(s) - B) = -"), std::string::npos) << r.note;
  EXPECT_NE(r.note.find("is not shown convex"), std::string::npos) << r.note;
  // A set-point change moves q* and with it the shaped potential: not covered.
  Scenario sp = StepFrom(V2(0.05, 0.1), V2(0.3, 0.4));
  sp.type = ScenarioType::kSetPoints;
  sp.set_points = {{0.0, V2(0.1, 0.1)}, {5.0, V2(0.3, 0.4)}};
  const Check changed = Regime(p, PelicanLag(V2(300.0, 40.0)), sp);
  EXPECT_EQ(changed.status, CheckStatus::kSkipped) << changed.note;
  EXPECT_NE(changed.note.find("set-point change"), std::string::npos) << changed.note;
}

TEST(VerifyChainRegime, OnThePumasFlexibleJointsThetaIsTheLeastConvexFractionAndTheBoundHolds) {
  // The PUMA 560 (joints 1-3 flexible: the springs K and theta K_P in series), without friction,
  // with its limits; the lag with the K~_P of configs/gains/puma560_satlag.yaml and its R_c (C1).
  Plant p = LoadRobotPlant(test::SourcePath("configs/robots/puma560.yaml"));
  const Vec limit = p.actuator.limit;
  p = p.Ideal();
  p.actuator.limit = limit;
  Vec K_P(6), R_c(6);
  K_P << 750.0, 1000.0, 500.0, 120.0, 120.0, 120.0;        // N m/rad
  R_c << 1 / 3.0, 0.2, 0.5, 1 / 0.12, 1 / 0.12, 1 / 0.12;  // rad/(N m s)
  Controller c = MakeLag({K_P, K_P / 11.0, R_c});
  c.gravity_compensation = true;
  Vec target(6), q0;
  target << 0.5, -0.5, 0.5, 0.5, 0.5, 0.5;  // rad, q_a*
  q0 = p.Equilibrium(target - Vec::Constant(6, 0.01));
  Scenario s = StepFrom(q0, target);
  s.initial_v = Vec::Zero(p.n());
  s.duration = 5.0;
  const Check r = Regime(p, c, s);
  ASSERT_EQ(r.status, CheckStatus::kPass) << r.note;
  const std::size_t at = r.note.find("theta = ");
  ASSERT_NE(at, std::string::npos) << r.note;
  const double theta = std::atof(r.note.c_str() + at + 8);
  // The least convex fraction, by gravity_bound.hpp's margin itself: positive at theta (to the
  // note's 6 digits), not positive 0.1 % below.
  const GravityBound g = BoundGravityStiffness(p.params.chain.chain);
  double least = 0.0;
  int joint = -1;
  EXPECT_GT(ConvexityMargin(p.params.chain, g, (theta * 1.00001) * K_P, least, joint), 0.0);
  EXPECT_LE(ConvexityMargin(p.params.chain, g, (theta * 0.999) * K_P, least, joint), 0.0);
  SimOptions o;
  o.mode = SimMode::kContinuous;
  o.record_interval = o.Step();
  const SimResult run = Simulate(p.Ideal(), c, s, o);
  ASSERT_TRUE(run.summary.usable()) << run.summary.message;
  for (int i = 0; i < 6; ++i) {
    const std::string joint_name = p.coordinates[p.l() + i];
    const double bound = NoteBound(r.note, joint_name);
    double peak = 0.0;
    for (std::size_t k = 0; k < run.trajectory.size(); ++k)
      peak = std::max(peak, std::abs(run.trajectory.U(k, i)));
    EXPECT_LE(peak, bound) << joint_name;
    EXPECT_LT(bound, p.actuator.limit[i]) << joint_name;
    std::printf("%s: peak |u| %.4g N m, bound %.4g N m, U_max %.4g N m\n", joint_name.c_str(), peak,
                bound, p.actuator.limit[i]);
  }
  std::printf("theta %.6g, c %.6g J, c_max %.6g J\n", theta, r.value, r.bound);
}

}  // namespace
}  // namespace pbtune
