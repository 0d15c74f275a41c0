// Tuning on n joints: the shipped robots' specs (chain plants, link-space scenarios) and the
// constraints that exist for them, each against a closed form, verify or the simulator:
// - the Pelican spec on a short budget verifies at every target; the input bound's room, C2's
//   Hessian and C3 (the lag) flip exactly where the closed forms of the Pelican's gravity say;
// - the PUMA 560's C1 is the block matrix of Theorem 1; a short PUMA tune (the shipped spec, a
//   small budget) returns gains that keep (32) with |u*|, C1, C2 and the sampled loop's stability
//   as verify and the formulas, not the tuner, compute them;
// - the sampled loop's stability constraint flips where the simulated loop starts to diverge.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/tune_output.hpp"
#include "pbtune/io/tune_spec_loader.hpp"
#include "pbtune/io/verify_output.hpp"
#include "pbtune/model/equilibrium.hpp"
#include "pbtune/tune/tuner.hpp"
#include "pbtune/verify/verify.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

// ---- The shipped robots' specs ------------------------------------------------------------

// The Pelican's gravity torque g(q) = (a sin q1 + b sin(q1 + q2), b sin(q1 + q2)) (Kelly et al.'s
// closed form, V = -a cos q1 - b cos(q1 + q2)): a and b read off the plant at two poses.
void PelicanGravityConstants(const Plant& plant, double& a, double& b) {
  b = StaticInput(plant, test::V2(0.0, M_PI / 2))[1];
  a = StaticInput(plant, test::V2(M_PI / 2, 0.0))[0] - b;
}

// The shipped Pelican spec on a short budget: the tuned gains carry the compensation into the gain
// file and pass every check verify makes, at every scenario's target.
TEST(ChainSpecs, PelicanShortTuneVerifiesAtEveryTarget) {
  TuneSpecFile file = LoadTuneSpecFile(test::SourcePath("configs/tune/pelican_satlag.yaml"));
  TuneSpec& spec = file.spec;
  EXPECT_TRUE(spec.gravity_compensation);
  ASSERT_EQ(spec.scenarios.size(), 2u);
  EXPECT_EQ(spec.scenarios[1].scenario.target, test::V2(1.4, -0.9));  // rigid joints: q_a* = q_l*
  spec.search.max_evaluations = 60;
  const TuneResult r = Tune(spec);
  ASSERT_TRUE(r.usable()) << r.message;
  EXPECT_TRUE(r.controller.gravity_compensation);
  std::set<std::string> names;
  for (const Constraint& k : r.constraints) {
    names.insert(k.name);
    EXPECT_TRUE(k.holds()) << k.name;
  }
  for (const char* name : {"corollary1 shoulder", "corollary1 elbow", "input_bound shoulder",
                           "input_bound elbow", "C2 up", "C2 out"}) {
    EXPECT_TRUE(names.count(name)) << name;
  }
  std::vector<VerifyTarget> targets;
  std::vector<Scenario> scenarios;
  for (const TuneScenario& ts : spec.scenarios) {
    targets.push_back({ts.scenario.target, Vec()});
    scenarios.push_back(ts.scenario);
  }
  const VerifyReport v = Verify(spec.plant, r.controller, targets, scenarios, VerifyOptions{});
  EXPECT_TRUE(v.passed()) << VerifyTable(v, {});
  const test::TempFolder temp;
  const std::string out = temp.Path("gains.yaml");
  const std::string text = TunedGainFile(file, r, out);
  EXPECT_NE(text.find("gravity_compensation: true"), std::string::npos);
  // The overlay's hash covers its URDF.
  EXPECT_NE(text.find("plant_sha256: " +
                      Sha256OfFiles({test::SourcePath("configs/robots/pelican_2dof.yaml"),
                                     test::SourcePath("configs/robots/pelican_2dof.urdf")})),
            std::string::npos);
  std::ofstream(out) << text;
  const GainFile g = LoadGainFile(out, spec.plant);
  EXPECT_TRUE(g.controller.gravity_compensation);
  EXPECT_EQ(g.controller.lag.K_P, r.controller.lag.K_P);
}

