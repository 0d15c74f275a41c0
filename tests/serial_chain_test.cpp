// Serial-chain dynamics (model/serial_chain.hpp): closed forms (pendulum, prismatic axis, 2-link
// planar arm), structure (M symmetric positive definite, Mdot - 2C skew-symmetric, power balance),
// energy conservation under RK4 with the h^4 rate, and ceres::Jet derivatives against central
// finite differences. The comparison with orocos-kdl on URDF files is in urdf_plant_test.cpp.
#include "pbtune/model/serial_chain.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <random>

namespace pbtune {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

constexpr double kG = 9.81;

MatX MassOf(const SerialChain<double>& c, const VecX& q) {
  const int n = c.dof();
  std::vector<double> buf(n * n);
  MassMatrixInto(c, q.data(), buf.data());
  MatX M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = buf[i * n + j];
  return M;
}
VecX BiasOf(const SerialChain<double>& c, const VecX& q, const VecX& v) {
  VecX h(c.dof());
  BiasForcesInto(c, q.data(), v.data(), h.data());
  return h;
}
VecX GravityOf(const SerialChain<double>& c, const VecX& q) {
  VecX g(c.dof());
  GravityInto(c, q.data(), g.data());
  return g;
}

// A chain with random geometry: axes, origins (rotation and translation), prismatic joints at
// `prismatic`, and full inertia tensors (principal moments that satisfy the triangle inequality,
// rotated).
SerialChain<double> RandomChain(std::mt19937& rng, int n, const std::vector<int>& prismatic) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 1.5);
  auto rotation = [&] {
    Eigen::Quaterniond quat(u(rng), u(rng), u(rng), u(rng));
    return quat.normalized().toRotationMatrix();
  };
  SerialChain<double> c;
  c.gravity = Vector3d(0.3, -0.5, -kG);
  for (int i = 0; i < n; ++i) {
    ChainBody<double> b;
    b.joint = "j" + std::to_string(i);
    for (int p : prismatic) {
      if (p == i) b.type = ChainJointType::kPrismatic;
    }
    b.axis = Vector3d(u(rng), u(rng), u(rng)).normalized();
    b.origin_rotation = rotation();
    b.origin_translation = 0.3 * Vector3d(u(rng), u(rng), u(rng));
    b.mass = 2.0 * pos(rng);
    b.com = 0.2 * Vector3d(u(rng), u(rng), u(rng));
    const double a = 0.05 * pos(rng), bb = 0.05 * pos(rng), cc = 0.5 * (a + bb) * pos(rng) / 1.5;
    const Matrix3d R = rotation();
    b.inertia = R * Vector3d(a, bb, cc).asDiagonal() * R.transpose();
    c.bodies.push_back(b);
  }
  return c;
}

