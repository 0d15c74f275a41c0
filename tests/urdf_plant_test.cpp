// URDF plants (io/urdf_plant.hpp, model/chain_plant.hpp): the chain dynamics of every shipped URDF
// against orocos-kdl (KDL::ChainDynParam on the chain kdl_parser builds from the same file),
// through the templated functions and the simulator's double kernel (model/chain_kernel.hpp), the
// 2DSFJ as URDF + overlay against the quanser_2dsfj family, and every rule of the loader firing
// with a message that names the file and the element.
#include "pbtune/io/urdf_plant.hpp"

#include <gtest/gtest.h>
#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include "pbtune/io/config.hpp"
#include "pbtune/model/chain_kernel.hpp"
#include "pbtune/model/plant.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

// Every URDF the repository ships (configs/robots) and the test chains (tests/data/robots).
std::vector<std::string> ShippedUrdfs() {
  std::vector<std::string> out;
  for (const char* dir : {"configs/robots", "tests/data/robots"}) {
    for (const auto& e : fs::directory_iterator(test::SourcePath(dir))) {
      if (e.path().extension() == ".urdf") out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(UrdfChain, DynamicsAgreeWithOrocosKdlOnEveryShippedUrdf) {
  const std::vector<std::string> files = ShippedUrdfs();
  ASSERT_GE(files.size(), 4u);  // the 2DSFJ, the Pelican, the PUMA 560, the test chain
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    UrdfChain uc = LoadUrdfChain(file);
    uc.chain.gravity = Eigen::Vector3d(0.4, -1.1, -9.81);  // not along an axis of the chain
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromFile(file, tree));
    KDL::Chain kchain;
    ASSERT_TRUE(tree.getChain(uc.root_link, uc.tip_link, kchain));
    const int n = uc.chain.dof();
    ASSERT_EQ(static_cast<int>(kchain.getNrOfJoints()), n);
    KDL::ChainDynParam dyn(
        kchain, KDL::Vector(uc.chain.gravity[0], uc.chain.gravity[1], uc.chain.gravity[2]));
    for (int trial = 0; trial < 50; ++trial) {
      KDL::JntArray q(n), v(n), cor(n), grav(n);
      VecX qx(n), vx(n);
      for (int i = 0; i < n; ++i) {
        qx[i] = q(i) = (uc.chain.bodies[i].type == ChainJointType::kPrismatic ? 0.2 : 3.0) * u(rng);
        vx[i] = v(i) = 2.0 * u(rng);
      }
      KDL::JntSpaceInertiaMatrix Mk(n);
      ASSERT_EQ(dyn.JntToMass(q, Mk), 0);
      ASSERT_EQ(dyn.JntToCoriolis(q, v, cor), 0);
      ASSERT_EQ(dyn.JntToGravity(q, grav), 0);
      std::vector<double> M(n * n);
      VecX h(n), g(n);
      MassMatrixInto(uc.chain, qx.data(), M.data());
      BiasForcesInto(uc.chain, qx.data(), vx.data(), h.data());
      GravityInto(uc.chain, qx.data(), g.data());
      // The three at once (what the simulator calls).
      std::vector<double> M3(n * n);
      VecX h3(n), g3(n);
      DynamicsTermsInto(uc.chain, qx.data(), vx.data(), M3.data(), h3.data(), g3.data());
      // The simulator's double kernel (model/chain_kernel.hpp).
      std::vector<double> Mf(n * n);
      VecX hf(n), gf(n);
      ChainKernel(uc.chain).TermsInto(qx.data(), vx.data(), Mf.data(), hf.data(), gf.data());
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          EXPECT_NEAR(M[i * n + j], Mk(i, j), 1e-10 * (1 + std::abs(Mk(i, j)))) << i << "," << j;
          EXPECT_NEAR(M3[i * n + j], Mk(i, j), 1e-10 * (1 + std::abs(Mk(i, j)))) << i << "," << j;
          EXPECT_NEAR(Mf[i * n + j], Mk(i, j), 1e-10 * (1 + std::abs(Mk(i, j)))) << i << "," << j;
        }
        EXPECT_NEAR(g[i], grav(i), 1e-10 * (1 + std::abs(grav(i)))) << i;
        EXPECT_NEAR(h[i] - g[i], cor(i), 1e-10 * (1 + std::abs(cor(i)))) << i;
        EXPECT_NEAR(g3[i], grav(i), 1e-10 * (1 + std::abs(grav(i)))) << i;
        EXPECT_NEAR(h3[i] - g3[i], cor(i), 1e-10 * (1 + std::abs(cor(i)))) << i;
        EXPECT_NEAR(gf[i], grav(i), 1e-10 * (1 + std::abs(grav(i)))) << i;
        EXPECT_NEAR(hf[i] - gf[i], cor(i), 1e-10 * (1 + std::abs(cor(i)))) << i;
      }
    }
  }
}