// (32) with the room u* takes: the largest |g_i| over the targets, from the closed form.
TEST(ChainSpecs, InputBoundLeavesTheRoomOfTheLargestCompensation) {
  const TuneSpec spec = LoadTuneSpec(test::SourcePath("configs/tune/pelican_satlag.yaml"));
  double a = 0, b = 0;
  PelicanGravityConstants(spec.plant, a, b);
  EXPECT_NEAR(a, 11.51, 0.01);  // N m, the overlay's comment (m1 lc1 + m2 l1) g
  EXPECT_NEAR(b, 0.460, 0.001);
  const DesignSpace space(spec);
  // Targets (0.8, 0.6) and (1.4, -0.9) rad.
  const double s1 = a * std::sin(1.4) + b * std::sin(0.5), s2 = b * std::sin(1.4);
  EXPECT_NEAR(space.CompensationRoom()[0], s1, 1e-9);
  EXPECT_NEAR(space.CompensationRoom()[1], s2, 1e-9);
  const Controller c = space.ToController(space.Initial());
  for (const Constraint& k : space.Constraints(c)) {
    if (k.name == "input_bound shoulder") {
      EXPECT_NEAR(k.quantity, c.SaturationBound()[0] + s1, 1e-9);
      EXPECT_DOUBLE_EQ(k.bound, 150.0);
    }
  }
}

// C2's Hessian: with the arm upright, q* = (pi, 0), gravity's stiffness is negative, Hess V =
// [[-a - b, -b], [-b, -b]], and xi* is a minimum of H_d iff Hess V + diag(K~_P) > 0, i.e. (with
// K~_P,2 = k2 > b) K~_P,1 > a + b + b^2 / (k2 - b). The constraint and verify agree on both sides.
TEST(ChainSpecs, C2ConstraintHoldsExactlyAboveTheUprightArmsGravityStiffness) {
  TuneSpec spec = LoadTuneSpec(test::SourcePath("configs/tune/pelican_satlag.yaml"));
  spec.scenarios.resize(1);
  spec.scenarios[0].scenario.target = test::V2(M_PI, 0.0);
  double a = 0, b = 0;
  PelicanGravityConstants(spec.plant, a, b);
  const double k2 = 5.0, k1 = a + b + b * b / (k2 - b);  // N m/rad
  const DesignSpace space(spec);
  VerifyOptions vo;
  vo.random_states = 0;
  vo.duration = 0.05;
  for (double f : {0.97, 1.03}) {
    SCOPED_TRACE(f);
    // alpha_1 = beta_1 = 1: K~_P = K_P = K.
    const LagGains g =
        GainsFromShape({test::V2(f * k1, k2), test::V2(0.05, 0.05), test::V2(1.1, 1.1)});
    const Vec one = test::V2(1.0, 1.0);
    Controller c = MakeSaturatedLag(g, one, one, one, one);
    c.gravity_compensation = true;
    bool found = false;
    for (const Constraint& k : space.Constraints(c)) {
      if (k.name != "C2 up") continue;
      found = true;
      EXPECT_EQ(k.holds(), f > 1.0) << k.quantity;
    }
    EXPECT_TRUE(found);
    const VerifyReport v = Verify(spec.plant, c, {VerifyTarget{test::V2(M_PI, 0.0), Vec()}},
                                  {spec.scenarios[0].scenario}, vo);
    for (const Check& k : v.checks) {
      if (k.id == "C2" && k.quantity.rfind("lambda_min", 0) == 0) {
        EXPECT_EQ(k.status == CheckStatus::kPass, f > 1.0) << k.value;
      }
    }
  }
}

// C1 for the PUMA's non-diagonal D (the springs' damping couples link and motor): the search's
// Schur form holds exactly when [[D, G], [G^T, R_c / (1 + margin)]] is positive definite.
TEST(ChainSpecs, C1ConstraintIsTheBlockMatrixOfTheoremOne) {
  const TuneSpec spec = LoadTuneSpec(test::SourcePath("configs/tune/puma560_satlag.yaml"));
  const Plant& p = spec.plant;
  ASSERT_EQ(p.n(), 9);
  const Mat& D = p.params.damping;
  EXPECT_NE(D(0, 3), 0.0);  // joint1's link and motor
  const DesignSpace space(spec);
  std::mt19937 rng(3);
  // R_c: the initial design's scaled by a common factor in [0.05, 20] and a joint's own in
  // [0.7, 1.4], so that both sides of the boundary are sampled.
  std::uniform_real_distribution<double> common(std::log(0.05), std::log(20.0)),
      own(std::log(0.7), std::log(1.4));
  int holds = 0, fails = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Controller c = space.ToController(space.Initial());
    const double scale = std::exp(common(rng));
    for (int i = 0; i < 6; ++i) c.lag.R_c[i] *= scale * std::exp(own(rng));
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(15, 15);
    B.topLeftCorner(9, 9) = D;
    for (int i = 0; i < 6; ++i) {
      B(3 + i, 9 + i) = B(9 + i, 3 + i) = 1.0;
      B(9 + i, 9 + i) = c.lag.R_c[i] / (1.0 + spec.corollary1_margin);
    }
    const bool pd = B.llt().info() == Eigen::Success;
    for (const Constraint& k : space.Constraints(c)) {
      if (k.name == "C1") { EXPECT_EQ(k.holds(), pd) << trial; }
    }
    (pd ? holds : fails) += 1;
  }
  EXPECT_GT(holds, 20);  // both sides are sampled
  EXPECT_GT(fails, 20);
}

