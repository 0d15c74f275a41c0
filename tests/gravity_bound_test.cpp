// The bound on gravity's stiffness of a serial chain (model/gravity_bound.hpp): equality where it
// is tight, above the Hessian at 10 000 random poses of every shipped robot, and the convexity
// condition against the closed form of a rigid and a flexible pendulum.
#include "pbtune/model/gravity_bound.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "pbtune/error.hpp"
#include "pbtune/io/robot_plant.hpp"
#include "pbtune/io/urdf_plant.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

constexpr double kG = 9.81;

ChainBody<double> Body(const std::string& name, ChainJointType type, Eigen::Vector3d axis,
                       Eigen::Vector3d origin, double mass, Eigen::Vector3d com) {
  ChainBody<double> b;
  b.joint = name, b.type = type, b.axis = axis, b.origin_translation = origin;
  b.mass = mass, b.com = com;
  b.inertia = 0.01 * Eigen::Matrix3d::Identity();
  return b;
}

const Eigen::Vector3d kY{0.0, 1.0, 0.0}, kZ{0.0, 0.0, 1.0}, kX{1.0, 0.0, 0.0};

// Hess V_g(q) by central differences of g = grad V_g (step 1e-6), symmetrised.
Eigen::MatrixXd GravityHessian(const SerialChain<double>& chain, const Eigen::VectorXd& q) {
  const int n = chain.dof();
  const double h = 1e-6;
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd a(n), b(n), ga(n), gb(n);
  for (int j = 0; j < n; ++j) {
    a = q, b = q;
    a[j] += h, b[j] -= h;
    GravityInto(chain, a.data(), ga.data());
    GravityInto(chain, b.data(), gb.data());
    H.col(j) = (ga - gb) / (2 * h);
  }
  return 0.5 * (H + H.transpose());
}

double Norm2(const Eigen::MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().cwiseAbs().maxCoeff();
}

TEST(GravityBound, SinglePendulumIsAttainedHanging) {
  SerialChain<double> c;
  const double m = 2.5, l = 0.4;
  c.bodies.push_back(Body("j", ChainJointType::kRevolute, kY, Eigen::Vector3d::Zero(), m,
                          Eigen::Vector3d(0.0, 0.0, -l)));
  const GravityBound b = BoundGravityStiffness(c);
  EXPECT_NEAR(b.k_g_bar, m * kG * l, 1e-11 * m * kG * l);
  EXPECT_NEAR(b.B(0, 0), m * kG * l, 1e-14);
  // Hess V_g = m g l cos q: the bound is its value at q = 0.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(1);
  EXPECT_NEAR(GravityHessian(c, q)(0, 0), m * kG * l, 1e-7);
  q[0] = 2.0;
  EXPECT_NEAR(GravityHessian(c, q)(0, 0), m * kG * l * std::cos(2.0), 1e-7);
}