TEST(UrdfPlant, Quanser2DsfjAsUrdfEqualsTheFamily) {
  const Plant family = LoadPlantFile(test::SourcePath("configs/plants/quanser_2dsfj.yaml"));
  const UrdfPlant urdf = LoadUrdfPlant(test::SourcePath("configs/robots/quanser_2dsfj.yaml"));
  ASSERT_EQ(urdf.params.n(), 4);
  ASSERT_EQ(urdf.params.m(), 2);
  EXPECT_EQ(urdf.coordinates,
            (std::vector<std::string>{"joint1", "joint2", "joint1_motor", "joint2_motor"}));
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    double q[4], v[4], tau[4], M1[16], F1[16], M2[16], F2[16];
    for (int i = 0; i < 4; ++i) q[i] = 4 * u(rng), v[i] = 3 * u(rng), tau[i] = u(rng);
    DynamicsInto(family.params, q, v, tau, M1, F1);
    ChainPlantDynamicsInto(urdf.params, q, v, tau, M2, F2);
    for (int i = 0; i < 16; ++i) EXPECT_NEAR(M1[i], M2[i], 1e-12) << i;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(F1[i], F2[i], 1e-12) << i;
    const double E1 = EnergyOf(family.params, q, v), E2 = ChainPlantEnergy(urdf.params, q, v);
    EXPECT_NEAR(E1, E2, 1e-12);
  }
  for (int i = 0; i < 4; ++i) {
    const DryFriction<double>& a = family.params.friction[i];
    const DryFriction<double>& b = urdf.params.friction[i];
    EXPECT_EQ(a.coulomb, b.coulomb) << i;
    EXPECT_EQ(a.breakaway, b.breakaway) << i;
    EXPECT_EQ(a.stribeck_velocity, b.stribeck_velocity) << i;
    EXPECT_EQ(a.offset, b.offset) << i;
    EXPECT_NEAR(family.encoder.resolution[i], urdf.encoder_resolution[i], 1e-18) << i;
  }
  for (int i = 0; i < 2; ++i) EXPECT_EQ(family.actuator.limit[i], urdf.actuator_limit[i]);
}

// The Pelican (configs/robots/pelican_2dof.*) against the closed form of Kelly, Santibanez and
// Loria (2005, Ch. 5) with the Table 5.1 values: M, C qd and g at random states, and the overlay's
// friction per direction (the elbow's breakaway below its Coulomb level is accepted).
TEST(UrdfPlant, PelicanIsTheBooksClosedForm) {
  const UrdfPlant p = LoadUrdfPlant(test::SourcePath("configs/robots/pelican_2dof.yaml"));
  ASSERT_EQ(p.params.n(), 2);
  ASSERT_EQ(p.params.l(), 0);
  EXPECT_EQ(p.coordinates, (std::vector<std::string>{"shoulder", "elbow"}));
  const double l1 = 0.26, lc1 = 0.0983, lc2 = 0.0229, m1 = 6.5225, m2 = 2.0458, I1 = 0.1213,
               I2 = 0.0116, g0 = 9.81;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const double q[2] = {3 * u(rng), 3 * u(rng)}, v[2] = {4 * u(rng), 4 * u(rng)};
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double M11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I1 + I2;
    const double M12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2, M22 = m2 * lc2 * lc2 + I2;
    const double b = m2 * l1 * lc2 * s2;
    const double Cqd1 = -b * v[1] * v[0] - b * (v[0] + v[1]) * v[1], Cqd2 = b * v[0] * v[0];
    const double gr1 =
        (m1 * lc1 + m2 * l1) * g0 * std::sin(q[0]) + m2 * lc2 * g0 * std::sin(q[0] + q[1]);
    const double gr2 = m2 * lc2 * g0 * std::sin(q[0] + q[1]);
    double M[4], h[2], g[2];
    DynamicsTermsInto(p.params.chain, q, v, M, h, g);
    EXPECT_NEAR(M[0], M11, 1e-13);
    EXPECT_NEAR(M[1], M12, 1e-13);
    EXPECT_NEAR(M[2], M12, 1e-13);
    EXPECT_NEAR(M[3], M22, 1e-13);
    EXPECT_NEAR(g[0], gr1, 1e-12);
    EXPECT_NEAR(g[1], gr2, 1e-12);
    EXPECT_NEAR(h[0] - g[0], Cqd1, 1e-12);
    EXPECT_NEAR(h[1] - g[1], Cqd2, 1e-12);
  }
  EXPECT_EQ(p.actuator_limit[0], 150.0);
  EXPECT_EQ(p.actuator_limit[1], 15.0);
  EXPECT_NEAR(p.encoder_resolution[0], 2 * M_PI / 8192, 1e-18);
  const DryFriction<double>& shoulder = p.params.friction[0];
  const DryFriction<double>& elbow = p.params.friction[1];
  ASSERT_TRUE(shoulder.asymmetric && elbow.asymmetric);
  EXPECT_GT(shoulder.breakaway, shoulder.coulomb);  // a Stribeck dip
  EXPECT_LT(elbow.breakaway, elbow.coulomb);        // a rise from breakaway to Coulomb
  EXPECT_LT(elbow.negative.breakaway, elbow.negative.coulomb);
  // 10-40 % between the directions, as the overlay states.
  for (const DryFriction<double>* f : {&shoulder, &elbow}) {
    const double ratio = f->negative.coulomb / f->coulomb;
    EXPECT_GE(std::abs(ratio - 1), 0.1);
    EXPECT_LE(std::abs(ratio - 1), 0.4);
  }
  // Sliding just above 0 in each direction: the elbow's level rises towards Coulomb.
  EXPECT_NEAR(elbow.SlidingLevel(1, 1e-9), elbow.breakaway, 1e-6);
  EXPECT_NEAR(elbow.SlidingLevel(-1, 10.0), elbow.negative.coulomb, 1e-12);
}

