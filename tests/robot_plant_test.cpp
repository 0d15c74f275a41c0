// URDF plants as Plants (io/robot_plant.hpp, the chain family of model/plant.hpp): the shipped
// 2DSFJ overlay against the quanser_2dsfj family (dynamics, the mass solve with every stick
// pattern, whole simulations of the paper's configs), the damping matrix holding every viscous
// term, the dense mass solve against a reference, Jets through the family, the equilibria and
// static inputs with gravity, the rules of Plant::Validate for the chain, the provenance hash and
// the CLI on overlays.
#include "pbtune/io/robot_plant.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include "pbtune/io/config.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/io/identify_config.hpp"
#include "pbtune/model/equilibrium.hpp"
#include "pbtune/sim/simulator.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;

std::string Overlay() { return test::SourcePath("configs/robots/quanser_2dsfj.yaml"); }
std::string FamilyFile() { return test::SourcePath("configs/plants/quanser_2dsfj.yaml"); }

Vec Random(int n, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

double MaxAbs(const Vec& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// The overlay of the 2DSFJ's URDF with the given joint entries and gravity (a temporary copy).
std::string WriteOverlay(const test::TempFolder& dir, const std::string& gravity,
                         const std::string& joints) {
  const std::string urdf = test::SourcePath("configs/robots/quanser_2dsfj.urdf");
  return dir.Write("robot.yaml", "name: test arm\nurdf: " + urdf + "\ngravity: " + gravity +
                                     "\njoints:\n" + joints);
}

TEST(RobotPlant, Quanser2DsfjOverlayIsTheFamily) {
  const Plant chain = LoadPlantFile(Overlay());
  const Plant family = LoadPlantFile(FamilyFile());
  ASSERT_EQ(chain.params.family, PlantFamily::kChain);
  ASSERT_EQ(chain.n(), 4);
  ASSERT_EQ(chain.m(), 2);
  EXPECT_EQ(chain.coordinates,
            (std::vector<std::string>{"joint1", "joint2", "joint1_motor", "joint2_motor"}));
  EXPECT_EQ(chain.name, "Quanser 2-DoF serial flexible joint (URDF)");
  EXPECT_TRUE(chain.uncertainty.empty());
  EXPECT_EQ(chain.params.damping, family.params.damping);  // every viscous term is in D
  EXPECT_EQ(chain.actuator.limit, family.actuator.limit);
  EXPECT_EQ(chain.actuator.force_per_amp, family.actuator.force_per_amp);
  EXPECT_FALSE(chain.actuator.force_per_amp_given);
  EXPECT_EQ(chain.encoder.resolution, family.encoder.resolution);
  for (int i = 0; i < 4; ++i) {
    const DryFriction<double>&a = chain.params.friction[i], &b = family.params.friction[i];
    EXPECT_EQ(a.coulomb, b.coulomb);
    EXPECT_EQ(a.breakaway, b.breakaway);
    EXPECT_EQ(a.stribeck_velocity, b.stribeck_velocity);
  }
  EXPECT_STREQ(chain.PositionUnit(), "rad");
  EXPECT_STREQ(chain.ForceUnit(), "N m");
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec q = Random(4, rng, 3.0), v = Random(4, rng, 2.0), tau = Random(4, rng, 1.0);
    const Mat Mc = MassMatrix(chain.params, q), Mf = MassMatrix(family.params, q);
    EXPECT_LE((Mc - Mf).cwiseAbs().maxCoeff(), 1e-12);
    const Vec Fc = NetForce(chain.params, q, v, tau), Ff = NetForce(family.params, q, v, tau);
    EXPECT_LE(MaxAbs(Fc - Ff), 1e-12 * (1.0 + MaxAbs(Ff)));
    EXPECT_NEAR(Energy(chain.params, q, v), Energy(family.params, q, v), 1e-12);
    // The dense solve with every pattern of held coordinates against the family's closed form.
    for (int pattern = 0; pattern < 16; ++pattern) {
      bool stuck[4];
      for (int i = 0; i < 4; ++i) stuck[i] = (pattern >> i) & 1;
      double ac[4], af[4], sc[4] = {}, sf[4] = {};
      SolveMass<double>(chain.params, Mc.data(), Fc.data(), stuck, ac, sc);
      SolveMass<double>(family.params, Mf.data(), Ff.data(), stuck, af, sf);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(ac[i], af[i], 1e-10 * (1.0 + std::abs(af[i])));
        if (stuck[i]) { EXPECT_NEAR(sc[i], sf[i], 1e-12 * (1.0 + std::abs(sf[i]))); }
      }
    }
  }
  // No gravity in the plane of motion: the target's equilibrium is the family's, exactly.
  const Vec target = test::V2(1.0, -1.0);
  EXPECT_EQ(chain.Equilibrium(target), family.Equilibrium(target));
}

