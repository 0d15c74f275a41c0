// The static compensation u* (control/compensation.hpp): u* = grad_{q_a} V(q*), the lag laws'
// and the PID's u = u* + law, the extended H_d = H + Hbar - u*^T e along the ideal loop, and
// what verify says with and without it.
#include "pbtune/control/compensation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <string>

#include "pbtune/error.hpp"
#include "pbtune/io/config.hpp"
#include "pbtune/io/robot_plant.hpp"
#include "pbtune/model/equilibrium.hpp"
#include "pbtune/sim/linearise.hpp"
#include "pbtune/sim/simulator.hpp"
#include "pbtune/verify/verify.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

using test::V1;
using test::V2;

// A vertical revolute axis: V = -load q (load_force = -m g r under gravity), so u* = -load.
Plant VerticalAxis(double load) {
  Plant p = MakeSingleAxis(JointKind::kRevolute, 0.02, 1.0);  // 1/D_a = 1 rad/(N m s)
  p.params.load_force = load;
  p.actuator.limit = V1(2.0);
  return p;
}

// K_P = 2, K_I = 2/3 N m/rad, R_c = 2 rad/(N m s) > 1/D_a.
Controller AxisLag(bool compensated) {
  Controller c = MakeLag(GainsFromShape({V1(2.0), V1(0.5), V1(1.5)}));
  c.gravity_compensation = compensated;
  return c;
}

// K_P a1 = 1.2, K_I a2 = 0.4 N m: bound (32) 1.6 N m.
Controller AxisSatLag(bool compensated) {
  const LagGains g = GainsFromShape({V1(2.0), V1(0.5), V1(1.5)});
  Controller c = MakeSaturatedLag(g, V1(0.6), V1(0.6), V1(1.0), V1(1.0));
  c.gravity_compensation = compensated;
  return c;
}

VerifyOptions Quick() {
  VerifyOptions o;
  o.random_states = 2;
  o.duration = 3.0;
  return o;
}

Check Find(const VerifyReport& r, const std::string& id, const std::string& quantity = "") {
  for (const Check& c : r.checks) {
    if (c.id == id && c.quantity.rfind(quantity, 0) == 0) return c;
  }
  ADD_FAILURE() << "no check " << id << " " << quantity;
  return {};
}

double FinalError(const Plant& p, const Controller& c, SimMode mode, double target = 1.0) {
  Scenario s;
  s.target = V1(target);
  s.duration = 40.0;
  SimOptions o;
  o.mode = mode;
  o.quantise = false;
  const SimResult r = Simulate(p, c, s, o);
  EXPECT_TRUE(r.summary.usable()) << r.summary.message;
  return r.trajectory.q.back() - target;
}

TEST(StaticInput, IsTheActuatedGradientOfThePotential) {
  // Single axis: V = -load q, grad V = -load everywhere.
  EXPECT_EQ(StaticInput(VerticalAxis(0.5), V1(0.3))[0], -0.5);
  EXPECT_EQ(StaticInput(VerticalAxis(-1.25), V1(-2.0))[0], 1.25);
  // 2DSFJ: at q_u = q_a the springs hold nothing, u* = 0.
  const Plant rig = MakeQuanser2Dsfj();
  const Vec u = StaticInput(rig, rig.Equilibrium(V2(1.0, -1.0)));
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
  // The controller adds it only with gravity_compensation.
  EXPECT_EQ(CompensationAt(AxisLag(false), VerticalAxis(0.5), V1(1.0))[0], 0.0);
  EXPECT_EQ(CompensationAt(AxisLag(true), VerticalAxis(0.5), V1(1.0))[0], -0.5);
}

TEST(RequireAssignable, ATargetOffTheAssignableSetIsAnInputErrorNamingTheJoints) {
  const Plant rig = MakeQuanser2Dsfj();
  Vec q(4);
  q << 1.0, -0.5, 1.0, -1.0;  // link2 is 0.5 rad off its motor: its spring pulls it back
  const std::string what = test::ErrorOf<InvalidParameter>([&] { RequireAssignable(rig, q); });
  EXPECT_NE(what.find("not an assignable equilibrium (5)"), std::string::npos) << what;
  EXPECT_NE(what.find("link2 (dV/dq = 2.1 N m)"), std::string::npos) << what;
  EXPECT_EQ(what.find("link1"), std::string::npos) << what;
  EXPECT_EQ(test::KeyOf([&] { RequireAssignable(rig, q); }), "target[1]");
  q[0] = 0.0;  // link1 too
  const std::string both = test::ErrorOf<InvalidParameter>([&] { RequireAssignable(rig, q); });
  EXPECT_NE(both.find("link1 (dV/dq = -9.4 N m), link2"), std::string::npos) << both;
  EXPECT_EQ(test::KeyOf([&] { RequireAssignable(rig, Vec::Zero(2)); }), "target[-1]");
  RequireAssignable(rig, rig.Equilibrium(V2(1.0, -1.0)));  // on the set: no throw
}