TEST(GravityBound, TwoLinkArmIsAttainedHangingStraight) {
  const double m1 = 6.5, m2 = 2.0, l1 = 0.26, lc1 = 0.098, lc2 = 0.0229;
  SerialChain<double> c;
  c.bodies.push_back(Body("j1", ChainJointType::kRevolute, kY, Eigen::Vector3d::Zero(), m1,
                          Eigen::Vector3d(0.0, 0.0, -lc1)));
  c.bodies.push_back(Body("j2", ChainJointType::kRevolute, kY, Eigen::Vector3d(0.0, 0.0, -l1), m2,
                          Eigen::Vector3d(0.0, 0.0, -lc2)));
  const GravityBound b = BoundGravityStiffness(c);
  const double a = (m1 * lc1 + m2 * l1) * kG, bb = m2 * lc2 * kG;
  Eigen::Matrix2d expect;
  expect << a + bb, bb, bb, bb;
  EXPECT_LT((b.B - expect).cwiseAbs().maxCoeff(), 1e-13);
  // Hanging straight down the Hessian is B itself: equality of the norms.
  const Eigen::MatrixXd H0 = GravityHessian(c, Eigen::VectorXd::Zero(2));
  EXPECT_LT((H0 - expect).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_NEAR(b.k_g_bar, Norm2(H0), 1e-7);
  // Elsewhere strictly below.
  Eigen::VectorXd q(2);
  q << 1.0, -0.5;
  EXPECT_LT(Norm2(GravityHessian(c, q)), b.k_g_bar - 1.0);
}

TEST(GravityBound, AxesParallelToGravityGiveZeroRows) {
  // A vertical axis (turns about gravity) carrying a horizontal-axis pendulum: dV/dq_0 = 0.
  SerialChain<double> c;
  c.bodies.push_back(Body("yaw", ChainJointType::kRevolute, kZ, Eigen::Vector3d::Zero(), 3.0,
                          Eigen::Vector3d(0.1, 0.0, 0.0)));
  c.bodies.push_back(Body("pitch", ChainJointType::kRevolute, kY, Eigen::Vector3d(0.3, 0.0, 0.0),
                          1.5, Eigen::Vector3d(0.0, 0.0, -0.2)));
  const GravityBound b = BoundGravityStiffness(c);
  EXPECT_TRUE(b.aligned[0]);
  EXPECT_FALSE(b.aligned[1]);
  EXPECT_EQ(b.B(0, 0), 0.0);
  EXPECT_EQ(b.B(0, 1), 0.0);
  EXPECT_NEAR(b.k_g_bar, 1.5 * kG * 0.2, 1e-11);
  // Swapped (the vertical axis behind a pitch joint is not always vertical): no zero row.
  SerialChain<double> s;
  s.bodies.push_back(c.bodies[1]);
  s.bodies.push_back(c.bodies[0]);
  const GravityBound bs = BoundGravityStiffness(s);
  EXPECT_FALSE(bs.aligned[0] || bs.aligned[1]);
  EXPECT_GT(bs.B(1, 1), 0.0);
  // The horizontal 2DSFJ: both axes vertical, V_g constant, B = 0.
  const Plant rig = LoadRobotPlant(test::SourcePath("configs/robots/quanser_2dsfj.yaml"));
  const GravityBound br = BoundGravityStiffness(rig.params.chain.chain);
  EXPECT_EQ(br.k_g_bar, 0.0);
  EXPECT_EQ(br.B.cwiseAbs().maxCoeff(), 0.0);
}

TEST(GravityBound, PrismaticJoints) {
  // A vertical slide carrying a pendulum: V = (m1 + m2) g z - m2 g l cos q, H = diag(0, m2 g l
  // cos q); the slide's row is 0 and no travel is needed.
  SerialChain<double> up;
  up.bodies.push_back(Body("slide", ChainJointType::kPrismatic, kZ, Eigen::Vector3d::Zero(), 4.0,
                           Eigen::Vector3d(0.0, 0.0, 0.05)));
  up.bodies.push_back(Body("swing", ChainJointType::kRevolute, kY, Eigen::Vector3d(0, 0, 0.1), 1.0,
                           Eigen::Vector3d(0.0, 0.0, -0.3)));
  const GravityBound bu = BoundGravityStiffness(up);
  EXPECT_NEAR(bu.k_g_bar, 1.0 * kG * 0.3, 1e-11);
  EXPECT_EQ(bu.B(0, 0), 0.0);
  EXPECT_EQ(bu.B(0, 1), 0.0);
  // A pitch joint carrying a radial slide: the distance grows with the slide's travel, so the
  // bound needs it (+inf without), and a revolute-prismatic entry is m g.
  SerialChain<double> arm;
  arm.bodies.push_back(Body("pitch", ChainJointType::kRevolute, kY, Eigen::Vector3d::Zero(), 2.0,
                            Eigen::Vector3d(0.1, 0.0, 0.0)));
  arm.bodies.push_back(Body("reach", ChainJointType::kPrismatic, kX, Eigen::Vector3d(0.2, 0, 0),
                            1.0, Eigen::Vector3d(0.05, 0.0, 0.0)));
  EXPECT_TRUE(std::isinf(BoundGravityStiffness(arm).k_g_bar));
  const double travel = 0.4;
  const GravityBound ba = BoundGravityStiffness(arm, {0.0, travel});
  EXPECT_NEAR(ba.B(0, 0), kG * (2.0 * 0.1 + 1.0 * (0.2 + travel + 0.05)), 1e-12);
  EXPECT_NEAR(ba.B(0, 1), kG * 1.0, 1e-12);
  EXPECT_EQ(ba.B(1, 1), 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double largest = 0.0;
  for (int k = 0; k < 2000; ++k) {
    Eigen::VectorXd q(2);
    q << M_PI * u(rng), travel * u(rng);
    const Eigen::MatrixXd H = GravityHessian(arm, q);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) ASSERT_LE(std::abs(H(i, j)), ba.B(i, j) + 1e-6);
    largest = std::max(largest, Norm2(H));
  }
  EXPECT_LE(largest, ba.k_g_bar);
  EXPECT_GT(largest, 0.6 * ba.k_g_bar);  // not loose by more than 1.7x
}

TEST(GravityBound, ValidationNamesTheQuantity) {
  SerialChain<double> c;
  c.bodies.push_back(Body("slide", ChainJointType::kPrismatic, kZ, Eigen::Vector3d::Zero(), 1.0,
                          Eigen::Vector3d::Zero()));
  const std::string size = test::ErrorOf([&] { BoundGravityStiffness(c, {1.0, 2.0}); });
  EXPECT_NE(size.find("travel has 2 entries; the chain has 1 joints"), std::string::npos) << size;
  const std::string neg = test::ErrorOf([&] { BoundGravityStiffness(c, {-1.0}); });
  EXPECT_NE(neg.find("travel of joint slide is -1 m"), std::string::npos) << neg;
  ChainPlantParams<double> p;
  p.chain = c;
  p.drives.resize(1);
  double least = 0.0;
  int joint = -1;
  const GravityBound b = BoundGravityStiffness(c, {1.0});
  const std::string k = test::ErrorOf(
      [&] { ConvexityMargin(p, b, Eigen::VectorXd::Constant(1, -2.0), least, joint); });
  EXPECT_NE(k.find("the stiffness of joint slide is -2"), std::string::npos) << k;
  const std::string ks =
      test::ErrorOf([&] { ConvexityMargin(p, b, Eigen::VectorXd::Zero(2), least, joint); });
  EXPECT_NE(ks.find("the stiffness has 2 entries"), std::string::npos) << ks;
}

// W = V + 1/2 k theta^2 of one flexible pendulum, V = -m g l cos q + 1/2 K (q - theta)^2: Hess W
// at the worst pose (cos q = -1) is [[K - m g l, -K], [-K, K + k]], positive definite iff
// K k / (K + k) > m g l. ConvexityMargin is exactly that difference: the condition is sharp.
TEST(GravityBound, ConvexityMarginIsTheSeriesStiffnessAboveGravity) {
  const double m = 2.0, l = 0.5, mgl = m * kG * l;
  ChainPlantParams<double> p;
  p.chain.bodies.push_back(Body("j", ChainJointType::kRevolute, kY, Eigen::Vector3d::Zero(), m,
                                Eigen::Vector3d(0.0, 0.0, -l)));
  p.drives.resize(1);
  const GravityBound b = BoundGravityStiffness(p.chain);
  double least = 0.0;
  int joint = -1;
  // Rigid: k - m g l.
  EXPECT_NEAR(ConvexityMargin(p, b, Eigen::VectorXd::Constant(1, 30.0), least, joint), 30.0 - mgl,
              1e-9);
  EXPECT_EQ(least, 30.0);
  EXPECT_EQ(joint, 0);
  // Flexible: the series form, on both sides of the boundary.
  p.drives[0].flexible = true;
  p.drives[0].stiffness = 40.0;
  for (const double k : {12.0, 20.0, 60.0}) {
    const double s = 40.0 * k / (40.0 + k);
    const double margin = ConvexityMargin(p, b, Eigen::VectorXd::Constant(1, k), least, joint);
    EXPECT_NEAR(margin, s - mgl, 1e-9);
    EXPECT_NEAR(least, s, 1e-12);
    Eigen::Matrix2d W;
    W << 40.0 - mgl, -40.0, -40.0, 40.0 + k;
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(W).eigenvalues().minCoeff();
    EXPECT_EQ(lmin > 0.0, margin > 0.0) << "k = " << k;
  }
}

// Every shipped robot (and the mixed test chain): |Hess V_g(q)_ij| <= B_ij and ||Hess V_g(q)||_2
// <= k_g_bar at 10 000 random poses; the sampled maximum is reported (docs/robots.md states the
// ratio from verify's line).
TEST(GravityBound, AboveTheHessianOfEveryShippedRobot) {
  struct Robot {
    std::string name;
    SerialChain<double> chain;
    std::vector<double> travel;
  };
  std::vector<Robot> robots;
  for (const char* overlay : {"configs/robots/pelican_2dof.yaml", "configs/robots/puma560.yaml",
                              "configs/robots/quanser_2dsfj.yaml"}) {
    robots.push_back({overlay, LoadRobotPlant(test::SourcePath(overlay)).params.chain.chain, {}});
  }
  Robot mixed{"tests/data/robots/test_chain6.urdf",
              LoadUrdfChain(test::SourcePath("tests/data/robots/test_chain6.urdf")).chain,
              {}};
  for (const auto& body : mixed.chain.bodies)
    mixed.travel.push_back(body.type == ChainJointType::kPrismatic ? 0.3 : 0.0);
  robots.push_back(mixed);
  for (const Robot& r : robots) {
    const GravityBound b = BoundGravityStiffness(r.chain, r.travel);
    ASSERT_TRUE(std::isfinite(b.k_g_bar)) << r.name;
    const int n = r.chain.dof();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double largest = 0.0;
    const double tol = 1e-6 * (1.0 + b.k_g_bar);
    for (int k = 0; k < 10000; ++k) {
      Eigen::VectorXd q(n);
      for (int j = 0; j < n; ++j) {
        q[j] = u(rng) * (r.chain.bodies[j].type == ChainJointType::kRevolute ? M_PI : r.travel[j]);
      }
      const Eigen::MatrixXd H = GravityHessian(r.chain, q);
      ASSERT_LE((H.cwiseAbs() - b.B).maxCoeff(), tol) << r.name << " at pose " << k;
      largest = std::max(largest, Norm2(H));
    }
    EXPECT_LE(largest, b.k_g_bar + tol) << r.name;
    std::cout << r.name << ": k_g_bar " << b.k_g_bar << ", sampled max " << largest << "\n";
    if (b.k_g_bar > 0.0) {
      EXPECT_GT(largest, 0.2 * b.k_g_bar) << r.name << ": the bound should not be loose by 5x";
    } else {
      EXPECT_LT(largest, 1e-6) << r.name;
    }
  }
}

TEST(GravityBound, SamplerStaysBelowTheBound) {
  const Plant puma = LoadRobotPlant(test::SourcePath("configs/robots/puma560.yaml"));
  const SerialChain<double>& c = puma.params.chain.chain;
  const double sampled = SampledGravityStiffness(c, 500, 1);
  EXPECT_GT(sampled, 0.0);
  EXPECT_LE(sampled, BoundGravityStiffness(c).k_g_bar);
  EXPECT_EQ(sampled, SampledGravityStiffness(c, 500, 1));  // seeded: the same every run
}

}  // namespace
}  // namespace pbtune
