// The chain's double kernel (model/chain_kernel.hpp) against the templated definitions it
// replaces on the simulator's path: M, C qd + g and g against DynamicsTermsInto, the energy
// against the kinetic energy and GravityPotential, and the plant's accelerations and holding
// forces against DynamicsInto followed by SolveMass, on random states and random sets of stuck
// coordinates of every shipped URDF (its comparison with orocos-kdl is in urdf_plant_test.cpp).
#include "pbtune/model/chain_kernel.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "pbtune/io/robot_plant.hpp"
#include "pbtune/io/urdf_plant.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Files(const char* extension) {
  std::vector<std::string> out;
  for (const char* dir : {"configs/robots", "tests/data/robots"}) {
    for (const auto& e : fs::directory_iterator(test::SourcePath(dir))) {
      if (e.path().extension() == extension) out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

double Tol(double x) { return 1e-12 * (1.0 + std::abs(x)); }

TEST(ChainKernel, TermsAndEnergyEqualTheTemplatedPath) {
  const std::vector<std::string> files = Files(".urdf");
  ASSERT_GE(files.size(), 4u);  // the 2DSFJ, the Pelican, the PUMA 560, the test chain
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    SerialChain<double> chain = LoadUrdfChain(file).chain;
    chain.gravity = Eigen::Vector3d(0.4, -1.1, -9.81);  // along no axis of the chain
    const ChainKernel kernel(chain);
    const int n = chain.dof();
    ASSERT_EQ(kernel.dof(), n);
    for (int trial = 0; trial < 50; ++trial) {
      double q[kMaxChainDof], v[kMaxChainDof];
      for (int i = 0; i < n; ++i) {
        q[i] = (chain.bodies[i].type == ChainJointType::kPrismatic ? 0.2 : 3.0) * u(rng);
        v[i] = 2.0 * u(rng);
      }
      double M[kMaxChainDof * kMaxChainDof], h[kMaxChainDof], g[kMaxChainDof];
      double Mk[kMaxChainDof * kMaxChainDof], hk[kMaxChainDof], gk[kMaxChainDof];
      DynamicsTermsInto(chain, q, v, M, h, g);
      kernel.TermsInto(q, v, Mk, hk, gk);
      double kinetic = 0.0;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          EXPECT_NEAR(Mk[i * n + j], M[i * n + j], Tol(M[i * n + j])) << "M " << i << "," << j;
          kinetic += 0.5 * v[i] * M[i * n + j] * v[j];
        }
        EXPECT_NEAR(hk[i], h[i], Tol(h[i])) << "h " << i;
        EXPECT_NEAR(gk[i], g[i], Tol(g[i])) << "g " << i;
      }
      const double H = kinetic + GravityPotential(chain, q);
      EXPECT_NEAR(kernel.Energy(q, v), H, Tol(H));
    }
  }
}

// An axis along -z and one along y: the joint frames turned by AxisFrame's general branch, with
// the parent's turned frame under the child.
TEST(ChainKernel, TurnedJointFramesKeepTheDynamics) {
  SerialChain<double> chain;
  chain.gravity = Eigen::Vector3d(0.3, 0.2, -9.81);
  for (int i = 0; i < 3; ++i) {
    ChainBody<double> b;
    b.axis = i == 0   ? Eigen::Vector3d(0.0, 0.0, -1.0)
             : i == 1 ? Eigen::Vector3d(0.0, 1.0, 0.0)
                      : Eigen::Vector3d(0.6, 0.0, 0.8);
    b.type = i == 2 ? ChainJointType::kPrismatic : ChainJointType::kRevolute;
    b.origin_rotation =
        Eigen::AngleAxisd(0.3 * (i + 1), Eigen::Vector3d(1.0, 2.0, 3.0).normalized())
            .toRotationMatrix();
    b.origin_translation = Eigen::Vector3d(0.1 * i, -0.2, 0.3);
    b.mass = 1.0 + i;
    b.com = Eigen::Vector3d(0.05, -0.1 * i, 0.2);
    b.inertia << 0.3, 0.01, -0.02, 0.01, 0.25, 0.03, -0.02, 0.03, 0.2;
    chain.bodies.push_back(b);
  }
  const ChainKernel kernel(chain);
  const double q[3] = {0.7, -1.2, 0.15}, v[3] = {1.1, -0.4, 0.3};
  double M[9], h[3], g[3], Mk[9], hk[3], gk[3];
  DynamicsTermsInto(chain, q, v, M, h, g);
  kernel.TermsInto(q, v, Mk, hk, gk);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(Mk[i * 3 + j], M[i * 3 + j], Tol(M[i * 3 + j]));
    EXPECT_NEAR(hk[i], h[i], Tol(h[i]));
    EXPECT_NEAR(gk[i], g[i], Tol(g[i]));
  }
}