TEST(Compensation, TheLagLoopRestsAtTheTargetExactlyAndWithoutItSagsByTheClosedForm) {
  // At rest x_c = e, so (25) is u = -K_P e and the axis balances u = grad V = -load: e = load /
  // K_P. With u* = -load added the balance is -K_P e = 0: e = 0.
  for (double load : {0.5, -0.8}) {
    for (SimMode mode : {SimMode::kContinuous, SimMode::kSampled}) {
      EXPECT_NEAR(FinalError(VerticalAxis(load), AxisLag(false), mode), load / 2.0, 1e-9);
      EXPECT_NEAR(FinalError(VerticalAxis(load), AxisLag(true), mode), 0.0, 1e-9);
    }
  }
}

TEST(Compensation, TheSaturatedLoopRestsAtTheTargetAndWithoutItAtTheTanhOffset) {
  // At rest: -K_P a1 tanh(b1 e) = -load, e = atanh(load / (K_P a1)) / b1 (K_P a1 = 1.2 N m).
  const double load = 0.5;
  for (SimMode mode : {SimMode::kContinuous, SimMode::kSampled}) {
    EXPECT_NEAR(FinalError(VerticalAxis(load), AxisSatLag(false), mode), std::atanh(load / 1.2),
                1e-8);
    EXPECT_NEAR(FinalError(VerticalAxis(load), AxisSatLag(true), mode), 0.0, 1e-9);
  }
}