VecX RandomVec(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

TEST(SerialChain, PendulumClosedForm) {
  // A body of mass m with its centre of mass at distance l below the joint (q = 0 hanging), a
  // horizontal axis z, gravity -y: M = m l^2 + I_zz, g(q) = m g l sin q, no velocity term.
  const double m = 1.7, l = 0.35, Izz = 0.021;
  SerialChain<double> c;
  c.gravity = Vector3d(0.0, -kG, 0.0);
  ChainBody<double> b;
  b.mass = m;
  b.com = Vector3d(0.0, -l, 0.0);
  b.inertia = Vector3d(0.05, 0.04, Izz).asDiagonal();
  c.bodies = {b};
  for (double q : {-2.0, -0.3, 0.0, 0.7, 2.9}) {
    VecX qv = VecX::Constant(1, q), v = VecX::Constant(1, 1.3);
    EXPECT_NEAR(MassOf(c, qv)(0, 0), m * l * l + Izz, 1e-15);
    EXPECT_NEAR(GravityOf(c, qv)[0], m * kG * l * std::sin(q), 1e-13);
    EXPECT_NEAR(BiasOf(c, qv, v)[0], m * kG * l * std::sin(q), 1e-13);
  }
}

TEST(SerialChain, PrismaticAxisCarriesItsWeight) {
  // A vertical prismatic axis: M = m, g = m g; a revolute joint before it about the vertical
  // leaves both unchanged and adds the centrifugal force -m r w^2 of the slide.
  SerialChain<double> c;
  c.gravity = Vector3d(0.0, 0.0, -kG);
  ChainBody<double> spin, slide;
  spin.axis = Vector3d(0, 0, 1);
  spin.mass = 2.0;
  spin.inertia = Vector3d(0.1, 0.1, 0.1).asDiagonal();
  slide.type = ChainJointType::kPrismatic;
  slide.axis = Vector3d(1, 0, 0);  // radial slide, horizontal
  slide.mass = 0.8;
  slide.inertia = Vector3d(0.01, 0.02, 0.03).asDiagonal();
  c.bodies = {spin, slide};
  const double r = 0.4, w = 1.5;
  VecX q(2), v(2);
  q << 0.6, r;
  v << w, 0.0;
  const MatX M = MassOf(c, q);
  EXPECT_NEAR(M(0, 0), 0.1 + 0.03 + 0.8 * r * r, 1e-14);
  EXPECT_NEAR(M(1, 1), 0.8, 1e-15);
  EXPECT_NEAR(M(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(GravityOf(c, q).norm(), 0.0, 1e-13);  // gravity along z, both axes horizontal/z
  EXPECT_NEAR(BiasOf(c, q, v)[1], -0.8 * r * w * w, 1e-13);

  SerialChain<double> lift;
  lift.gravity = c.gravity;
  ChainBody<double> up = slide;
  up.axis = Vector3d(0, 0, 1);
  lift.bodies = {up};
  EXPECT_NEAR(GravityOf(lift, VecX::Constant(1, 0.2))[0], 0.8 * kG, 1e-13);
  EXPECT_NEAR(MassOf(lift, VecX::Constant(1, 0.2))(0, 0), 0.8, 1e-15);
}

TEST(SerialChain, TwoLinkPlanarArmClosedForm) {
  // The textbook 2-link arm (e.g. Spong, Hutchinson, Vidyasagar, Robot Modeling and Control,
  // 2006, section 7.4.3), joint axes z, gravity -y, centres of mass on the links' x axes:
  //   M11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + I1 + I2
  //   M12 = m2 (lc2^2 + l1 lc2 cos q2) + I2,   M22 = m2 lc2^2 + I2
  //   h1 = -m2 l1 lc2 sin q2 (2 qd1 qd2 + qd2^2),  h2 = m2 l1 lc2 sin q2 qd1^2
  //   g1 = (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2),  g2 = m2 lc2 g cos(q1 + q2)
  const double m1 = 1.3, m2 = 0.9, l1 = 0.5, lc1 = 0.22, lc2 = 0.31, I1 = 0.04, I2 = 0.025;
  SerialChain<double> c;
  c.gravity = Vector3d(0.0, -kG, 0.0);
  ChainBody<double> b1, b2;
  b1.mass = m1, b1.com = Vector3d(lc1, 0, 0), b1.inertia = Vector3d(0.1, 0.2, I1).asDiagonal();
  b2.mass = m2, b2.com = Vector3d(lc2, 0, 0), b2.inertia = Vector3d(0.1, 0.2, I2).asDiagonal();
  b2.origin_translation = Vector3d(l1, 0, 0);
  c.bodies = {b1, b2};
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = RandomVec(rng, 2, 3.0), v = RandomVec(rng, 2, 2.0);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const MatX M = MassOf(c, q);
    EXPECT_NEAR(M(0, 0), m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I1 + I2,
                1e-14);
    EXPECT_NEAR(M(0, 1), m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2, 1e-14);
    EXPECT_NEAR(M(1, 0), M(0, 1), 0.0);
    EXPECT_NEAR(M(1, 1), m2 * lc2 * lc2 + I2, 1e-14);
    const VecX g = GravityOf(c, q);
    EXPECT_NEAR(g[0],
                (m1 * lc1 + m2 * l1) * kG * std::cos(q[0]) + m2 * lc2 * kG * std::cos(q[0] + q[1]),
                1e-13);
    EXPECT_NEAR(g[1], m2 * lc2 * kG * std::cos(q[0] + q[1]), 1e-13);
    const VecX h = BiasOf(c, q, v) - g;
    EXPECT_NEAR(h[0], -m2 * l1 * lc2 * s2 * (2 * v[0] * v[1] + v[1] * v[1]), 1e-13);
    EXPECT_NEAR(h[1], m2 * l1 * lc2 * s2 * v[0] * v[0], 1e-13);
  }
}

TEST(SerialChain, MassMatrixSymmetricPositiveDefinite) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const SerialChain<double> c = RandomChain(rng, 6, {trial % 6});
    const MatX M = MassOf(c, RandomVec(rng, 6, 3.0));
    EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(M).eigenvalues().minCoeff(), 0.0);
  }
}