// The 24 rotations that are signed permutations, each as the fixed rotation of a joint between
// two others: the kernel takes each with its own arithmetic (ChainKernel::FixedRotationKinds),
// and M, C qd + g, g and the energy stay those of the templated path. The same rotation turned
// by 1e-16 rad (as a URDF's rpy of pi/2 leaves it) takes the same arithmetic; turned by 1e-12
// rad, the general one.
// Each with joint 1's origin away from joint 0's and on it (a rotation alone, its own code).
TEST(ChainKernel, EverySignedPermutationKeepsTheDynamics) {
  std::vector<Eigen::Matrix3d> rotations;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
      for (int j = 0; j < 3; ++j) P(j, p[j]) = (signs >> j) & 1 ? -1.0 : 1.0;
      if (P.determinant() > 0.0) rotations.push_back(P);
    }
  }
  ASSERT_EQ(rotations.size(), 24u);
  std::set<int> kinds;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Eigen::Matrix3d& P : rotations) {
    for (int variant = 0; variant < 6; ++variant) {
      const double offset = variant % 3 == 0 ? 0.0 : variant % 3 == 1 ? 1e-16 : 1e-12;
      const bool on_parent_origin = variant >= 3;
      SerialChain<double> chain;
      chain.gravity = Eigen::Vector3d(0.3, -0.2, -9.81);
      for (int i = 0; i < 3; ++i) {
        ChainBody<double> b;
        // Joint 0 prismatic in every other variant (the base's body has its own code).
        b.type = i == 2 || (i == 0 && variant % 2 == 1) ? ChainJointType::kPrismatic
                                                        : ChainJointType::kRevolute;
        // Joint 1's frame is P^T in joint 0's, so its fixed rotation Rf^T (axes z) is P.
        // `offset`: turned by that angle (rad) about an axis along none of the frame's.
        const Eigen::Matrix3d turn =
            Eigen::AngleAxisd(offset, Eigen::Vector3d(1.0, 2.0, 2.0).normalized())
                .toRotationMatrix();
        b.origin_rotation =
            i == 1 ? Eigen::Matrix3d(turn * P.transpose()) : Eigen::Matrix3d::Identity();
        b.origin_translation = i == 1 && on_parent_origin
                                   ? Eigen::Vector3d::Zero()
                                   : Eigen::Vector3d(0.1 + 0.05 * i, -0.2, 0.3 * i);
        b.mass = 1.0 + i;
        b.com = Eigen::Vector3d(0.05, -0.1 * i, 0.2);
        b.inertia << 0.3, 0.01, -0.02, 0.01, 0.25, 0.03, -0.02, 0.03, 0.2;
        chain.bodies.push_back(b);
      }
      const ChainKernel kernel(chain);
      const int kind = kernel.FixedRotationKinds()[1];
      if (offset > 1e-14) {
        EXPECT_EQ(kind, ChainKernel::kGeneral);
      } else {
        EXPECT_NE(kind, ChainKernel::kGeneral);
        kinds.insert(kind);
      }
      for (int trial = 0; trial < 5; ++trial) {
        const double q[3] = {(variant % 2 == 1 ? 0.2 : 3.0) * u(rng), 3.0 * u(rng), 0.2 * u(rng)};
        const double v[3] = {2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng)};
        double M[9], h[3], g[3], Mk[9], hk[3], gk[3];
        DynamicsTermsInto(chain, q, v, M, h, g);
        kernel.TermsInto(q, v, Mk, hk, gk);
        double kinetic = 0.0;
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(Mk[i * 3 + j], M[i * 3 + j], Tol(M[i * 3 + j])) << "M " << i << "," << j;
            kinetic += 0.5 * v[i] * M[i * 3 + j] * v[j];
          }
          EXPECT_NEAR(hk[i], h[i], Tol(h[i])) << "h " << i;
          EXPECT_NEAR(gk[i], g[i], Tol(g[i])) << "g " << i;
        }
        const double H = kinetic + GravityPotential(chain, q);
        EXPECT_NEAR(kernel.Energy(q, v), H, Tol(H));
      }
    }
  }
  EXPECT_EQ(kinds.size(), 24u);  // every kind's arithmetic was exercised
}