// The PUMA 560 (configs/robots/puma560.*) against its standard Denavit-Hartenberg table
// (mdl_puma560.m, with the URDF's stated ASSUMED completions of links 1 and 3), computed here
// independently of the URDF: DH frames, centres of mass and Jacobians give
//   M = sum_k m_k Jv_k^T Jv_k + Jw_k^T R_k I_k R_k^T Jw_k,   g = -sum_k m_k Jv_k^T gravity.
TEST(UrdfPlant, Puma560IsItsDhTable) {
  const UrdfPlant p = LoadUrdfPlant(test::SourcePath("configs/robots/puma560.yaml"));
  const double d[6] = {0, 0, 0.15005, 0.4318, 0, 0}, a[6] = {0, 0.4318, 0.0203, 0, 0, 0};
  const double alpha[6] = {M_PI / 2, 0, -M_PI / 2, M_PI / 2, -M_PI / 2, 0};
  const double m[6] = {1.0, 17.4, 4.8, 0.82, 0.34, 0.09};
  const Eigen::Vector3d r[6] = {
      {0, 0, 0},    {-0.3638, 0.006, 0.2275}, {-0.0203, -0.0141, 0.070}, {0, 0.019, 0}, {0, 0, 0},
      {0, 0, 0.032}};
  const Eigen::Vector3d I[6] = {{0.18, 0.35, 0.18},       {0.13, 0.524, 0.539},
                                {0.0735, 0.086, 0.0125},  {1.8e-3, 1.3e-3, 1.8e-3},
                                {0.3e-3, 0.4e-3, 0.3e-3}, {0.15e-3, 0.15e-3, 0.04e-3}};
  const Eigen::Vector3d gravity(0, 0, -9.81);
  ASSERT_EQ(p.params.chain.dof(), 6);
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    double q[6];
    for (double& x : q) x = u(rng);
    // z_{i-1}, o_{i-1} (joint i's axis and a point on it), R_i, o_i: DH frames in the base.
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    Eigen::Vector3d z[6], pivot[6], com[6];
    Eigen::Matrix3d Rk[6];
    for (int i = 0; i < 6; ++i) {
      z[i] = R.col(2), pivot[i] = o;
      const Eigen::Matrix3d Rz = Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()).matrix();
      const Eigen::Matrix3d Rx = Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()).matrix();
      o = o + R * Rz * Eigen::Vector3d(a[i], 0, d[i]);
      R = R * Rz * Rx;
      Rk[i] = R, com[i] = o + R * r[i];
    }
    Eigen::Matrix<double, 6, 6> Mref = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gref = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<double, 3, 6> Jv = Eigen::Matrix<double, 3, 6>::Zero(), Jw = Jv;
      for (int j = 0; j <= k; ++j) Jv.col(j) = z[j].cross(com[k] - pivot[j]), Jw.col(j) = z[j];
      const Eigen::Matrix3d Iw = Rk[k] * I[k].asDiagonal() * Rk[k].transpose();
      Mref += m[k] * Jv.transpose() * Jv + Jw.transpose() * Iw * Jw;
      gref -= m[k] * Jv.transpose() * gravity;
    }
    double M[36], h[6], g[6];
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    DynamicsTermsInto(p.params.chain, q, zero, M, h, g);
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) EXPECT_NEAR(M[i * 6 + j], Mref(i, j), 1e-12) << i << "," << j;
      EXPECT_NEAR(g[i], gref[i], 1e-11) << i;
    }
  }
  // The overlay: joints 1-3 flexible with the rotors' N^2 Jm, the wrist rigid; the friction of the
  // toolbox referred to the link side (|G| Tc per direction, B G^2).
  EXPECT_EQ(p.coordinates,
            (std::vector<std::string>{"joint1", "joint2", "joint3", "joint1_motor", "joint2_motor",
                                      "joint3_motor", "joint4", "joint5", "joint6"}));
  const double G[6] = {62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686};
  const double Jm[6] = {200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6};
  const double B[6] = {1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6};
  const double Tc[6][2] = {{0.395, 0.435},     {0.126, 0.071},     {0.132, 0.105},
                           {11.2e-3, 16.9e-3}, {9.26e-3, 14.5e-3}, {3.96e-3, 10.5e-3}};
  for (int j = 0; j < 6; ++j) {
    SCOPED_TRACE(j);
    EXPECT_NEAR(p.params.drives[j].motor_inertia, G[j] * G[j] * Jm[j], 1e-12);
    EXPECT_EQ(p.params.drives[j].flexible, j < 3);
    const int c = p.params.ActuatedIndex(j);
    const double viscous =
        j < 3 ? p.params.drives[j].motor_viscous : p.params.drives[j].link_viscous;
    EXPECT_NEAR(viscous, B[j] * G[j] * G[j], 5e-4 * viscous);  // 4 digits
    EXPECT_NEAR(p.params.friction[c].coulomb, G[j] * Tc[j][0], 5e-4 * G[j] * Tc[j][0]);
    EXPECT_NEAR(p.params.friction[c].negative.coulomb, G[j] * Tc[j][1], 5e-4 * G[j] * Tc[j][1]);
    EXPECT_NEAR(p.encoder_resolution[c], 2 * M_PI / (1000 * G[j]),
                1e-6 * 2 * M_PI / (1000 * G[j]));  // 7 digits
  }
  // The two-mass modes the overlay states (29, 21, 34 Hz at the nominal pose qn).
  const double qn[6] = {0, M_PI / 4, M_PI, 0, M_PI / 4, 0};
  double Mn[36];
  MassMatrixInto(p.params.chain, qn, Mn);
  const double stated[3] = {29, 21, 34};
  for (int j = 0; j < 3; ++j) {
    const ChainJointDrive<double>& dr = p.params.drives[j];
    const double f =
        std::sqrt(dr.stiffness * (1 / Mn[j * 6 + j] + 1 / dr.motor_inertia)) / (2 * M_PI);
    EXPECT_NEAR(f, stated[j], 0.5) << j;
  }
}