// Christoffel symbols from central differences of M: C_ij = sum_k c_ijk qd_k,
// c_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i). With this C, C qd must equal the RNEA's
// velocity term, and Mdot - 2C is skew-symmetric.
TEST(SerialChain, CoriolisMatchesMassMatrixAndMdotMinus2CIsSkew) {
  std::mt19937 rng(4);
  const int n = 6;
  const double step = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const SerialChain<double> c = RandomChain(rng, n, {1, 4});
    const VecX q = RandomVec(rng, n, 3.0), v = RandomVec(rng, n, 2.0);
    std::vector<MatX> dM(n);
    for (int k = 0; k < n; ++k) {
      VecX qp = q, qm = q;
      qp[k] += step, qm[k] -= step;
      dM[k] = (MassOf(c, qp) - MassOf(c, qm)) / (2 * step);
    }
    MatX C = MatX::Zero(n, n), Mdot = MatX::Zero(n, n);
    for (int k = 0; k < n; ++k) {
      Mdot += dM[k] * v[k];
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * v[k];
    }
    const VecX rnea = BiasOf(c, q, v) - GravityOf(c, q);
    EXPECT_LT((C * v - rnea).norm(), 1e-7 * (1 + rnea.norm())) << trial;
    const MatX S = Mdot - 2 * C;
    EXPECT_LT((S + S.transpose()).norm(), 1e-7 * (1 + Mdot.norm())) << trial;
    // The power form with the RNEA term itself: qd^T Mdot qd = 2 qd^T (C qd).
    EXPECT_NEAR(v.dot(Mdot * v), 2 * v.dot(rnea), 1e-7 * (1 + std::abs(v.dot(Mdot * v))));
  }
}

TEST(SerialChain, GravityIsTheGradientOfThePotential) {
  std::mt19937 rng(5);
  const int n = 6;
  for (int trial = 0; trial < 10; ++trial) {
    const SerialChain<double> c = RandomChain(rng, n, {2});
    const VecX q = RandomVec(rng, n, 3.0);
    const VecX g = GravityOf(c, q);
    for (int k = 0; k < n; ++k) {
      VecX qp = q, qm = q;
      qp[k] += 1e-6, qm[k] -= 1e-6;
      const double fd = (GravityPotential(c, qp.data()) - GravityPotential(c, qm.data())) / 2e-6;
      EXPECT_NEAR(g[k], fd, 1e-7 * (1 + std::abs(fd)));
    }
  }
}