TEST(RobotPlant, DampingMatrixHoldsEveryViscousTerm) {
  const test::TempFolder dir;
  const std::string overlay = WriteOverlay(
      dir, "[0.0, -9.81, 0.0]",
      "  joint1:\n    flexible: {motor_inertia: 0.04, stiffness: 9.0, damping: 0.7}\n"
      "    link: {viscous: 0.2}\n    motor: {viscous: 0.3}\n"
      "  joint2:\n    rigid: {motor_inertia: 0.001, gear_ratio: 3}\n    link: {viscous: 0.05}\n");
  const UrdfPlant urdf = LoadUrdfPlant(overlay);
  const Plant plant = LoadPlantFile(overlay);
  ASSERT_EQ(plant.n(), 3);
  ASSERT_EQ(plant.m(), 2);
  // q = (joint1, joint1_motor, joint2): D_ll = d_l + d_s, D_mm = d_m + d_s, D_lm = -d_s.
  Mat D = Mat::Zero(3, 3);
  D << 0.9, -0.7, 0.0, -0.7, 1.0, 0.0, 0.0, 0.0, 0.05;
  EXPECT_LE((plant.params.damping - D).cwiseAbs().maxCoeff(), 1e-15);
  for (const auto& d : plant.params.chain.drives) {
    EXPECT_EQ(d.link_viscous + d.motor_viscous + d.spring_damping, 0.0);
  }
  std::mt19937 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec q = Random(3, rng, 3.0), v = Random(3, rng, 2.0), tau = Random(3, rng, 1.0);
    double M[9], F[9];
    ChainPlantDynamicsInto(urdf.params, q.data(), v.data(), tau.data(), M, F);
    const Vec Fp = NetForce(plant.params, q, v, tau);
    const Mat Mp = MassMatrix(plant.params, q);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(Fp[i], F[i], 1e-12 * (1.0 + std::abs(F[i])));
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(Mp(i, j), M[i * 3 + j], 1e-14);
    }
    EXPECT_NEAR(Energy(plant.params, q, v), ChainPlantEnergy(urdf.params, q.data(), v.data()),
                1e-12);
  }
}

TEST(RobotPlant, DenseMassSolveIsTheReducedSystemsSolution) {
  std::mt19937 rng(3);
  for (int n : {1, 2, 5, 12}) {
    for (int trial = 0; trial < 40; ++trial) {
      Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
      const Eigen::MatrixXd M = A * A.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
      const Eigen::VectorXd F = Eigen::VectorXd::Random(n);
      bool stuck[kMaxDof];
      std::vector<int> free;
      for (int i = 0; i < n; ++i) {
        stuck[i] = rng() % 3 == 0;
        if (!stuck[i]) free.push_back(i);
      }
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Mr = M;
      double a[kMaxDof], stick[kMaxDof];
      SolveChainMass(n, Mr.data(), F.data(), stuck, a, stick);
      const int nf = static_cast<int>(free.size());
      Eigen::MatrixXd Mff(nf, nf);
      Eigen::VectorXd Ff(nf);
      for (int i = 0; i < nf; ++i) {
        Ff[i] = F[free[i]];
        for (int j = 0; j < nf; ++j) Mff(i, j) = M(free[i], free[j]);
      }
      const Eigen::VectorXd af = nf ? Eigen::VectorXd(Mff.llt().solve(Ff)) : Eigen::VectorXd();
      Eigen::VectorXd full = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < nf; ++i) full[free[i]] = af[i];
      const Eigen::VectorXd held = F - M * full;
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(a[i], full[i], 1e-10 * (1.0 + std::abs(full[i])));
        if (stuck[i]) { EXPECT_NEAR(stick[i], held[i], 1e-10 * (1.0 + std::abs(held[i]))); }
      }
    }
  }
}