TEST(UrdfPlant, OverlayOfTheTestChain) {
  // j2 and j4 flexible: q = (j2, j4 | j1, j2_motor, slide1, j4_motor, slide2, j6).
  const UrdfPlant p = LoadUrdfPlant(test::SourcePath("tests/data/robots/test_chain6.yaml"));
  EXPECT_EQ(p.coordinates, (std::vector<std::string>{"j2", "j4", "j1", "j2_motor", "slide1",
                                                     "j4_motor", "slide2", "j6"}));
  EXPECT_EQ(p.params.l(), 2);
  EXPECT_NEAR(p.params.drives[0].motor_inertia, 50.0 * 50.0 * 0.0001, 1e-15);  // N^2 J_m
  EXPECT_NEAR(p.params.drives[1].motor_inertia, 100.0 * 100.0 * 0.0002, 1e-15);
  EXPECT_EQ(p.params.drives[1].stiffness, 4000.0);
  EXPECT_NEAR(p.actuator_limit[1], 2.0 * 12.0, 1e-15);  // 2 A at 12 N m/A
  EXPECT_EQ(p.actuator_limit[0],
            0.0 + std::numeric_limits<double>::infinity());  // continuous: no effort
  EXPECT_EQ(p.actuator_limit[2], 200.0);                     // URDF effort of slide1, N
  EXPECT_NEAR(p.encoder_resolution[3], 2 * M_PI / (2048 * 100.0), 1e-18);  // motor counts / N
  EXPECT_EQ(p.encoder_resolution[4], 1e-6);
  EXPECT_EQ(p.params.friction[3].breakaway, 1.5);
  EXPECT_EQ(p.params.friction[0].breakaway, 0.3);  // breakaway defaults to coulomb
  // The spring acts between j2 and its motor: a twist of 1 mrad loads both with K * 1e-3.
  const int n = p.params.n();
  std::vector<double> q(n, 0.0), v(n, 0.0), tau(n, 0.0), M(n * n), F(n), F0(n);
  ChainPlantDynamicsInto(p.params, q.data(), v.data(), tau.data(), M.data(), F0.data());
  q[3] = 1e-3;
  ChainPlantDynamicsInto(p.params, q.data(), v.data(), tau.data(), M.data(), F.data());
  EXPECT_NEAR(F[0] - F0[0], 4000.0 * 1e-3, 1e-9);
  EXPECT_NEAR(F[3] - F0[3], -4000.0 * 1e-3, 1e-9);
  EXPECT_NEAR(M[3 * n + 3], 2.0, 1e-15);
  // The rigid j1 carries its reflected rotor inertia N^2 J_m = 0.25 kg m^2 on top of the chain's.
  std::vector<double> ql(6, 0.0), Mc(36);
  MassMatrixInto(p.params.chain, ql.data(), Mc.data());
  EXPECT_NEAR(M[2 * n + 2], Mc[0] + 0.25, 1e-14);
  EXPECT_NEAR(M[0 * n + 2], Mc[1], 1e-14);  // coupling of j1 (index 2) and j2 (index 0)
}