TEST(SerialChain, DynamicsTermsAreTheSeparateFunctions) {
  std::mt19937 rng(8);
  const int n = 6;
  const SerialChain<double> c = RandomChain(rng, n, {0, 5});
  const VecX q = RandomVec(rng, n, 3.0), v = RandomVec(rng, n, 2.0);
  double M[36], h[6], g[6];
  DynamicsTermsInto(c, q.data(), v.data(), M, h, g);
  const MatX Mref = MassOf(c, q);
  const VecX href = BiasOf(c, q, v), gref = GravityOf(c, q);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) EXPECT_EQ(M[i * n + j], Mref(i, j));
    EXPECT_EQ(h[i], href[i]);
    EXPECT_EQ(g[i], gref[i]);
  }
  // RNEA with qdd: M qdd + C qd + g.
  const VecX a = RandomVec(rng, n, 1.0);
  VecX tau(n);
  InverseDynamicsInto(c, q.data(), v.data(), a.data(), tau.data());
  EXPECT_LT((tau - (Mref * a + href)).norm(), 1e-12 * (1 + tau.norm()));
}

// Unforced chain with gravity: H = 1/2 qd^T M qd + V is conserved; RK4's drift shrinks as h^4.
double EnergyDrift(const SerialChain<double>& c, const VecX& q0, const VecX& v0, double h,
                   double duration) {
  const int n = c.dof();
  auto accel = [&](const VecX& q, const VecX& v) -> VecX {
    return MassOf(c, q).ldlt().solve(-BiasOf(c, q, v));
  };
  auto energy = [&](const VecX& q, const VecX& v) {
    return 0.5 * v.dot(MassOf(c, q) * v) + GravityPotential(c, q.data());
  };
  VecX q = q0, v = v0;
  const double E0 = energy(q, v);
  double worst = 0.0;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int s = 0; s < steps; ++s) {
    const VecX k1q = v, k1v = accel(q, v);
    const VecX k2q = v + 0.5 * h * k1v, k2v = accel(q + 0.5 * h * k1q, v + 0.5 * h * k1v);
    const VecX k3q = v + 0.5 * h * k2v, k3v = accel(q + 0.5 * h * k2q, v + 0.5 * h * k2v);
    const VecX k4q = v + h * k3v, k4v = accel(q + h * k3q, v + h * k3v);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    worst = std::max(worst, std::abs(energy(q, v) - E0));
  }
  (void)n;
  // Relative to the energy's range of exchange: the initial kinetic energy plus |V|.
  return worst / (std::abs(E0) + 0.5 * v0.dot(MassOf(c, q0) * v0) + 1.0);
}

TEST(SerialChain, EnergyIsConservedUnderRk4WithFourthOrderDrift) {
  std::mt19937 rng(6);
  const SerialChain<double> c = RandomChain(rng, 4, {3});
  const VecX q0 = RandomVec(rng, 4, 1.0), v0 = RandomVec(rng, 4, 1.0);
  const double coarse = EnergyDrift(c, q0, v0, 4e-3, 1.0);
  const double fine = EnergyDrift(c, q0, v0, 2e-3, 1.0);
  EXPECT_LT(fine, 1e-6);
  // Halving h divides the drift by 2^4 = 16 (10 to 24 allowed: the asymptotic regime).
  EXPECT_GT(coarse / fine, 10.0) << coarse << " " << fine;
  EXPECT_LT(coarse / fine, 24.0) << coarse << " " << fine;
}