// The shipped arms' fixed rotations are DH twists (0 and +-90 degrees) and the Pelican's turned
// axis frames: every joint takes a signed permutation's arithmetic, none the general one.
TEST(ChainKernel, ShippedArmsTakeTheSignedPermutations) {
  for (const char* urdf : {"configs/robots/puma560.urdf", "configs/robots/pelican_2dof.urdf"}) {
    SCOPED_TRACE(urdf);
    const ChainKernel kernel(LoadUrdfChain(test::SourcePath(urdf)).chain);
    for (const int kind : kernel.FixedRotationKinds()) EXPECT_NE(kind, ChainKernel::kGeneral);
  }
}

// Every shipped overlay as a plant, with a dense damping matrix added (the kernel keeps D's
// nonzero entries): qddot and the holding forces of DynamicsInto + SolveMass, for random states
// and random sets of stuck coordinates (none, some, all), and the energy of EnergyOf.
TEST(ChainPlantKernel, AccelerationsAndEnergyEqualDynamicsAndSolveMass) {
  const std::vector<std::string> files = Files(".yaml");
  ASSERT_GE(files.size(), 4u);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    Plant plant = PlantFromUrdf(LoadUrdfPlant(file));
    const int n = plant.n();
    for (int variant = 0; variant < 2; ++variant) {
      PlantParams<double> p = plant.params;
      if (variant == 1) {  // a dense symmetric D on top of the plant's own
        for (int i = 0; i < n; ++i)
          for (int j = 0; j <= i; ++j) p.damping(i, j) = p.damping(j, i) += 0.05 * u(rng);
      }
      const ChainPlantKernel kernel(p);
      for (int trial = 0; trial < 40; ++trial) {
        double q[kMaxDof], v[kMaxDof], tau[kMaxDof];
        bool stuck[kMaxDof];
        for (int i = 0; i < n; ++i) {
          q[i] = 2.0 * u(rng), v[i] = 2.0 * u(rng), tau[i] = 5.0 * u(rng);
          stuck[i] = trial % 4 == 0 ? false : trial % 4 == 1 ? true : u(rng) > 0.0;
        }
        double M[kMaxDof * kMaxDof], F[kMaxDof], a[kMaxDof], stick[kMaxDof];
        double ak[kMaxDof], stickk[kMaxDof];
        DynamicsInto(p, q, v, tau, M, F);
        SolveMass(p, M, F, stuck, a, stick);
        kernel.Accelerations(q, v, tau, stuck, ak, stickk);
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(ak[i], a[i], 1e-10 * (1.0 + std::abs(a[i]))) << "qddot " << i;
          if (stuck[i]) {
            EXPECT_EQ(ak[i], 0.0);
            EXPECT_NEAR(stickk[i], stick[i], Tol(stick[i])) << "holding force " << i;
          }
        }
        // Nothing held: stuck may be null.
        double a0[kMaxDof], a0k[kMaxDof];
        SolveMass<double>(p, M, F, nullptr, a0, nullptr);
        kernel.Accelerations(q, v, tau, nullptr, a0k, nullptr);
        for (int i = 0; i < n; ++i) EXPECT_NEAR(a0k[i], a0[i], 1e-10 * (1.0 + std::abs(a0[i])));
        const double H = EnergyOf(p, q, v);
        EXPECT_NEAR(kernel.Energy(q, v), H, Tol(H));
      }
    }
  }
}

// The kernel keeps the sines and cosines of the last angles (ChainTrigCache): its results after
// a call at other angles, with some joints' angles kept (as friction holds them), equal those of
// a new kernel bit for bit.
TEST(ChainPlantKernel, KeptSinesAndCosinesChangeNoBit) {
  const Plant plant = PlantFromUrdf(LoadUrdfPlant(test::SourcePath("configs/robots/puma560.yaml")));
  const int n = plant.n();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ChainPlantKernel warm(plant.params);
  double q[kMaxDof], v[kMaxDof], tau[kMaxDof], a[kMaxDof], stick[kMaxDof];
  for (int i = 0; i < n; ++i) q[i] = 2.0 * u(rng), v[i] = u(rng), tau[i] = 5.0 * u(rng);
  for (int trial = 0; trial < 20; ++trial) {
    warm.Accelerations(q, v, tau, nullptr, a, stick);
    for (int i = 0; i < n; ++i)
      if (u(rng) > 0.0) q[i] = 2.0 * u(rng);  // the others kept
    const ChainPlantKernel fresh(plant.params);
    double aw[kMaxDof], af[kMaxDof];
    warm.Accelerations(q, v, tau, nullptr, aw, stick);
    fresh.Accelerations(q, v, tau, nullptr, af, stick);
    for (int i = 0; i < n; ++i) EXPECT_EQ(aw[i], af[i]) << "qddot " << i;
    EXPECT_EQ(warm.Energy(q, v), ChainPlantKernel(plant.params).Energy(q, v));
  }
}

}  // namespace
}  // namespace pbtune