TEST(RobotPlant, JetsFlowThroughTheChainFamily) {
  const test::TempFolder dir;
  const Plant plant = LoadPlantFile(
      WriteOverlay(dir, "[0.0, -9.81, 0.0]",
                   "  joint1: {flexible: {motor_inertia: 0.04, stiffness: 9.0, damping: 0.1}}\n"
                   "  joint2: {rigid: {motor_inertia: 0.001}}\n"));
  using J = ceres::Jet<double, 1>;
  const PlantParams<J> pj = plant.params.Cast<J>();
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec q = Random(3, rng, 2.0), v = Random(3, rng, 1.0), tau = Random(3, rng, 1.0);
    for (int k = 0; k < 3; ++k) {
      VecN<J> qj(3), vj(3), tj(3);
      for (int i = 0; i < 3; ++i) qj[i] = J(q[i]), vj[i] = J(v[i]), tj[i] = J(tau[i]);
      qj[k].v[0] = 1.0;
      const VecN<J> a = ForwardDynamics(pj, qj, vj, tj);
      const double h = 1e-6;
      Vec qp = q, qm = q;
      qp[k] += h, qm[k] -= h;
      const Vec fd =
          (ForwardDynamics(plant.params, qp, v, tau) - ForwardDynamics(plant.params, qm, v, tau)) /
          (2.0 * h);
      const Vec a0 = ForwardDynamics(plant.params, q, v, tau);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(a[i].a, a0[i], 1e-14 * (1.0 + std::abs(a0[i])));
        EXPECT_NEAR(a[i].v[0], fd[i], 1e-6 * (1.0 + std::abs(fd[i])));
      }
    }
  }
}

TEST(RobotPlant, EquilibriaAndStaticInputsWithGravity) {
  const test::TempFolder dir;
  // A vertical arm: gravity in the plane of the joints' motion (the URDF's joints turn about z).
  const Plant flexible = LoadPlantFile(
      WriteOverlay(dir, "[0.0, -9.81, 0.0]",
                   "  joint1: {flexible: {motor_inertia: 0.04, stiffness: 30.0}}\n"
                   "  joint2: {flexible: {motor_inertia: 0.007, stiffness: 20.0}}\n"));
  const test::TempFolder dir2;
  const Plant rigid = LoadPlantFile(
      WriteOverlay(dir2, "[0.0, -9.81, 0.0]",
                   "  joint1: {rigid: {}}\n  joint2: {rigid: {motor_inertia: 0.01}}\n"));
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    const Vec ql = Random(2, rng, 1.5);
    double g[2];
    GravityInto(flexible.params.chain.chain, ql.data(), g);
    ASSERT_GT(std::abs(g[0]) + std::abs(g[1]), 1e-3) << "gravity loads the links";
    // Flexible: theta* = q_l* + g / K, u* = g(q_l*), the links' rows balanced.
    const Vec q = EquilibriumFromLinks(flexible, ql);
    EXPECT_NEAR(q[0], ql[0], 0.0);
    EXPECT_NEAR(q[1], ql[1], 0.0);
    EXPECT_NEAR(q[2], ql[0] + g[0] / 30.0, 1e-15);
    EXPECT_NEAR(q[3], ql[1] + g[1] / 20.0, 1e-15);
    const Vec u = StaticInput(flexible, q);
    EXPECT_NEAR(u[0], g[0], 1e-12);
    EXPECT_NEAR(u[1], g[1], 1e-12);
    Vec Gu = Vec::Zero(4);
    Gu.tail(2) = u;
    EXPECT_LE(MaxAbs(NetForce(flexible.params, q, Vec(Vec::Zero(4)), Gu)), 1e-12) << "at rest";
    // Plant::Equilibrium from the motors' targets finds the same links (Newton).
    const Vec back = flexible.Equilibrium(q.tail(2));
    EXPECT_LE(MaxAbs(back - q), 1e-11);
    // Rigid: the links are actuated, u* = g(q*) with the rigid arm's gravity.
    const Vec qr = EquilibriumFromLinks(rigid, ql);
    EXPECT_EQ(qr, ql);
    EXPECT_EQ(rigid.Equilibrium(ql), ql);
    const Vec ur = StaticInput(rigid, qr);
    EXPECT_LE(MaxAbs(NetForce(rigid.params, qr, Vec(Vec::Zero(2)), ur)), 1e-12);
    EXPECT_NEAR(ur[0], g[0], 1e-12);
    EXPECT_NEAR(ur[1], g[1], 1e-12);
  }
  EXPECT_NE(test::ErrorOf([&] { EquilibriumFromLinks(rigid, Vec::Zero(3)); }).find("3 entries"),
            std::string::npos);
  // The other families: theta* = q_l*, no static input on the 2DSFJ, -load_force on an axis.
  const Plant family = LoadPlantFile(FamilyFile());
  EXPECT_EQ(MaxAbs(StaticInput(family, EquilibriumFromLinks(family, test::V2(0.3, -0.2)))), 0.0);
  Plant axis = MakeSingleAxis(JointKind::kRevolute, 1.0, 0.0);
  axis.params.load_force = -2.5;
  EXPECT_EQ(StaticInput(axis, test::V1(0.4))[0], 2.5);
}