// Derivatives of M, C qd + g with respect to q, qd, one body's mass and centre of mass, by
// ceres::Jet against central finite differences, at random states and at rest.
TEST(SerialChain, JetDerivativesMatchFiniteDifferences) {
  constexpr int kN = 5, kP = 4;  // q, qd, mass of body 2, com of body 3
  using J = ceres::Jet<double, kN + kN + kP>;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    const SerialChain<double> c = RandomChain(rng, kN, {trial % kN});
    const VecX q = RandomVec(rng, kN, 3.0);
    const VecX v = trial == 0 ? VecX::Zero(kN) : RandomVec(rng, kN, 2.0);
    auto eval = [&](const SerialChain<double>& cc, const VecX& qq, const VecX& vv) {
      VecX out(kN * kN + kN);
      const MatX M = MassOf(cc, qq);
      for (int i = 0; i < kN * kN; ++i) out[i] = M(i / kN, i % kN);
      out.tail(kN) = BiasOf(cc, qq, vv);
      return out;
    };
    SerialChain<J> cj = c.Cast<J>();
    cj.bodies[2].mass.v[2 * kN] = 1.0;
    for (int k = 0; k < 3; ++k) cj.bodies[3].com[k].v[2 * kN + 1 + k] = 1.0;
    J qj[kN], vj[kN], Mj[kN * kN], hj[kN];
    for (int i = 0; i < kN; ++i) qj[i] = J(q[i], i), vj[i] = J(v[i], kN + i);
    MassMatrixInto(cj, qj, Mj);
    BiasForcesInto(cj, qj, vj, hj);
    // The three at once with Jets: the same values and derivatives; g's derivatives are those of
    // GravityInto (g from the composite inertias flows Jets as the RNEA does).
    {
      J M3[kN * kN], h3[kN], g3[kN], gj[kN];
      DynamicsTermsInto(cj, qj, vj, M3, h3, g3);
      GravityInto(cj, qj, gj);
      for (int i = 0; i < kN * kN; ++i) {
        EXPECT_EQ(M3[i].a, Mj[i].a);
        EXPECT_EQ((M3[i].v - Mj[i].v).norm(), 0.0);
      }
      for (int i = 0; i < kN; ++i) {
        EXPECT_EQ(h3[i].a, hj[i].a);
        EXPECT_EQ((h3[i].v - hj[i].v).norm(), 0.0);
        EXPECT_EQ(g3[i].a, gj[i].a);
        EXPECT_EQ((g3[i].v - gj[i].v).norm(), 0.0);
      }
      // d g / d q against central differences of the double GravityInto.
      for (int k = 0; k < kN; ++k) {
        VecX qp = q, qm = q;
        qp[k] += 1e-6, qm[k] -= 1e-6;
        const VecX fd = (GravityOf(c, qp) - GravityOf(c, qm)) / 2e-6;
        for (int i = 0; i < kN; ++i) EXPECT_NEAR(gj[i].v[k], fd[i], 1e-6 * (1 + std::abs(fd[i])));
      }
    }
    for (int d = 0; d < 2 * kN + kP; ++d) {
      const double step = 1e-6;
      SerialChain<double> cp = c, cm = c;
      VecX qp = q, qm = q, vp = v, vm = v;
      if (d < kN) {
        qp[d] += step, qm[d] -= step;
      } else if (d < 2 * kN) {
        vp[d - kN] += step, vm[d - kN] -= step;
      } else if (d == 2 * kN) {
        cp.bodies[2].mass += step, cm.bodies[2].mass -= step;
      } else {
        cp.bodies[3].com[d - 2 * kN - 1] += step, cm.bodies[3].com[d - 2 * kN - 1] -= step;
      }
      const VecX fd = (eval(cp, qp, vp) - eval(cm, qm, vm)) / (2 * step);
      for (int i = 0; i < kN * kN; ++i)
        EXPECT_NEAR(Mj[i].v[d], fd[i], 1e-7 * (1 + std::abs(fd[i])));
      for (int i = 0; i < kN; ++i)
        EXPECT_NEAR(hj[i].v[d], fd[kN * kN + i], 1e-6 * (1 + std::abs(fd[kN * kN + i])));
    }
    // The values themselves are the double ones.
    const VecX ref = eval(c, q, v);
    for (int i = 0; i < kN; ++i)
      EXPECT_NEAR(hj[i].a, ref[kN * kN + i], 1e-12 * (1 + std::abs(ref[kN * kN + i])));
  }
}

}  // namespace
}  // namespace pbtune