// ---- Every rule of the loader fires and names the file and the element ------------------------

// A valid 2-link URDF whose parts the tests replace.
const char* kGoodUrdf = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <joint name="a" type="revolute">
    <parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="b" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="l2">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
</robot>
)";

const char* kGoodOverlay = R"(urdf: robot.urdf
gravity: [0, 0, -9.81]
joints:
  a: {rigid: {}}
  b:
    flexible: {motor_inertia: 0.01, stiffness: 100}
)";

class LoaderRules : public test::TempFolderTest {
 protected:
  // The message of loading `overlay` with `urdf` (both written to the temp directory).
  std::string Error(const std::string& urdf, const std::string& overlay = kGoodOverlay) {
    Write("robot.urdf", urdf);
    const std::string path = Write("robot.yaml", overlay);
    return test::ErrorOf([&] { LoadUrdfPlant(path); });
  }
  static std::string Replace(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  }
  // Nothing but the two inputs is in the folder after a load that failed.
  void ExpectNothingWritten() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"robot.urdf", "robot.yaml"}));
  }
};

TEST_F(LoaderRules, TheGoodFilesLoad) {
  Write("robot.urdf", kGoodUrdf);
  const UrdfPlant p = LoadUrdfPlant(Write("robot.yaml", kGoodOverlay));
  EXPECT_EQ(p.params.n(), 3);
  EXPECT_EQ(p.actuator_limit[0], 5.0);  // URDF effort
}