// The shipped PUMA spec: link-space targets, the initial design feasible, and the
// lag laws refuse a gravity-loaded target without compensation, naming the key.
TEST(ChainSpecs, Puma560SpecTargetsAreTheMotorsThatHoldTheLinks) {
  const std::string path = test::SourcePath("configs/tune/puma560_satlag.yaml");
  const TuneSpec spec = LoadTuneSpec(path);
  EXPECT_TRUE(spec.gravity_compensation);
  Vec q_link(6);
  q_link << 0.5, -0.5, 0.5, 0.5, 0.5, 0.5;
  EXPECT_EQ(spec.scenarios[0].scenario.target,
            Vec(EquilibriumFromLinks(spec.plant, q_link).tail(6)));
  EXPECT_EQ(spec.cost_coordinates, (std::vector<int>{0, 1, 2, 6, 7, 8}));  // the links
  const DesignSpace space(spec);
  for (const Constraint& k : space.Constraints(space.ToController(space.Initial()))) {
    EXPECT_TRUE(k.holds()) << k.name << " " << k.value;
  }
  const test::TempFolder temp;
  std::string text = test::ReadFile(path);
  text.replace(text.find("  gravity_compensation: true"), 28, "");
  text.replace(text.find("../robots/puma560.yaml"), 22,
               test::SourcePath("configs/robots/puma560.yaml"));
  const std::string bad = temp.Write("spec.yaml", text);
  const std::string msg = test::ErrorOf([&] { LoadTuneSpec(bad); });
  EXPECT_NE(msg.find(bad + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find(": controller: scenario reach's target needs the static input u* = "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("set gravity_compensation: true"), std::string::npos) << msg;
}

// ---- C3 and the sampled loop's stability ------------------------------------------------------

// verify's C3 for the lag (22) on the Pelican: lambda_min(diag(K_P) - B) > 0 with B = [[a + b,
// b], [b, b]] (gravity_bound.hpp's sharpness note), so it flips where K_P,1 = a + b + b^2/(K_P,2
// - b), the same line as the upright arm's C2. The constraint's quantity is that eigenvalue in
// closed form, and constraint and verify agree on both sides. The saturated lag gets no C3
// constraint, and the tune says why.
TEST(ChainSpecs, C3ConstraintOfTheLagIsVerifysConvexityCondition) {
  TuneSpec spec = LoadTuneSpec(test::SourcePath("configs/tune/pelican_satlag.yaml"));
  {
    const DesignSpace satlag(spec);
    for (const Constraint& k : satlag.Constraints(satlag.ToController(satlag.Initial())))
      EXPECT_NE(k.name, "C3");
    ASSERT_EQ(satlag.Notes().size(), 1u);
    EXPECT_NE(satlag.Notes()[0].find("no C3 constraint: for the saturated lag (30)"),
              std::string::npos);
  }
  spec.family = ControllerType::kLag;
  spec.variables.erase(std::remove_if(spec.variables.begin(), spec.variables.end(),
                                      [](const DesignVariable& v) {
                                        return v.name != "K" && v.name != "T" && v.name != "alpha";
                                      }),
                       spec.variables.end());
  spec.scenarios.resize(1);
  double a = 0, b = 0;
  PelicanGravityConstants(spec.plant, a, b);
  const double k2 = 5.0, k1 = a + b + b * b / (k2 - b);  // N m/rad
  const DesignSpace space(spec);
  EXPECT_TRUE(space.Notes().empty());
  VerifyOptions vo;
  vo.random_states = 0;
  vo.duration = 0.05;
  vo.gravity_poses = 0;
  for (double f : {0.97, 1.03}) {
    SCOPED_TRACE(f);
    Controller c =
        MakeLag(GainsFromShape({test::V2(f * k1, k2), test::V2(0.05, 0.05), test::V2(1.1, 1.1)}));
    c.gravity_compensation = true;
    // lambda_min of [[K1 - a - b, -b], [-b, K2 - b]].
    const double d1 = f * k1 - a - b, d2 = k2 - b;
    const double closed = 0.5 * (d1 + d2 - std::sqrt((d1 - d2) * (d1 - d2) + 4 * b * b));
    int found = 0;
    for (const Constraint& k : space.Constraints(c)) {
      if (k.name != "C3") continue;
      ++found;
      EXPECT_NEAR(k.quantity, closed, 1e-9 * k1);
      EXPECT_EQ(k.holds(), f > 1.0) << k.quantity;
      EXPECT_EQ(k.relation, ">");
      EXPECT_EQ(k.unit, "N m/rad");
    }
    EXPECT_EQ(found, 1);
    const VerifyReport v =
        Verify(spec.plant, c, {VerifyTarget{spec.scenarios[0].scenario.target, Vec()}},
               {spec.scenarios[0].scenario}, vo);
    int c3 = 0;
    for (const Check& k : v.checks) {
      if (k.id != "C3") continue;
      ++c3;
      EXPECT_EQ(k.status == CheckStatus::kPass, f > 1.0) << k.quantity << " " << k.note;
      if (f < 1.0) {
        EXPECT_NEAR(k.value, closed, 1e-9 * k1);  // verify prints the same quantity
      }
    }
    EXPECT_EQ(c3, 1);
  }
}

// A single axis (inertia 0.01 kg m^2, damping 0.05 N m s/rad, no gravity) under the lag sampled
// at 200 Hz: passive in continuous time for every gain, unstable when sampled above a critical
// K. The loop_stability constraint flips there (found by bisection on it), agrees with verify's
// loop_stability, and the simulator (RK4 through the zero-order hold, independently of the
// linearisation) decays at 0.8 times that K and grows at 1.25 times it. A continuous spec
// has no such constraint.
TEST(ChainSpecs, LoopStabilityConstraintFlipsWhereTheSampledLoopDiverges) {
  const test::TempFolder temp;
  temp.Write("plant.yaml", R"(family: single_axis
joint: revolute
parameters: {inertia: 0.01}
damping: [0.05]
)");
  const std::string spec_text = R"(plant: plant.yaml
controller: {type: lag}
design:
  K: {min: [0.01], max: [1.0e6]}
  T: {fixed: [0.5]}
  alpha: {fixed: [1.5]}
simulation: {mode: sampled, sample_rate: 200}
scenarios:
  step: {type: step, target: [0.5], duration: 3.0}
cost:
  iae: {weight: 1.0, scale: 0.1}
search: {max_evaluations: 20}
)";
  const TuneSpec spec = LoadTuneSpec(temp.Write("spec.yaml", spec_text));
  const DesignSpace space(spec);
  auto controller = [&](double K) {
    return MakeLag(GainsFromShape({test::V1(K), test::V1(0.5), test::V1(1.5)}));
  };
  auto constraint = [&](double K) {
    for (const Constraint& k : space.Constraints(controller(K)))
      if (k.name == "loop_stability step") return k;
    ADD_FAILURE() << "no loop_stability step";
    return Constraint{};
  };
  ASSERT_TRUE(constraint(1.0).holds());
  ASSERT_FALSE(constraint(1e6).holds());
  double lo = 1.0, hi = 1e6;
  while (hi / lo > 1.0 + 1e-6) {
    const double mid = std::sqrt(lo * hi);
    (constraint(mid).holds() ? lo : hi) = mid;
  }
  VerifyOptions vo;
  vo.random_states = 0;
  vo.duration = 0.05;
  vo.sample_rate = 200;
  const Scenario& step = spec.scenarios[0].scenario;
  for (double f : {0.8, 1.25}) {
    SCOPED_TRACE(f);
    const double K = f * lo;
    const Constraint k = constraint(K);
    EXPECT_EQ(k.holds(), f < 1.0);
    const VerifyReport v =
        Verify(spec.plant, controller(K), {VerifyTarget{step.target, Vec()}}, {step}, vo);
    for (const Check& c : v.checks) {
      if (c.id != "loop_stability") continue;
      EXPECT_EQ(c.status == CheckStatus::kPass, f < 1.0) << c.note;
      EXPECT_EQ(c.value, k.quantity);  // the same 1 - spectral radius
    }
    const SimResult r = Simulate(spec.plant, controller(K), step, spec.simulation);
    // The largest |e| over the second second and over the third: a decaying or growing loop.
    double early = 0.0, late = 0.0;
    for (std::size_t s = 0; r.summary.usable() && s < r.trajectory.size(); ++s) {
      const double t = r.trajectory.t[s], e = std::abs(r.trajectory.Q(s, 0) - 0.5);
      if (t >= 1.0) (t < 2.0 ? early : late) = std::max(t < 2.0 ? early : late, e);
    }
    const bool grows = !r.summary.usable() || late > early;
    EXPECT_EQ(grows, f > 1.0) << early << " -> " << late << " " << r.summary.message;
  }
  std::string continuous = spec_text;
  continuous.replace(continuous.find("mode: sampled"), 13, "mode: continuous");
  const TuneSpec cont_spec = LoadTuneSpec(temp.Write("cont.yaml", continuous));
  const DesignSpace cont(cont_spec);  // keeps a reference to its spec
  for (const Constraint& k : cont.Constraints(controller(1.0)))
    EXPECT_NE(k.name, "loop_stability step");
}

// CI's PUMA 560 tune: the shipped spec on a 40-evaluation budget (the search's global stage
// only; the full tune takes minutes). Its gains keep, as computed here from the controller and
// as verify checks them: (32) with the room of the largest |u*| over both targets, C1 as the
// block matrix of Theorem 1, C2's Hessian at both targets, the sampled loop's stability, and
// the spec's requirements (overshoot, steady-state error).
TEST(ChainSpecs, Puma560ShortTuneKeepsTheInputBoundC1C2AndTheSampledLoop) {
  TuneSpecFile file = LoadTuneSpecFile(test::SourcePath("configs/tune/puma560_satlag.yaml"));
  TuneSpec& spec = file.spec;
  spec.search.max_evaluations = 40;
  const TuneResult r = Tune(spec);
  ASSERT_TRUE(r.usable()) << r.message;
  const Plant& p = spec.plant;
  const Controller& c = r.controller;
  std::set<std::string> names;
  for (const Constraint& k : r.constraints) {
    names.insert(k.name);
    EXPECT_TRUE(k.holds()) << k.name << " " << k.value;
  }
  for (const char* name :
       {"C1", "C2 reach", "C2 lift", "loop_stability reach", "loop_stability lift",
        "input_bound joint2_motor", "requirement overshoot in reach",
        "requirement overshoot in lift", "requirement steady_state_error in lift"}) {
    EXPECT_TRUE(names.count(name)) << name;
  }
  EXPECT_FALSE(names.count("C3"));
  ASSERT_EQ(r.notes.size(), 1u);  // why there is no C3 constraint
  // (32) with |u*|: the static input at each target, from the equilibrium, not the tuner.
  Vec room = Vec::Zero(6);
  std::vector<VerifyTarget> targets;
  std::vector<Scenario> scenarios;
  for (const TuneScenario& ts : spec.scenarios) {
    room = room.cwiseMax(StaticInput(p, p.Equilibrium(ts.scenario.target)).cwiseAbs());
    targets.push_back({ts.scenario.target, Vec()});
    scenarios.push_back(ts.scenario);
  }
  EXPECT_GT(room[1], 37.0);  // joint 2 holds the upper arm (u*_2 = 37.4 N m at lift)
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(c.lag.K_P[i] * c.alpha_1[i] + c.lag.K_I[i] * c.alpha_2[i] + room[i],
              p.actuator.limit[i])
        << i;
  }
  // C1: [[D, G], [G^T, R_c]] > 0.
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(15, 15);
  B.topLeftCorner(9, 9) = p.params.damping;
  for (int i = 0; i < 6; ++i) {
    B(3 + i, 9 + i) = B(9 + i, 3 + i) = 1.0;
    B(9 + i, 9 + i) = c.lag.R_c[i];
  }
  EXPECT_EQ(B.llt().info(), Eigen::Success);
  VerifyOptions vo;
  vo.random_states = 0;
  vo.duration = 0.05;
  vo.gravity_poses = 0;
  const VerifyReport v = Verify(p, c, targets, scenarios, vo);
  std::set<std::string> passed;
  for (const Check& k : v.checks) {
    if (k.id == "input_bound" || k.id == "C1" || k.id == "C2" || k.id == "loop_stability") {
      EXPECT_EQ(k.status, CheckStatus::kPass) << k.id << " " << k.joint << " " << k.note;
      passed.insert(k.id);
    }
  }
  EXPECT_EQ(passed.size(), 4u) << VerifyTable(v, {});
}

}  // namespace
}  // namespace pbtune