TEST(Compensation, APdWithFeedforwardHoldsTheTargetThatItOtherwiseMissesByLoadOverGp) {
  // A PD (G_I = 0): at rest -G_P e + u* = -load; without u*: e = load / G_P.
  const double load = 0.5, gp = 4.0;
  Controller pd = MakePid(V1(gp), V1(0.5), V1(0.0), V1(200.0), V1(2.0));
  EXPECT_NEAR(FinalError(VerticalAxis(load), pd, SimMode::kContinuous), load / gp, 1e-9);
  pd.gravity_compensation = true;
  EXPECT_NEAR(FinalError(VerticalAxis(load), pd, SimMode::kContinuous), 0.0, 1e-9);
  const VerifyReport r = Verify(VerticalAxis(load), pd, {V1(1.0)}, Quick());
  EXPECT_EQ(Find(r, "equilibrium").status, CheckStatus::kPass);
  EXPECT_EQ(Find(r, "equilibrium").value, 0.0);
  pd.gravity_compensation = false;
  EXPECT_NEAR(Find(Verify(VerticalAxis(load), pd, {V1(1.0)}, Quick()), "equilibrium").value,
              load / gp, 1e-12);
  // Every anti-windup mode takes the feedforward.
  for (AntiWindup mode : {AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    Controller aw = MakePid(V1(gp), V1(0.5), V1(1.0), V1(200.0), V1(2.0), mode);
    aw.gravity_compensation = true;
    aw.Validate();
  }
}

TEST(Compensation, ThePidsAntiWindupActsOnTheSaturationOfUStarPlusItsOutput) {
  // G_P = 2, G_I = 1, no derivative action, limit 1 N m; at e = -0.3 rad with I = 0 the PID's
  // own output is v = 0.6 N m (inside the limit) but u* + v = 1.3 N m with u* = 0.7 (beyond it).
  const double e[1] = {-0.3}, u_star[1] = {0.7}, xc[2] = {0.0, -0.3};
  for (AntiWindup mode : {AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    Controller c = MakePid(V1(2.0), V1(0.0), V1(1.0), V1(100.0), V1(1.0), mode);
    c.gravity_compensation = true;
    double plain[2], with[2];
    c.Derivative(xc, e, plain);
    c.Derivative(xc, e, with, u_star);
    EXPECT_EQ(plain[0], -0.3);  // v alone is not saturated: the integral runs
    if (mode == AntiWindup::kClamping) {
      EXPECT_EQ(with[0], 0.0);  // u* + v beyond the limit and -G_I e > 0 pushes deeper: stop
    } else {
      // I' = e - (sat(u* + v) - (u* + v)) / (G_I T_t) = -0.3 + 0.3 / T_t.
      EXPECT_NEAR(with[0], -0.3 + 0.3 / c.tracking_time[0], 1e-15);
    }
    // The sampled law's update uses the u* it was given, bit for bit Controller::Advance's.
    SampledController s(c, 1e-3);
    s.SetCompensation(u_star);
    double a[2] = {xc[0], xc[1]}, b[2] = {xc[0], xc[1]}, n[2] = {xc[0], xc[1]};
    s.Advance(a, e);
    c.Advance(b, e, 1e-3, Controller::kAdvanceSubsteps, u_star);
    c.Advance(n, e, 1e-3);
    EXPECT_EQ(a[0], b[0]);
    EXPECT_EQ(a[1], b[1]);
    EXPECT_NE(a[0], n[0]);
    EXPECT_NEAR(a[0], xc[0] + 1e-3 * with[0], 1e-6);  // the slope over the period
  }
}

// The Pelican (configs/robots/pelican_2dof.yaml) without friction and quantisation, with its
// torque limits (150, 15) N m or without, and a PID: G_D G_P > M G_I on each joint (the
// third-order loop's Routh condition with the largest inertias).
Plant PelicanWithoutFriction(bool limits) {
  Plant p = LoadRobotPlant(test::SourcePath("configs/robots/pelican_2dof.yaml"));
  const Vec limit = p.actuator.limit;
  p = p.Ideal();
  if (limits) p.actuator.limit = limit;
  return p;
}

Controller PelicanPid(AntiWindup mode, bool compensated, const Vec& limit) {
  Controller c =
      MakePid(V2(200.0, 20.0), V2(12.0, 0.8), V2(1000.0, 100.0), V2(300.0, 300.0), limit, mode);
  c.gravity_compensation = compensated;
  return c;
}

TEST(Compensation, ACompensatedPidOnThePelicanRestsAtTheTargetWithAnEmptyIntegral) {
  // At rest e = 0 and u = u* - G_I I must equal g(q*) = u*: the integral holds nothing (I = 0)
  // when u* is exact; without u* it holds the whole gravity torque, I = -g(q*) / G_I.
  const Plant p = PelicanWithoutFriction(false);
  const Vec target = V2(0.8, 0.6);
  const Vec g = StaticInput(p, p.Equilibrium(target));
  ASSERT_GT(g.cwiseAbs().minCoeff(), 0.3);  // gravity acts on both joints there
  Scenario s;
  s.target = target;
  s.duration = 15.0;
  SimOptions o;
  o.quantise = false;
  for (SimMode mode : {SimMode::kSampled, SimMode::kContinuous}) {
    o.mode = mode;
    for (AntiWindup aw : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
      for (bool compensated : {true, false}) {
        const Controller c = PelicanPid(aw, compensated, p.actuator.limit);
        const SimResult r = Simulate(p, c, s, o);
        ASSERT_TRUE(r.summary.usable()) << r.summary.message;
        const Trajectory& tr = r.trajectory;
        const std::size_t k = tr.size() - 1;
        for (int i = 0; i < 2; ++i) {
          EXPECT_NEAR(tr.Q(k, i), target[i], 1e-7) << ToString(aw) << " joint " << i;
          const double integral = tr.xc[k * tr.nc + i];
          EXPECT_NEAR(integral, compensated ? 0.0 : -g[i] / c.G_I[i], 1e-7)
              << ToString(aw) << (compensated ? " compensated" : " plain") << " joint " << i;
        }
      }
    }
  }
  // verify's PID checks on the compensated design: the static balance is q* and the loop is stable.
  for (AntiWindup aw : {AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    const VerifyReport r = Verify(p, PelicanPid(aw, true, p.actuator.limit), {target}, Quick());
    EXPECT_EQ(Find(r, "equilibrium").status, CheckStatus::kPass) << Find(r, "equilibrium").note;
    EXPECT_EQ(Find(r, "equilibrium").value, 0.0);
    EXPECT_EQ(Find(r, "loop_stability").status, CheckStatus::kPass);
  }
}

TEST(Compensation, ACompensatedPidWithAntiWindupRecoversFromSaturation) {
  // From hanging at rest to (0.8, 0.6) rad, the first output (-G_P e) is 160 and 12 N m plus u*:
  // both joints saturate at (150, 15) N m. With anti-windup on u* + v the loop recovers and
  // rests at the target with an empty integral; its integral's excursion is smaller than the
  // plain integrator's.
  const Plant p = PelicanWithoutFriction(true);
  const Vec target = V2(0.8, 0.6);
  Scenario s;
  s.target = target;
  s.duration = 15.0;
  SimOptions o;
  o.quantise = false;
  double peak[3] = {};
  int index = 0;
  for (AntiWindup aw : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    const Controller c = PelicanPid(aw, true, p.actuator.limit);
    const SimResult r = Simulate(p, c, s, o);
    ASSERT_TRUE(r.summary.usable()) << r.summary.message;
    const Trajectory& tr = r.trajectory;
    long at_limit = 0;
    for (std::size_t k = 0; k < tr.size(); ++k) {
      for (int i = 0; i < 2; ++i) {
        at_limit += std::abs(tr.U(k, i)) >= p.actuator.limit[i];
        peak[index] = std::max(peak[index], std::abs(tr.xc[k * tr.nc + i]));
      }
    }
    EXPECT_GT(at_limit, 0) << ToString(aw);
    const std::size_t k = tr.size() - 1;
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(tr.Q(k, i), target[i], 1e-6) << ToString(aw) << " joint " << i;
      if (aw != AntiWindup::kNone) { EXPECT_NEAR(tr.xc[k * tr.nc + i], 0.0, 1e-6) << ToString(aw); }
    }
    ++index;
  }
  EXPECT_LT(peak[1], peak[0]);
  EXPECT_LT(peak[2], peak[0]);
}

TEST(Compensation, TheExtendedEnergyDecreasesAlongTheIdealLoopAndIsWhatTheSimulatorRecords) {
  // Theorem 1 with H_d = H + Hbar - u*^T e: the continuous ideal loop (no friction, no clamp)
  // dissipates it, from a step and from a moving start; it ends at H_d(xi*) = V(q*) = -load q*.
  const double load = 0.5, target = 1.0;
  Plant p = VerticalAxis(load);
  p.actuator.limit = V1(std::numeric_limits<double>::infinity());
  for (const Controller& c : {AxisLag(true), AxisSatLag(true)}) {
    for (double v0 : {0.0, 3.0}) {
      Scenario s;
      s.target = V1(target);
      s.initial_v = V1(v0);
      s.duration = 30.0;
      SimOptions o;
      o.mode = SimMode::kContinuous;
      const SimResult r = Simulate(p, c, s, o);
      ASSERT_TRUE(r.summary.usable());
      const Trajectory& tr = r.trajectory;
      double rise = 0.0, least = tr.Hd.front();
      for (double h : tr.Hd) rise = std::max(rise, h - least), least = std::min(least, h);
      EXPECT_LE(rise, 1e-9 * std::abs(tr.Hd.front()) + 1e-12);
      EXPECT_NEAR(tr.Hd.back(), -load * target, 1e-9);
      // The recorded value is 1/2 J v^2 - load q + Hbar(e, x_c) - u* e at a sample.
      const std::size_t k = tr.size() / 7;
      const double e = tr.Q(k, 0) - target, xc = tr.xc[k], u_star = -load;
      const double expected = 0.5 * 0.02 * tr.V(k, 0) * tr.V(k, 0) - load * tr.Q(k, 0) +
                              c.Storage(&xc, &e) - u_star * e;
      EXPECT_NEAR(tr.Hd[k], expected, 1e-12 * (1.0 + std::abs(expected)));
    }
  }
}

TEST(Compensation, ASetPointScheduleReachesEveryTarget) {
  Scenario s;
  s.type = ScenarioType::kSetPoints;
  s.set_points = {{0.0, V1(0.5)}, {20.0, V1(-1.0)}};
  s.target = V1(-1.0);
  s.duration = 40.0;
  SimOptions o;
  o.mode = SimMode::kContinuous;
  o.record_interval = 0.01;
  const SimResult r = Simulate(VerticalAxis(0.5), AxisLag(true), s, o);
  ASSERT_TRUE(r.summary.usable());
  const std::size_t before = static_cast<std::size_t>(19.99 / 0.01);
  EXPECT_NEAR(r.trajectory.Q(before, 0), 0.5, 1e-7);
  EXPECT_NEAR(r.trajectory.q.back(), -1.0, 1e-9);
}

TEST(VerifyWithCompensation, C2SaysWhichInputIsMissingAndPassesWithIt) {
  const double load = 0.5;
  const VerifyReport bare = Verify(VerticalAxis(load), AxisLag(false), {V1(1.0)}, Quick());
  const Check grad = Find(bare, "C2", "|grad");
  EXPECT_EQ(grad.status, CheckStatus::kFail);
  EXPECT_NE(grad.note.find("u* = -0.5 N m is needed at axis; the law supplies 0"),
            std::string::npos)
      << grad.note;
  const VerifyReport comp = Verify(VerticalAxis(load), AxisLag(true), {V1(0.5)}, Quick());
  const Check g = Find(comp, "C2", "|grad");
  EXPECT_EQ(g.status, CheckStatus::kPass);
  EXPECT_EQ(g.value, 0.0);  // -load + (-u*) = 0 exactly
  EXPECT_EQ(Find(comp, "C2", "lambda_min").status, CheckStatus::kPass);
  const Check c3 = Find(comp, "C3");
  EXPECT_EQ(c3.status, CheckStatus::kPass);
  EXPECT_EQ(c3.value, 0.0);
  EXPECT_NE(c3.note.find("u*^T e"), std::string::npos) << c3.note;
  // The lag's input_regime is no longer skipped: with u* it runs on (U_max - |u*|)^2.
  const Check regime = Find(comp, "input_regime");
  EXPECT_NE(regime.status, CheckStatus::kSkipped) << regime.note;
  EXPECT_DOUBLE_EQ(regime.bound, (2.0 - 0.5) * (2.0 - 0.5) / (2.0 * (2.0 + 2.0 / 3.0)));
  // The step from rest at 0 to 0.5 rad: H_d - H_d(xi*) = 1/2 (K_P + K_I) 0.5^2 (x_c = 0, e =
  // -0.5) + the load's and u*'s linear terms, which cancel; within the certified 0.5625 rad.
  EXPECT_NEAR(regime.value, 0.5 * (2.0 + 2.0 / 3.0) * 0.25, 1e-12);
  EXPECT_EQ(regime.status, CheckStatus::kPass);
  EXPECT_EQ(Find(comp, "energy_decrease").status, CheckStatus::kPass);
  for (const Check& k : comp.checks) {
    EXPECT_NE(k.status, CheckStatus::kFail) << k.id << " " << k.quantity << ": " << k.note;
  }
}

TEST(VerifyWithCompensation, TheInputBoundTakesTheRoomOfUStarAndNamesTheJoint) {
  // K_P a1 + K_I a2 = 1.6 N m <= 2 N m alone; with |u*| = 0.3 it is 1.9 (holds), with 0.5 it is
  // 2.1 (fails).
  const Check ok =
      Find(Verify(VerticalAxis(0.3), AxisSatLag(true), {V1(1.0)}, Quick()), "input_bound");
  EXPECT_EQ(ok.status, CheckStatus::kPass);
  EXPECT_NEAR(ok.value, 1.9, 1e-12);
  EXPECT_EQ(ok.quantity, "K_P alpha_1 + K_I alpha_2 + |u*|");
  const Check bad =
      Find(Verify(VerticalAxis(-0.5), AxisSatLag(true), {V1(1.0)}, Quick()), "input_bound");
  EXPECT_EQ(bad.status, CheckStatus::kFail);
  EXPECT_EQ(bad.joint, "axis");
  EXPECT_NEAR(bad.value, 2.1, 1e-12);
  EXPECT_NEAR(bad.margin, -0.1, 1e-12);
  EXPECT_NE(bad.note.find("|u*| = 0.5 N m"), std::string::npos) << bad.note;
  // Without compensation the bound is (32) alone.
  const Check plain =
      Find(Verify(VerticalAxis(-0.5), AxisSatLag(false), {V1(1.0)}, Quick()), "input_bound");
  EXPECT_NEAR(plain.value, 1.6, 1e-12);
  EXPECT_EQ(plain.quantity, "K_P alpha_1 + K_I alpha_2");
}

TEST(VerifyWithCompensation, TheLagRegimeFailsWhenUStarLeavesNoRoom) {
  // |u*| = 2.5 N m > U_max = 2 N m: the compensated law cannot even hold the target unclamped.
  const Check r =
      Find(Verify(VerticalAxis(2.5), AxisLag(true), {V1(1.0)}, Quick()), "input_regime");
  EXPECT_EQ(r.status, CheckStatus::kFail);
  EXPECT_NE(r.note.find("|u*| at axis reaches U_max"), std::string::npos) << r.note;
}

// A pendulum on the chain family: one rigid revolute joint about y, a point-like body of 1 kg
// at r = 0.5 m along x (rotational inertia 0.01 kg m^2), gravity -9.81 m/s^2 along z. Rotating
// (r, 0, 0) by q about y gives z = -r sin q, so V(q) = -m g r sin q, u*(q*) = V'(q*) =
// -m g r cos q*, and the gravity stiffness V''(q*) = m g r sin q* (negative above the horizontal).
constexpr double kMgr = 1.0 * 9.81 * 0.5;

Plant Pendulum() {
  Plant p;
  p.name = "pendulum";
  p.params.family = PlantFamily::kChain;
  ChainBody<double> body;
  body.joint = "joint1";
  body.axis = Eigen::Vector3d(0.0, 1.0, 0.0);
  body.mass = 1.0;
  body.com = Eigen::Vector3d(0.5, 0.0, 0.0);
  body.inertia = 0.01 * Eigen::Matrix3d::Identity();
  p.params.chain.chain.bodies = {body};
  p.params.chain.chain.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  p.params.chain.drives.assign(1, ChainJointDrive<double>{});
  p.params.damping = Mat::Constant(1, 1, 3.0);  // 1/D_a = 1/3 rad/(N m s)
  p.params.friction.assign(1, DryFriction<double>{});
  p.coordinates = {"joint1"};
  p.actuator.limit = V1(std::numeric_limits<double>::infinity());
  p.actuator.force_per_amp = V1(1.0);
  p.encoder.resolution = V1(0.0);
  return p;
}

// K_P = K, K_I = K/3, R_c = 1/((alpha - 1) T K) = 16/K rad/(N m s): above 1/D_a = 1/3 for K < 48.
Controller PendulumLag(double K, bool compensated) {
  Controller c = MakeLag(GainsFromShape({V1(K), V1(0.125), V1(1.5)}));
  c.gravity_compensation = compensated;
  return c;
}

TEST(Pendulum, UStarIsTheGravityTorqueAndTheCompensatedLoopRestsAtTheTarget) {
  const Plant p = Pendulum();
  for (double target : {0.0, -M_PI / 4, 1.0}) {
    EXPECT_NEAR(CompensationAt(PendulumLag(8.0, true), p, V1(target))[0], -kMgr * std::cos(target),
                1e-12);
    EXPECT_NEAR(FinalError(p, PendulumLag(8.0, true), SimMode::kContinuous, target), 0.0, 1e-9);
    EXPECT_NEAR(FinalError(p, PendulumLag(8.0, true), SimMode::kSampled, target), 0.0, 1e-9);
  }
  // Without u* it rests where -K_P e = V'(q* + e) = -m g r cos(q* + e) (x_c = e): at the horizontal
  // K_P e = m g r cos e, solved here by bisection on [0, m g r / K_P].
  double lo = 0.0, hi = kMgr / 8.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (8.0 * mid - kMgr * std::cos(mid) < 0.0 ? lo : hi) = mid;
  }
  EXPECT_NEAR(FinalError(p, PendulumLag(8.0, false), SimMode::kContinuous, 0.0), lo, 1e-9);
}

TEST(Pendulum, ASetPointChangeUpdatesUStarWithTheTarget) {
  Scenario s;
  s.type = ScenarioType::kSetPoints;
  s.set_points = {{0.0, V1(-M_PI / 4)}, {20.0, V1(0.3)}};
  s.target = V1(0.3);
  s.duration = 40.0;
  SimOptions o;
  o.mode = SimMode::kContinuous;
  o.record_interval = 0.01;
  const SimResult r = Simulate(Pendulum(), PendulumLag(8.0, true), s, o);
  ASSERT_TRUE(r.summary.usable());
  // Each target held exactly (with the first target's u* kept, the second would sag by about
  // (u*(0.3) - u*(-pi/4)) / K_P, 0.15 rad).
  const std::size_t before = static_cast<std::size_t>(19.99 / 0.01);
  EXPECT_NEAR(r.trajectory.Q(before, 0), -M_PI / 4, 1e-7);
  EXPECT_NEAR(r.trajectory.q.back(), 0.3, 1e-9);
  // The recorded u at rest is u* of the target in force: -m g r cos 0.3.
  EXPECT_NEAR(r.trajectory.u.back(), -kMgr * std::cos(0.3), 1e-8);
}

TEST(Pendulum, TheExtendedEnergyDecreasesWithGravity) {
  // Theorem 1 on the ideal loop with gravity and u*: H_d = H + Hbar - u*^T e never rises.
  const double target = -M_PI / 4;
  for (double v0 : {0.0, 2.0, -4.0}) {
    Scenario s;
    s.target = V1(target);
    s.initial_q = V1(0.5);
    s.initial_v = V1(v0);
    s.duration = 20.0;
    SimOptions o;
    o.mode = SimMode::kContinuous;
    const SimResult r = Simulate(Pendulum(), PendulumLag(8.0, true), s, o);
    ASSERT_TRUE(r.summary.usable());
    const std::vector<double>& Hd = r.trajectory.Hd;
    double rise = 0.0, least = Hd.front(), scale = 0.0;
    for (double h : Hd) {
      rise = std::max(rise, h - least), least = std::min(least, h);
      scale = std::max(scale, std::abs(h));
    }
    EXPECT_LE(rise, 1e-9 * scale + 1e-12) << "v0 " << v0;
    EXPECT_NEAR(Hd.back(), -kMgr * std::sin(target), 1e-9);  // H_d(xi*) = V(q*)
  }
}

TEST(Pendulum, C2sHessianFailsBelowTheGravityStiffnessWhereXiStarIsASaddle) {
  // At q* = -pi/4 gravity's stiffness is -m g r sin(pi/4) = -3.47 N m/rad: Hess H_d's (q, x_c)
  // block is [[K_P + K_I - 3.47, -K_I], [-K_I, K_I]], positive definite iff K_P > 3.47.
  const double target = -M_PI / 4, soft = kMgr * std::sin(M_PI / 4);
  for (double K : {2.0, 3.3, 3.6, 8.0}) {
    const VerifyReport r = Verify(Pendulum(), PendulumLag(K, true), {V1(target)}, Quick());
    const Check grad = Find(r, "C2", "|grad");
    EXPECT_EQ(grad.status, CheckStatus::kPass) << grad.note;
    EXPECT_LE(grad.value, 1e-12);
    const Check hess = Find(r, "C2", "lambda_min");
    const double ki = K / 3.0;
    Eigen::Matrix3d H;  // (q, p, x_c); the p block is 1/M = 1/0.26
    H << K + ki - soft, 0, -ki, 0, 1 / 0.26, 0, -ki, 0, ki;
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(H).eigenvalues().minCoeff();
    EXPECT_NEAR(hess.value, lmin, 1e-5) << "K " << K;
    EXPECT_EQ(hess.status, K > soft ? CheckStatus::kPass : CheckStatus::kFail) << "K " << K;
    if (K < soft) {
      EXPECT_NE(hess.note.find("negative stiffness 3.46"), std::string::npos) << hess.note;
      EXPECT_NE(hess.note.find("a saddle"), std::string::npos) << hess.note;
    }
    // C3: W = V - u* e + K_P e^2 / 2 has W'' = K_P + m g r sin q >= K_P - m g r, and
    // gravity_bound.hpp's k_g_bar is m g r (attained): strictly convex everywhere iff K_P > m g r.
    const Check c3 = Find(r, "C3");
    if (K > kMgr) {
      EXPECT_EQ(c3.status, CheckStatus::kPass) << c3.note;
      EXPECT_EQ(c3.value, 0.0);
      EXPECT_NE(c3.note.find("xi* is the global minimum of H_d"), std::string::npos) << c3.note;
    } else {
      EXPECT_EQ(c3.status, CheckStatus::kFail) << c3.note;
      EXPECT_NEAR(c3.value, K - kMgr, 1e-9);
      EXPECT_NE(c3.note.find("does not establish (16)"), std::string::npos) << c3.note;
    }
    EXPECT_NE(hess.note.find("k_g_bar = 4.905 N m/rad"), std::string::npos) << hess.note;
  }
  // The saturated lag (30): only the local statement, with the linearised condition's numbers.
  Controller sat = MakeSaturatedLag(GainsFromShape({V1(8.0), V1(0.125), V1(1.5)}), V1(1.0), V1(1.0),
                                    V1(1.0), V1(1.0));
  sat.gravity_compensation = true;
  const Check c3 = Find(Verify(Pendulum(), sat, {V1(target)}, Quick()), "C3");
  EXPECT_EQ(c3.status, CheckStatus::kSkipped);
  EXPECT_NE(c3.note.find("only the local statement (C2)"), std::string::npos) << c3.note;
  EXPECT_NE(c3.note.find("lambda_min(diag(s) - B) = 3.095 N m/rad"), std::string::npos) << c3.note;
  // The sampled poses beside k_g_bar: none on request (the bound stays), and the count's rule.
  VerifyOptions none = Quick();
  none.gravity_poses = 0;
  const Check plain = Find(Verify(Pendulum(), sat, {V1(target)}, none), "C2", "lambda_min");
  EXPECT_NE(plain.note.find("k_g_bar = 4.905 N m/rad"), std::string::npos) << plain.note;
  EXPECT_EQ(plain.note.find("sampled poses"), std::string::npos) << plain.note;
  none.gravity_poses = -1;
  EXPECT_EQ(test::KeyOf([&] { none.Validate(); }), "gravity_poses[-1]");
  EXPECT_NE(test::ErrorOf([&] { none.Validate(); }).find("gravity_poses is -1"), std::string::npos);
  // Without u* C2 fails on the gradient and names the missing gravity torque.
  const Check bare =
      Find(Verify(Pendulum(), PendulumLag(8.0, false), {V1(0.0)}, Quick()), "C2", "|grad");
  EXPECT_EQ(bare.status, CheckStatus::kFail);
  EXPECT_NE(bare.note.find("u* = -4.905 N m is needed at joint1; the law supplies 0"),
            std::string::npos)
      << bare.note;
}

// Two rigid links in a vertical plane (axes y, gravity -z): M depends on q2.
Plant TwoLinks() {
  Plant p = Pendulum();
  ChainBody<double> second = p.params.chain.chain.bodies[0];
  second.joint = "joint2";
  second.origin_translation = Eigen::Vector3d(0.5, 0.0, 0.0);
  second.mass = 0.5;
  second.com = Eigen::Vector3d(0.2, 0.0, 0.0);
  p.params.chain.chain.bodies.push_back(second);
  p.params.chain.drives.assign(2, ChainJointDrive<double>{});
  p.params.damping = Mat::Identity(2, 2) * 3.0;
  p.params.friction.assign(2, DryFriction<double>{});
  p.coordinates = {"joint1", "joint2"};
  p.actuator.limit = Vec::Constant(2, std::numeric_limits<double>::infinity());
  p.actuator.force_per_amp = Vec::Ones(2);
  p.encoder.resolution = Vec::Zero(2);
  return p;
}

TEST(Linearisation, AtTheStaticInputTheStiffnessBlockIsMinusMInverseHessV) {
  // At an equilibrium (q*, 0, u*) the plant's d qddot/d q is -M(q*)^{-1} Hess V(q*) exactly (the
  // dM^{-1}/dq term multiplies G u* - grad V(q*) = 0); at u = 0 it is not.
  const Plant p = TwoLinks();
  const Vec q = V2(0.4, -0.9);
  const Vec u_star = StaticInput(p, q);
  const double h = 1e-5;
  Eigen::Matrix2d hess;
  for (int j = 0; j < 2; ++j) {
    Vec a = q, b = q;
    a[j] += h, b[j] -= h;
    hess.col(j) = (PotentialGradient(p.params, a) - PotentialGradient(p.params, b)) / (2 * h);
  }
  const Eigen::Matrix2d M = MassMatrix(p.params, q);
  const Eigen::Matrix2d expected = -M.inverse() * hess;
  const StateSpace at = LinearisePlant(p, q, u_star);
  EXPECT_LT((at.A.block(2, 0, 2, 2) - expected).cwiseAbs().maxCoeff(), 1e-7);
  const StateSpace bare = LinearisePlant(p, q);
  EXPECT_GT((bare.A.block(2, 0, 2, 2) - expected).cwiseAbs().maxCoeff(), 1e-2);
  // u* itself is the static balance: qddot = 0 at rest under u*.
  EXPECT_LT(ForwardDynamics(p.params, q, Vec(Vec::Zero(2)), u_star).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(GainFile, GravityCompensationIsAKeyOfEveryFamily) {
  test::TempFolder dir;
  const Plant p = VerticalAxis(-0.5);
  const std::string lag = dir.Write("lag.yaml",
                                    "controller:\n  type: lag\n  K: [2]\n  T: [0.5]\n"
                                    "  alpha: [1.5]\n  gravity_compensation: true\n");
  EXPECT_TRUE(LoadGainFile(lag, p).controller.gravity_compensation);
  const std::string pid =
      dir.Write("pid.yaml",
                "controller:\n  type: pid\n  G_P: [4]\n  G_D: [0.5]\n  G_I: [0]\n"
                "  gravity_compensation: true\n");
  EXPECT_TRUE(LoadGainFile(pid, p).controller.gravity_compensation);
  const std::string off =
      dir.Write("off.yaml", "controller: {type: lag, K: [2], T: [0.5], alpha: [1.5]}\n");
  EXPECT_FALSE(LoadGainFile(off, p).controller.gravity_compensation);
  const std::string bad =
      dir.Write("bad.yaml",
                "controller: {type: lag, K: [2], T: [0.5], alpha: [1.5], gravity_compensation: "
                "maybe}\n");
  const std::string what = test::ErrorOf<InputError>([&] { LoadGainFile(bad, p); });
  EXPECT_NE(what.find("bad.yaml:1:"), std::string::npos) << what;
  EXPECT_NE(what.find("gravity_compensation"), std::string::npos) << what;
}

}  // namespace
}  // namespace pbtune