// "<file>:<line>: <element>: ..." on one line.
void ExpectNames(const std::string& message, const std::string& file_and_line,
                 const std::string& element, const std::string& what) {
  EXPECT_NE(message.find(file_and_line), std::string::npos) << message;
  EXPECT_NE(message.find(element), std::string::npos) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST_F(LoaderRules, ClosedChain) {
  const std::string urdf = Replace(kGoodUrdf, "</robot>", R"(  <joint name="loop" type="fixed">
    <parent link="base"/><child link="l2"/>
  </joint>
</robot>)");
  ExpectNames(Error(urdf), "robot.urdf:20:", "joint 'loop'", "closed chain");
  ExpectNothingWritten();
}

TEST_F(LoaderRules, LoopWithoutRoot) {
  std::string urdf = Replace(kGoodUrdf, "<link name=\"base\"/>", "");
  urdf = Replace(urdf, "<parent link=\"base\"/>", "<parent link=\"l2\"/>");
  ExpectNames(Error(urdf), "robot.urdf:", "link 'l1'", "closed loop");
}

TEST_F(LoaderRules, Branching) {
  const std::string urdf = Replace(kGoodUrdf, "</robot>", R"(  <link name="finger"/>
  <joint name="grip" type="fixed">
    <parent link="l1"/><child link="finger"/>
  </joint>
</robot>)");
  ExpectNames(Error(urdf), "robot.urdf:21:", "joint 'grip'", "branches");
}

TEST_F(LoaderRules, FloatingBase) {
  const std::string urdf = Replace(kGoodUrdf, "type=\"revolute\"", "type=\"floating\"");
  ExpectNames(Error(urdf), "robot.urdf:4:", "joint 'a'", "floating base");
  ExpectNothingWritten();
}

TEST_F(LoaderRules, PlanarJointAndUnknownType) {
  ExpectNames(Error(Replace(kGoodUrdf, "type=\"continuous\"", "type=\"planar\"")),
              "robot.urdf:12:", "joint 'b'", "planar");
  ExpectNames(Error(Replace(kGoodUrdf, "type=\"continuous\"", "type=\"spherical\"")),
              "robot.urdf:12:", "joint 'b'", "unknown type 'spherical'");
}

TEST_F(LoaderRules, MissingInertial) {
  const std::string urdf = Replace(kGoodUrdf,
                                   R"(<link name="l2">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>)",
                                   "<link name=\"l2\"/>");
  ExpectNames(Error(urdf), "robot.urdf:17:", "link 'l2'", "no <inertial>");
}

TEST_F(LoaderRules, ZeroMass) {
  std::string urdf = kGoodUrdf;
  const auto at = urdf.rfind("<mass value=\"1\"/>");
  urdf.replace(at, 18, "<mass value=\"0\"/>");
  ExpectNames(Error(urdf), "robot.urdf:17:", "link 'l2'", "mass is 0 kg; it must be > 0");
  ExpectNothingWritten();
  urdf.replace(at, 18, "<mass value=\"-2\"/>");
  ExpectNames(Error(urdf), "robot.urdf:17:", "link 'l2'", "mass is -2 kg; it must be > 0");
}

// A link with mass but all of it on the joint's axis and no rotational inertia: joint b moves
// nothing (M singular). A rotor on a rigid joint b is inertia enough.
TEST_F(LoaderRules, JointThatMovesNoInertia) {
  std::string urdf = kGoodUrdf;
  const std::string l2 =
      R"(<mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>)";
  const auto at = urdf.rfind(l2);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, l2.size(),
               R"(<mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)");
  ExpectNames(Error(urdf), "robot.urdf:12:", "joint 'b'", "moves no inertia of its own");
  ExpectNothingWritten();
  const std::string rigid_b =
      Replace(kGoodOverlay, "    flexible: {motor_inertia: 0.01, stiffness: 100}",
              "    rigid: {motor_inertia: 0.01}");
  ExpectNames(
      Error(urdf, Replace(kGoodOverlay, "    flexible: {motor_inertia: 0.01, stiffness: 100}",
                          "    rigid: {}")),
      "robot.urdf:12:", "joint 'b'", "or the overlay a motor_inertia");
  Write("robot.urdf", urdf);
  const UrdfPlant p = LoadUrdfPlant(Write("robot.yaml", rigid_b));
  EXPECT_EQ(p.params.n(), 2);
}

TEST_F(LoaderRules, UnphysicalInertia) {
  const std::string urdf = Replace(kGoodUrdf, "izz=\"0.1\"", "izz=\"0.3\"");
  ExpectNames(Error(urdf), "robot.urdf:9:", "link 'l1'", "principal moments");
}

TEST_F(LoaderRules, MimicJoint) {
  const std::string urdf = Replace(kGoodUrdf, "<origin xyz=\"0.3 0 0\"/>",
                                   "<origin xyz=\"0.3 0 0\"/><mimic joint=\"a\"/>");
  ExpectNames(Error(urdf), "robot.urdf:12:", "joint 'b'", "mimic");
}

TEST_F(LoaderRules, RevoluteWithoutLimitAndInvertedLimits) {
  ExpectNames(Error(Replace(kGoodUrdf,
                            "<limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"1\"/>", "")),
              "robot.urdf:4:", "joint 'a'", "needs <limit");
  ExpectNames(Error(Replace(kGoodUrdf, "lower=\"-1\" upper=\"1\"", "lower=\"1\" upper=\"-1\"")),
              "robot.urdf:4:", "joint 'a'", "lower 1 > upper -1");
}

TEST_F(LoaderRules, UndefinedLinkAndTwoRoots) {
  ExpectNames(Error(Replace(kGoodUrdf, "<child link=\"l2\"/>", "<child link=\"l9\"/>")),
              "robot.urdf:12:", "joint 'b'", "child link 'l9' is not defined");
  const std::string urdf = Replace(kGoodUrdf, "</robot>", "  <link name=\"stray\"/>\n</robot>");
  ExpectNames(Error(urdf), "robot.urdf:20:", "link 'stray'", "not one connected chain");
}