TEST(RobotPlant, ValidateRulesOfTheChain) {
  const Plant good = LoadPlantFile(Overlay());
  auto key = [&](const std::function<void(Plant&)>& edit) {
    Plant p = good;
    edit(p);
    return test::KeyOf([&] { p.Validate(); });
  };
  EXPECT_EQ(key([](Plant& p) { p.params.chain.drives[1].stiffness = 0.0; }),
            "joints.joint2.flexible.stiffness[-1]");
  EXPECT_EQ(key([](Plant& p) { p.params.chain.drives[0].motor_inertia = -1.0; }),
            "joints.joint1.flexible.motor_inertia[-1]");
  EXPECT_EQ(key([](Plant& p) { p.params.chain.drives[0].link_viscous = 0.1; }),
            "joints.joint1[-1]");
  EXPECT_EQ(key([](Plant& p) { p.params.chain.chain.bodies[1].mass = 0.0; }), "joints.joint2[-1]");
  EXPECT_EQ(key([](Plant& p) { p.params.chain.chain.bodies[1].type = ChainJointType::kPrismatic; }),
            "joints.joint2[-1]");
  EXPECT_EQ(key([](Plant& p) { p.params.chain.chain.gravity[2] = NAN; }), "gravity[-1]");
  EXPECT_EQ(key([](Plant& p) { p.params.damping(0, 2) = p.params.damping(2, 0) = 1.0; }),
            "damping[-1]");
  EXPECT_EQ(key([](Plant& p) {
              for (int k = 0; k < 5; ++k) {
                p.params.chain.chain.bodies.push_back(p.params.chain.chain.bodies[1]);
                p.params.chain.drives.push_back(p.params.chain.drives[1]);
              }
            }),
            "joints[-1]");  // 7 flexible joints: 14 coordinates
  // The messages name the joint and the rule; at the overlay, its file.
  Plant p = good;
  p.params.chain.chain.bodies[1].type = ChainJointType::kPrismatic;
  EXPECT_NE(test::ErrorOf([&] { p.Validate(); }).find("all revolute or all prismatic"),
            std::string::npos);
  const std::string mixed = test::SourcePath("tests/data/robots/test_chain6.yaml");
  const std::string msg = test::ErrorOf([&] { LoadPlantFile(mixed); });
  EXPECT_EQ(msg.rfind(mixed + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find("joint slide1 is prismatic"), std::string::npos) << msg;
}

TEST(RobotPlant, APayloadIsAPointMassOnTheLastLink) {
  // The Pelican with 1.5 kg at its tip (0.26 m along the elbow link's -z): against the shipped
  // Pelican, gravity's torques grow by m g (l1 sin q1 + l2 sin(q1 + q2), l2 sin(q1 + q2)) and
  // M by m times the squared distances of the tip from the joint axes (both axes y).
  const Plant with = LoadPlantFile(test::SourcePath("configs/identify/pelican_payload.yaml"));
  const Plant without = LoadPlantFile(test::SourcePath("configs/robots/pelican_2dof.yaml"));
  EXPECT_EQ(with.params.chain.payload_mass, 1.5);
  EXPECT_NEAR(with.params.chain.chain.bodies.back().mass, 2.0458 + 1.5, 1e-12);
  const double m = 1.5, g = 9.81, l1 = 0.26, l2 = 0.26;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int k = 0; k < 5; ++k) {
    const double q1 = angle(rng), q2 = angle(rng);
    const Vec q = (Vec(2) << q1, q2).finished();
    const Vec dg = PotentialGradient(with.params, q) - PotentialGradient(without.params, q);
    EXPECT_NEAR(dg[0], m * g * (l1 * std::sin(q1) + l2 * std::sin(q1 + q2)), 1e-10);
    EXPECT_NEAR(dg[1], m * g * l2 * std::sin(q1 + q2), 1e-10);
    const Mat dM = MassMatrix(with.params, q) - MassMatrix(without.params, q);
    const double d1 = l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * std::cos(q2);  // tip to shoulder axis^2
    EXPECT_NEAR(dM(0, 0), m * d1, 1e-10);
    EXPECT_NEAR(dM(1, 1), m * l2 * l2, 1e-10);
    EXPECT_NEAR(dM(0, 1), m * (l2 * l2 + l1 * l2 * std::cos(q2)), 1e-10);
  }
  // Its rules, each naming the key.
  const test::TempFolder dir;
  const std::string overlay =
      test::ReadFile(test::SourcePath("configs/identify/pelican_payload.yaml"));
  const std::string from = "payload: {mass: 1.5, com: [0.0, 0.0, -0.26]}";
  ASSERT_NE(overlay.find(from), std::string::npos);
  dir.Write("pelican_2dof.urdf",
            test::ReadFile(test::SourcePath("configs/robots/pelican_2dof.urdf")));
  const std::pair<const char*, const char*> bad[] = {
      {"payload: {mass: 0.0, com: [0.0, 0.0, -0.26]}", "mass"},
      {"payload: {mass: 1.5, com: [0.0, -0.26]}", "com"},
      {"payload: {mass: 1.5, com: [0.0, 0.0, -0.26], inertia: 1.0}", "inertia"},
  };
  for (const auto& [entry, key] : bad) {
    SCOPED_TRACE(entry);
    std::string text = overlay;
    text.replace(text.find(from), from.size(), entry);
    text = std::regex_replace(text, std::regex("urdf: ../robots/pelican_2dof.urdf"),
                              "urdf: pelican_2dof.urdf");
    const std::string path = dir.Write("payload.yaml", text);
    const std::string msg = test::ErrorOf([&] { LoadPlantFile(path); });
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
  }
}

TEST(RobotPlant, ProvenanceHashCoversTheUrdf) {
  const std::string urdf = test::SourcePath("configs/robots/quanser_2dsfj.urdf");
  EXPECT_EQ(PlantFiles(Overlay()), (std::vector<std::string>{Overlay(), urdf}));
  EXPECT_EQ(PlantSha256(Overlay()), Sha256OfFiles({Overlay(), urdf}));
  EXPECT_NE(PlantSha256(Overlay()), Sha256OfFile(Overlay()));
  EXPECT_EQ(PlantSha256(FamilyFile()), Sha256OfFile(FamilyFile()));
  // SHA-256 of "abc" (FIPS 180-2, appendix B.1), split over two files.
  const test::TempFolder dir;
  EXPECT_EQ(Sha256OfFiles({dir.Write("a", "a"), dir.Write("bc", "bc")}),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // An edit of the URDF alone changes the plant's hash.
  const std::string copy = dir.Write("arm.urdf", test::ReadFile(urdf));
  const std::string overlay = dir.Write(
      "arm.yaml", std::regex_replace(test::ReadFile(Overlay()),
                                     std::regex("urdf: quanser_2dsfj.urdf"), "urdf: arm.urdf"));
  const std::string before = PlantSha256(overlay);
  dir.Write("arm.urdf", test::ReadFile(urdf) + "\n");
  EXPECT_NE(PlantSha256(overlay), before);
  EXPECT_EQ(PlantFiles(overlay)[1], copy);
}

TEST(RobotPlant, IdentifyTakesAUrdfPlantAtTheConfigsPlantKeyWithItsCoordinates) {
  // The 2DSFJ's identify config with the overlay as plant: its coordinates are the overlay's
  // (joint1_motor, ...), so the family's names are an error naming the key; renamed, it loads.
  const test::TempFolder dir;
  std::string text =
      test::ReadFile(test::SourcePath("configs/identify/quanser_2dsfj_motor_friction.yaml"));
  const std::string from = "plant: ../plants/quanser_2dsfj.yaml";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "plant: " + Overlay());
  const std::string config = dir.Write("identify.yaml", text);
  const std::string msg = test::ErrorOf([&] { LoadIdentifyConfig(config); });
  EXPECT_EQ(msg.rfind(config + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find("motor1"), std::string::npos) << msg;
  for (const auto& [family, chain] :
       {std::pair<std::string, std::string>{"motor1:", "joint1_motor:"},
        {"motor2:", "joint2_motor:"},
        {"link1:", "joint1:"},
        {"link2:", "joint2:"}}) {
    text = std::regex_replace(text, std::regex(family), chain);
  }
  const IdentifySetup setup = LoadIdentifyConfig(dir.Write("identify.yaml", text));
  ASSERT_EQ(setup.config.plant.params.family, PlantFamily::kChain);
  ASSERT_EQ(setup.config.free.size(), 6u);
  EXPECT_EQ(setup.config.plant.ParameterName(setup.config.free[0].id), "joint1_motor.coulomb");
  EXPECT_EQ(setup.config.free[0].initial, 0.004);  // the overlay's level, N m
}

// A paper config with the 2DSFJ overlay in place of the family's plant file (the plant entry's
// other keys kept).
std::string SwapPlant(const test::TempFolder& dir, const std::string& name) {
  std::string text = test::ReadFile(test::SourcePath("configs/paper/" + name + ".yaml"));
  const std::string from = "../plants/quanser_2dsfj.yaml";
  text.replace(text.find(from), from.size(), Overlay());
  return dir.Write(name + ".yaml", text);
}

TEST(RobotPlant, PaperConfigsSimulateAsWithTheFamily) {
  const test::TempFolder dir;
  double worst = 0.0;
  for (const char* name : {"exp1_red", "exp1_blue_ideal", "exp2_pid", "exp2_satlag"}) {
    SCOPED_TRACE(name);
    const SimulateConfig family =
        LoadSimulateConfig(test::SourcePath(std::string("configs/paper/") + name + ".yaml"));
    const SimulateConfig chain = LoadSimulateConfig(SwapPlant(dir, name));
    ASSERT_EQ(chain.plant.params.family, PlantFamily::kChain);
    for (std::size_t k = 0; k < family.scenarios.size(); ++k) {
      const SimResult a =
          Simulate(family.plant, family.controller, family.scenarios[k], family.options);
      const SimResult b =
          Simulate(chain.plant, chain.controller, chain.scenarios[k], chain.options);
      ASSERT_TRUE(a.summary.usable());
      ASSERT_TRUE(b.summary.usable());
      ASSERT_EQ(a.trajectory.q.size(), b.trajectory.q.size());
      double diff = 0.0;
      for (std::size_t i = 0; i < a.trajectory.q.size(); ++i) {
        diff = std::max(diff, std::abs(a.trajectory.q[i] - b.trajectory.q[i]));
      }
      EXPECT_LE(diff, 1e-9) << family.scenarios[k].name;
      worst = std::max(worst, diff);
    }
  }
  RecordProperty("max_position_difference_rad", std::to_string(worst));
  std::printf("largest position difference, family vs overlay: %.3g rad\n", worst);
}

class RobotCli : public test::TempFolderTest {
 protected:
  test::CliRun Pbtune(const std::string& args) { return test::RunPbtune(args, dir_); }
};

TEST_F(RobotCli, SimulateAndVerifyAnOverlayPlant) {
  const std::string cfg = SwapPlant(folder_, "exp1_red");
  test::CliRun r = Pbtune("simulate " + cfg + " -o " + Path("t.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(Overlay()), std::string::npos) << r.out;
  std::ifstream csv(Path("t.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t[s],q_joint1[rad],q_joint2[rad],q_joint1_motor[rad],", 0), 0u) << header;
  // verify gives the family's verdicts check by check (the same checks pass and fail on the same
  // dynamics): both axes turn about gravity, so the chain's bound on gravity's stiffness is 0
  // (model/gravity_bound.hpp), V is the springs' energy, and C3 and the lag's input regime rest
  // on a convex V as the family's do.
  r = Pbtune("verify " + cfg + " --json " + Path("v.json"));
  const test::CliRun f = Pbtune("verify " + test::SourcePath("configs/paper/exp1_red.yaml") +
                                " --json " + Path("f.json"));
  EXPECT_EQ(r.status, f.status) << r.out << r.err;
  EXPECT_LE(r.status, 1) << r.err;
  const nlohmann::json chain = nlohmann::json::parse(test::ReadFile(Path("v.json")));
  const nlohmann::json family = nlohmann::json::parse(test::ReadFile(Path("f.json")));
  ASSERT_EQ(chain["checks"].size(), family["checks"].size());
  int c3 = 0;
  for (std::size_t i = 0; i < chain["checks"].size(); ++i) {
    const nlohmann::json &a = chain["checks"][i], &b = family["checks"][i];
    ASSERT_EQ(a["id"], b["id"]) << i;
    const std::string id = a["id"];
    EXPECT_EQ(a["status"], b["status"]) << id << ": " << a["note"];
    if (id == "C3") {
      ++c3;
      EXPECT_EQ(a["status"], "PASS") << a["note"];
    }
  }
  EXPECT_GE(c3, 1);
  EXPECT_NE(r.out.find("gravity stiffness k_g_bar = 0 N m/rad"), std::string::npos) << r.out;
}

TEST_F(RobotCli, BrokenUrdfExitsTwoNamingTheUrdfAndItsLine) {
  std::string urdf = test::ReadFile(test::SourcePath("configs/robots/quanser_2dsfj.urdf"));
  const std::size_t at = urdf.find("<inertial>");
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, 10, "<inertial");  // not XML any more
  const std::string broken = Write("arm.urdf", urdf);
  int line = 1 + static_cast<int>(std::count(urdf.begin(), urdf.begin() + at, '\n'));
  std::string overlay = test::ReadFile(Overlay());
  overlay.replace(overlay.find("urdf: quanser_2dsfj.urdf"), 24, "urdf: arm.urdf");
  Write("arm.yaml", overlay);
  std::string cfg = test::ReadFile(test::SourcePath("configs/paper/exp1_red.yaml"));
  cfg.replace(cfg.find("../plants/quanser_2dsfj.yaml"), 28, "arm.yaml");
  const std::string config = Write("sim.yaml", cfg);
  const test::CliRun r = Pbtune("simulate " + config + " -o " + Path("t.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("pbtune: " + broken + ":", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("not a readable XML file"), std::string::npos) << r.err;
  // tinyxml2 reports the line where the element it could not close ends or the next one starts.
  const int reported = std::atoi(r.err.substr(("pbtune: " + broken + ":").size()).c_str());
  EXPECT_GE(reported, line) << r.err;
  EXPECT_LE(reported, line + 1) << r.err;
  EXPECT_FALSE(fs::exists(Path("t.csv")));
}

}  // namespace
}  // namespace pbtune