TEST_F(LoaderRules, NotXml) {
  ExpectNames(Error("<robot name=\"x\">\n<link name=\"a\">\n</robot>\n"), "robot.urdf:", "",
              "not a readable XML file");
}

TEST_F(LoaderRules, OverlayJointTheUrdfLacks) {
  const std::string overlay = std::string(kGoodOverlay) + "  c: {rigid: {}}\n";
  ExpectNames(Error(kGoodUrdf, overlay), "robot.yaml:7:", "joints.c", "has no moving joint 'c'");
  ExpectNothingWritten();
}

TEST_F(LoaderRules, UrdfJointTheOverlayLacks) {
  const std::string overlay = Replace(kGoodOverlay, "  a: {rigid: {}}\n", "");
  ExpectNames(Error(kGoodUrdf, overlay), "robot.yaml:", "joints", "no entry for joint 'a'");
  EXPECT_NE(Error(kGoodUrdf, overlay).find("robot.urdf:4"), std::string::npos);
  ExpectNothingWritten();
}

TEST_F(LoaderRules, NonPositiveStiffnessAndMotorInertia) {
  ExpectNames(Error(kGoodUrdf, Replace(kGoodOverlay, "stiffness: 100", "stiffness: 0")),
              "robot.yaml:6:", "joints.b.flexible.stiffness", "expected a value > 0");
  ExpectNames(Error(kGoodUrdf, Replace(kGoodOverlay, "stiffness: 100", "stiffness: -3")),
              "robot.yaml:6:", "joints.b.flexible.stiffness", "got -3");
  ExpectNames(Error(kGoodUrdf, Replace(kGoodOverlay, "motor_inertia: 0.01", "motor_inertia: 0")),
              "robot.yaml:6:", "joints.b.flexible.motor_inertia", "expected a value > 0");
  ExpectNothingWritten();
}

TEST_F(LoaderRules, RigidOrFlexibleAndTheirKeys) {
  ExpectNames(Error(kGoodUrdf, Replace(kGoodOverlay, "a: {rigid: {}}", "a: {link: {viscous: 1}}")),
              "robot.yaml:4:", "joints.a", "exactly one of rigid");
  ExpectNames(Error(kGoodUrdf,
                    Replace(kGoodOverlay, "a: {rigid: {}}", "a: {rigid: {}, motor: {viscous: 1}}")),
              "robot.yaml:4:", "joints.a.motor", "a rigid joint has one coordinate");
  ExpectNames(
      Error(kGoodUrdf, Replace(kGoodOverlay, "a: {rigid: {}}", "a: {rigid: {stiffness: 3}}")),
      "robot.yaml:4:", "joints.a.rigid", "stiffness");
  ExpectNames(Error(kGoodUrdf, Replace(kGoodOverlay, "gravity", "gravty")), "robot.yaml:", "gravty",
              "");
}

TEST_F(LoaderRules, FrictionActuatorAndEncoder) {
  const std::string base =
      Replace(kGoodOverlay, "a: {rigid: {}}", "a: {rigid: {}, link: LINK, actuator: ACT}");
  auto with = [&](const std::string& link, const std::string& act) {
    return Error(kGoodUrdf, Replace(Replace(base, "LINK", link), "ACT", act));
  };
  ExpectNames(with("{friction: {coulomb: 0.5, breakaway: {positive: 0.2, negative: -0.1}}}", "{}"),
              "robot.yaml:4:", "joints.a.link.friction.breakaway",
              "breakaway (negative motion) is -0.1");
  ExpectNames(with("{friction: {coulomb: 0.5, stribeck_exponent: 0}}", "{}"),
              "robot.yaml:4:", "joints.a.link.friction.stribeck_exponent", "must be > 0");
  ExpectNames(with("{viscous: -1}", "{}"), "robot.yaml:4:", "joints.a.link.viscous", ">= 0");
  ExpectNames(with("{}", "{limit: 2, unit: A}"), "robot.yaml:4:", "joints.a.actuator",
              "force_per_amp");
  ExpectNames(with("{}", "{limit: 2, unit: kN}"), "robot.yaml:4:", "joints.a.actuator.unit",
              "expected 'N m' or 'A'");
  ExpectNames(with("{}", "{limit: 0}"), "robot.yaml:4:", "joints.a.actuator.limit", "> 0");
  ExpectNames(with("{counts_per_rev: -5}", "{}"), "robot.yaml:4:", "joints.a.link.counts_per_rev",
              ">= 0");
}

TEST_F(LoaderRules, InertialOverrideReplacesTheLinksValuesUnderThePayload) {
  // joints.b.inertial replaces l2's mass, centre and inertia (the URDF: 1 kg at the origin,
  // 0.1 kg m^2 on the diagonal); the payload adds on top: the body is their sum.
  Write("robot.urdf", kGoodUrdf);
  const std::string overlay =
      Replace(kGoodOverlay, "    flexible: {motor_inertia: 0.01, stiffness: 100}",
              "    flexible: {motor_inertia: 0.01, stiffness: 100}\n"
              "    inertial: {mass: 2.5, com: [0.1, 0.0, 0.0], inertia: {ixx: 0.02, iyy: 0.03, "
              "izz: 0.04, ixy: 0.001}}") +
      "payload: {mass: 0.5, com: [0.3, 0.0, 0.0]}\n";
  const UrdfPlant p = LoadUrdfPlant(Write("robot.yaml", overlay));
  const ChainBody<double>& b = p.params.chain.bodies[1];
  EXPECT_DOUBLE_EQ(b.mass, 3.0);
  EXPECT_NEAR(b.com[0], (2.5 * 0.1 + 0.5 * 0.3) / 3.0, 1e-15);
  // iyy about the joint's frame: 0.03 + 2.5 * 0.1^2 + 0.5 * 0.3^2 (parallel axes).
  const double iyy_origin = b.inertia(1, 1) + b.mass * b.com[0] * b.com[0];
  EXPECT_NEAR(iyy_origin, 0.03 + 2.5 * 0.01 + 0.5 * 0.09, 1e-15);
  EXPECT_NEAR(b.inertia(0, 1), 0.001, 1e-15);
  EXPECT_NEAR(b.inertia(1, 0), 0.001, 1e-15);
  EXPECT_DOUBLE_EQ(p.params.chain.bodies[0].mass, 1.0);  // joint a's link: the URDF's
  // Only the mass: the URDF's centre and inertia stay.
  const UrdfPlant m =
      LoadUrdfPlant(Write("robot.yaml", Replace(kGoodOverlay, "a: {rigid: {}}",
                                                "a: {rigid: {}, inertial: {mass: 4}}")));
  EXPECT_EQ(m.params.chain.bodies[0].mass, 4.0);
  EXPECT_EQ(m.params.chain.bodies[0].inertia, Eigen::Matrix3d::Identity() * 0.1);
}

TEST_F(LoaderRules, InertialOverrideRules) {
  auto with = [&](const std::string& inertial) {
    return Error(kGoodUrdf, Replace(kGoodOverlay, "a: {rigid: {}}",
                                    "a: {rigid: {}, inertial: " + inertial + "}"));
  };
  ExpectNames(with("{mass: 0}"), "robot.yaml:4:", "joints.a.inertial.mass",
              "expected a value > 0 (kg)");
  ExpectNames(with("{mass: -2}"), "robot.yaml:4:", "joints.a.inertial.mass", "got -2");
  ExpectNames(with("{com: [0, 0]}"), "robot.yaml:4:", "joints.a.inertial.com", "3");
  ExpectNames(with("{volume: 1}"), "robot.yaml:4:", "joints.a.inertial", "volume");
  ExpectNames(with("{}"), "robot.yaml:4:", "joints.a.inertial", "at least one");
  ExpectNames(with("{inertia: {ixx: 0.1, iyy: 0.1}}"), "robot.yaml:4:", "joints.a.inertial.inertia",
              "izz");
  // Positive definite, and each principal moment at most the sum of the other two.
  ExpectNames(with("{inertia: {ixx: 0.1, iyy: 0.1, izz: 0}}"),
              "robot.yaml:4:", "joints.a.inertial.inertia", "each must be > 0");
  ExpectNames(with("{inertia: {ixx: 0.1, iyy: 0.1, izz: 0.3}}"),
              "robot.yaml:4:", "joints.a.inertial.inertia", "at most the sum of the other two");
  ExpectNames(with("{inertia: {ixx: 0.1, iyy: 0.1, izz: 0.1, ixy: 0.2}}"),
              "robot.yaml:4:", "joints.a.inertial.inertia", "principal moments (-0.1");
  ExpectNothingWritten();
}

TEST_F(LoaderRules, MissingUrdfFile) {
  const std::string path = Write("robot.yaml", Replace(kGoodOverlay, "robot.urdf", "nowhere.urdf"));
  ExpectNames(test::ErrorOf([&] { LoadUrdfPlant(path); }), "robot.yaml:1:", "urdf", "no such file");
}

}  // namespace
}  // namespace pbtune
