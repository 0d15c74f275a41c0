// Plant dynamics: energy balance (the Coriolis term is consistent with M), equilibria (5),
// ceres::Jet derivatives of the templated dynamics against finite differences, and the fused 2DSFJ
// kernel against the generic one.
#include "pbtune/model/plant.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "test_util.hpp"

namespace pbtune {
namespace {

Vec Random(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> d(-scale, scale);
  Vec v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

std::vector<Plant> Plants() {
  Plant single = MakeSingleAxis(JointKind::kRevolute, 0.02, 0.1);
  single.params.load_force = 0.3;
  return {MakeQuanser2Dsfj(), single};
}

TEST(Dynamics, PowerBalanceHoldsAlongTheFlow) {
  // dH/dt along qddot = ForwardDynamics equals qdot^T (tau - D qdot): the work of the input minus
  // the viscous loss. Checked with a dual number in the direction (qdot, qddot).
  using J = ceres::Jet<double, 1>;
  std::mt19937 rng(1);
  for (const Plant& plant : Plants()) {
    const PlantParams<J> pj = plant.params.Cast<J>();
    for (int trial = 0; trial < 20; ++trial) {
      const int n = plant.n();
      const Vec q = Random(rng, n, 3.0), v = Random(rng, n, 2.0), tau = Random(rng, n, 1.0);
      const Vec a = ForwardDynamics(plant.params, q, v, tau);
      VecN<J> qj(n), vj(n);
      for (int i = 0; i < n; ++i) {
        qj[i] = J(q[i], 0), qj[i].v[0] = v[i];
        vj[i] = J(v[i], 0), vj[i].v[0] = a[i];
      }
      const double Hdot = Energy(pj, qj, vj).v[0];
      const double power = v.dot(tau - plant.params.damping * v);
      EXPECT_NEAR(Hdot, power, 1e-12 * (1 + std::abs(power))) << plant.name;
    }
  }
}

TEST(Dynamics, InverseOfForward) {
  std::mt19937 rng(2);
  for (const Plant& plant : Plants()) {
    const int n = plant.n();
    const Vec q = Random(rng, n, 3.0), v = Random(rng, n, 2.0), tau = Random(rng, n, 1.0);
    const Vec a = ForwardDynamics(plant.params, q, v, tau);
    EXPECT_LT((InverseDynamics(plant.params, q, v, a) - tau).norm(), 1e-12);
  }
}

TEST(Dynamics, QuanserMassMatrixAndEquilibria) {
  const Plant p = MakeQuanser2Dsfj();
  Vec q = Vec::Zero(4);
  q[1] = M_PI / 3;  // cos = 1/2
  const Mat M = MassMatrix(p.params, q);
  EXPECT_NEAR(M(0, 0), 0.068 + 0.013 + 0.018, 1e-15);
  EXPECT_NEAR(M(0, 1), 0.013 + 0.009, 1e-15);
  EXPECT_DOUBLE_EQ(M(2, 2), 0.042);
  EXPECT_DOUBLE_EQ(M(3, 3), 0.0070);
  EXPECT_EQ(M(0, 2), 0.0);
  // (5): q_u = q_a is assignable, grad_{q_u} V = 0 there; the configuration is at rest.
  const Vec qs = p.Equilibrium(test::V2(1.0, -1.0));
  EXPECT_EQ(qs, (Vec(4) << 1.0, -1.0, 1.0, -1.0).finished());
  EXPECT_LT(PotentialGradient(p.params, qs).norm(), 1e-15);
  const Vec zero = Vec::Zero(4);
  EXPECT_LT(ForwardDynamics(p.params, qs, zero, zero).norm(), 1e-15);
  // Spring torque on the motor opposes the link's: grad_{q_a} V = -K_s (q_u - q_a).
  Vec qd = Vec::Zero(4);
  qd[0] = 0.1;
  const Vec g = PotentialGradient(p.params, qd);
  EXPECT_NEAR(g[0], 0.94, 1e-15);
  EXPECT_NEAR(g[2], -0.94, 1e-15);
}

// Derivatives of qddot with respect to q, qdot and the parameters, Jet against central
// differences, at the equilibrium, near zero velocity and at random states.
TEST(Dynamics, JetDerivativesMatchFiniteDifferences) {
  constexpr int kN = 4, kParams = 6;  // q (4), then a1, a2, b, I_1, K_s2, d_a1
  using J = ceres::Jet<double, kN + kN + kParams>;
  const Plant plant = MakeQuanser2Dsfj();
  std::mt19937 rng(5);
  std::vector<std::pair<Vec, Vec>> states = {
      {plant.Equilibrium(test::V2(1.0, -1.0)), Vec::Zero(4)},
      {Random(rng, 4, 1.0), Random(rng, 4, 1e-6)},
  };
  for (int i = 0; i < 4; ++i) states.push_back({Random(rng, 4, 3.0), Random(rng, 4, 3.0)});
  const Vec tau = (Vec(4) << 0.0, 0.0, 0.2, -0.1).finished();

  auto accel = [&](const Vec& q, const Vec& v, const std::array<double, kParams>& th) {
    PlantParams<double> p = plant.params;
    p.a1 = th[0], p.a2 = th[1], p.b = th[2], p.motor_inertia[0] = th[3], p.spring[1] = th[4];
    p.damping(2, 2) = th[5];
    return ForwardDynamics(p, q, v, tau);
  };
  const std::array<double, kParams> th0 = {0.068, 0.013, 0.018, 0.042, 4.2, 0.30};
  for (const auto& [q, v] : states) {
    PlantParams<J> pj = plant.params.Cast<J>();
    pj.a1 = J(th0[0], 8), pj.a2 = J(th0[1], 9), pj.b = J(th0[2], 10);
    pj.motor_inertia[0] = J(th0[3], 11), pj.spring[1] = J(th0[4], 12);
    pj.damping(2, 2) = J(th0[5], 13);
    VecN<J> qj(4), vj(4), tj(4);
    for (int i = 0; i < 4; ++i) qj[i] = J(q[i], i), vj[i] = J(v[i], 4 + i), tj[i] = J(tau[i]);
    const VecN<J> aj = ForwardDynamics(pj, qj, vj, tj);
    for (int k = 0; k < kN + kN + kParams; ++k) {
      Vec qp = q, qm = q, vp = v, vm = v;
      std::array<double, kParams> tp = th0, tm = th0;
      double h;
      if (k < 4) {
        h = 1e-6, qp[k] += h, qm[k] -= h;
      } else if (k < 8) {
        h = 1e-6, vp[k - 4] += h, vm[k - 4] -= h;
      } else {
        h = 1e-7 * th0[k - 8], tp[k - 8] += h, tm[k - 8] -= h;
      }
      const Vec fd = (accel(qp, vp, tp) - accel(qm, vm, tm)) / (2 * h);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(aj[i].v[k], fd[i], 1e-6 * (1 + std::abs(fd[i])))
            << "d qddot_" << i << " / d x_" << k;
      }
    }
  }
}

// The simulator's fused 2DSFJ kernel must be the generic kernels bit for bit (it promises the
// same trajectories): random states, every combination of held coordinates, diagonal and full D.
TEST(Dynamics, FusedQuanserKernelIsTheGenericOneBitForBit) {
  std::mt19937 rng(11);
  for (bool full_damping : {false, true}) {
    Plant plant = MakeQuanser2Dsfj();
    if (full_damping) plant.params.damping(0, 2) = plant.params.damping(2, 0) = 0.07;
    const PlantParams<double>& p = plant.params;
    const Quanser2DsfjKernel kernel(p);
    for (int trial = 0; trial < 200; ++trial) {
      const Vec q = Random(rng, 4, 3.0), v = Random(rng, 4, 5.0), tau = Random(rng, 4, 2.0);
      for (int held = 0; held < 16; ++held) {
        bool stuck[4];
        for (int i = 0; i < 4; ++i) stuck[i] = (held >> i) & 1;
        double M[16], F[4], a_ref[4], stick_ref[4] = {}, a[4], stick[4] = {};
        DynamicsInto(p, q.data(), v.data(), tau.data(), M, F);
        SolveMass<double>(p, M, F, stuck, a_ref, stick_ref);
        kernel.Accelerations(std::cos(q[1]), std::sin(q[1]), q.data(), v.data(), tau.data(), stuck,
                             a, stick);
        for (int i = 0; i < 4; ++i) {
          EXPECT_EQ(a[i], a_ref[i]) << "trial " << trial << " held " << held << " i " << i;
          if (stuck[i]) { EXPECT_EQ(stick[i], stick_ref[i]) << "trial " << trial << " i " << i; }
        }
      }
      EXPECT_EQ(kernel.Energy(std::cos(q[1]), q.data(), v.data()), EnergyOf(p, q.data(), v.data()));
    }
  }
}

TEST(Validation, PlantRulesNameTheQuantity) {
  using test::ErrorOf;
  Plant p = MakeQuanser2Dsfj();
  p.params.motor_inertia[1] = -1;
  EXPECT_NE(ErrorOf<InvalidParameter>([&] { p.Validate(); }).find("motor inertia I_2 is -1"),
            std::string::npos);
  p = MakeQuanser2Dsfj();
  p.params.b = 0.05;  // a1 a2 = 8.8e-4 < b^2
  EXPECT_NE(ErrorOf<InvalidParameter>([&] { p.Validate(); }).find("a1 a2 > b^2"),
            std::string::npos);
  p = MakeQuanser2Dsfj();
  p.params.friction[2].coulomb = 0.01, p.params.friction[2].breakaway = 0.005;
  p.Validate();  // a breakaway level below the Coulomb level is valid (a rise, no dip)
  p.params.friction[2].asymmetric = true;
  p.params.friction[2].negative.coulomb = -0.002;
  EXPECT_NE(ErrorOf<InvalidParameter>([&] {
              p.Validate();
            }).find("Coulomb level of motor1 (negative motion) is -0.002; it must be >= 0"),
            std::string::npos);
  p = MakeQuanser2Dsfj();
  p.params.damping(3, 3) = -0.1;
  EXPECT_NE(ErrorOf<InvalidParameter>([&] { p.Validate(); }).find("damping of motor2 is -0.1"),
            std::string::npos);
  p = MakeQuanser2Dsfj();
  p.actuator.limit[0] = 0;
  EXPECT_NE(ErrorOf<InvalidParameter>([&] { p.Validate(); }).find("actuator limit of motor1 is 0"),
            std::string::npos);
}

TEST(Friction, SymmetricDefaultIsTheGaussianDipOfBefore) {
  // The symmetric model with delta = 2 and no viscous term is offset + sgn(v) (F_c + (F_s - F_c)
  // exp(-(v/v_s)^2)), computed by the same operations (bit for bit, so trajectories do not move).
  const DryFriction<double> f{0.004, 0.005, 0.05, 0.0007};
  for (double v : {1e-6, 0.01, 0.049, 0.3, 2.0}) {
    for (int dir : {1, -1}) {
      const double vv = dir * v;
      const double r2 = (vv / 0.05) * (vv / 0.05);
      const double level = r2 > 40.0 ? 0.004 : 0.004 + (0.005 - 0.004) * std::exp(-r2);
      EXPECT_EQ(f.SlidingForce(dir, vv), 0.0007 + dir * level) << v;
    }
  }
}

TEST(Friction, EachDirectionHasItsOwnLevels) {
  DryFriction<double> f{0.004, 0.006, 0.05, 0.001};
  f.viscous = 0.02;
  f.asymmetric = true;
  f.negative = {0.003, 0.0035, 0.02, 1.0, 0.03};  // F_c, F_s, v_s, delta = 1, d_f
  // Far from rest: offset +- F_c + d_f v.
  EXPECT_NEAR(f.SlidingForce(1, 2.0), 0.001 + 0.004 + 0.02 * 2.0, 1e-15);
  EXPECT_NEAR(f.SlidingForce(-1, -2.0), 0.001 - 0.003 - 0.03 * 2.0, 1e-15);
  // Near rest: +- F_s; exponent 1 on the negative side: exp(-|v| / v_s).
  EXPECT_NEAR(f.SlidingLevel(1, 1e-9), 0.006, 1e-12);
  EXPECT_NEAR(f.SlidingLevel(-1, -0.01), 0.003 + 0.0005 * std::exp(-0.01 / 0.02), 1e-15);
  EXPECT_EQ(f.BreakawayOf(1), 0.006);
  EXPECT_EQ(f.BreakawayOf(-1), 0.0035);
  EXPECT_TRUE(f.active());
}

TEST(Friction, BreakawayBelowCoulombRisesWithoutADip) {
  DryFriction<double> f{0.05, 0.02, 0.1, 0.0};
  double last = f.SlidingLevel(1, 1e-12);
  EXPECT_NEAR(last, 0.02, 1e-12);
  // Strictly rising towards F_c up to |v / v_s|^2 = 40, where the level is F_c to double precision.
  for (double v = 0.01; v < 0.6; v += 0.01) {
    const double level = f.SlidingLevel(1, v);
    EXPECT_GT(level, last) << v;
    EXPECT_LT(level, 0.05);
    last = level;
  }
  EXPECT_EQ(f.SlidingLevel(1, 1.0), 0.05);
  EXPECT_EQ(f.SlidingLevel(-1, -1.0), 0.05);
}

TEST(Friction, JetDerivativesOfTheAsymmetricForce) {
  using J = ceres::Jet<double, 1>;
  DryFriction<double> f{0.004, 0.006, 0.05, 0.001};
  f.asymmetric = true;
  f.negative = {0.003, 0.0035, 0.02, 1.5, 0.03};
  const DryFriction<J> fj = f.Cast<J>();
  for (double v : {0.01, 0.07, -0.01, -0.05}) {
    const int dir = v > 0 ? 1 : -1;
    const double d = fj.SlidingForce(dir, J(v, 0)).v[0];
    const double fd = (f.SlidingForce(dir, v + 1e-7) - f.SlidingForce(dir, v - 1e-7)) / 2e-7;
    EXPECT_NEAR(d, fd, 1e-6 * (1 + std::abs(fd))) << v;
  }
}

TEST(EnumNames, FamiliesJointsAndParametersRoundTrip) {
  test::ExpectRoundTrip(kPlantFamilyNames, static_cast<const char* (*)(PlantFamily)>(&ToString),
                        &ParsePlantFamily);
  test::ExpectRoundTrip(kJointKindNames, static_cast<const char* (*)(JointKind)>(&ToString),
                        &ParseJointKind);
  test::ExpectRoundTrip(kParamKindNames, static_cast<const char* (*)(ParamKind)>(&ToString),
                        &ParseParamKind);
  // Complete: the last enumerator of each is named.
  EXPECT_EQ(std::size(kPlantFamilyNames), 3u);
  EXPECT_STREQ(ToString(PlantFamily::kChain), "chain");
  EXPECT_EQ(std::size(kJointKindNames), 2u);
  EXPECT_STREQ(ToString(JointKind::kPrismatic), "prismatic");
  EXPECT_EQ(std::size(kParamKindNames), 22u);
  EXPECT_STREQ(ToString(ParamKind::kSpringStiffness), "spring_stiffness");
  EXPECT_STREQ(ToString(ParamKind::kPayloadComZ), "payload_com_z");
  EXPECT_STREQ(ToString(ParamKind::kLinkIzz), "link_izz");
  EXPECT_EQ(NamesIn(kPlantFamilyNames), "quanser_2dsfj, single_axis or chain");
  EXPECT_EQ(
      NamesIn(kParamKindNames),
      "coulomb, breakaway, stribeck_velocity, offset, viscous, inertia, spring_stiffness, "
      "spring_damping, payload_mass, payload_com_x, payload_com_y, payload_com_z, link_mass, "
      "link_com_x, link_com_y, link_com_z, link_ixx, link_ixy, link_ixz, link_iyy, link_iyz or "
      "link_izz");
}

// A standard deviation's rule is the plant's (a plant file's loader only reads the number).
TEST(Plant, StandardDeviationsMustBeNonNegative) {
  Plant p = MakeSingleAxis(JointKind::kRevolute, 0.01, 0.05);
  p.uncertainty.push_back({{0, ParamKind::kViscous}, 0.002});
  EXPECT_NO_THROW(p.Validate());
  for (double bad : {-0.001, std::nan(""), HUGE_VAL}) {
    p.uncertainty.back().std_dev = bad;
    EXPECT_EQ(test::KeyOf([&] { p.Validate(); }), "standard_deviation.axis.viscous[-1]");
    EXPECT_NE(test::ErrorOf([&] { p.Validate(); }).find("a standard deviation must be >= 0"),
              std::string::npos);
  }
}

// The simulator's table of the sliding force (SlidingForceTable) is SlidingForce bit for bit, for
// symmetric and asymmetric friction, delta = 2 and other exponents, with and without a Stribeck
// velocity or a viscous term, across the dip, beyond its cut (v / v_s)^2 > 40 and at v = 0.
TEST(Friction, SlidingForceTableIsSlidingForceBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> level(0.0, 0.01), speed(-2.0, 2.0);
  int compared = 0;
  for (int variant = 0; variant < 16; ++variant) {
    DryFriction<double> f(level(rng), level(rng), variant % 4 == 0 ? 0.0 : 0.05,
                          level(rng) - 0.005);
    f.stribeck_exponent = variant % 3 == 0 ? 1.3 : 2.0;
    f.viscous = variant % 5 == 0 ? 0.02 : 0.0;
    f.asymmetric = variant % 2 == 1;
    f.negative = {level(rng), level(rng), variant % 4 == 1 ? 0.0 : 0.08,
                  variant % 3 == 1 ? 2.7 : 2.0, variant % 5 == 1 ? 0.03 : 0.0};
    const SlidingForceTable<double> table(f);
    for (int k = 0; k < 200; ++k) {
      const double v = k == 0 ? 0.0 : (k % 7 == 0 ? 1e-4 : speed(rng));
      for (int dir : {1, -1}) {
        const double want = f.SlidingForce(dir, v), got = table.Force(dir, v);
        ASSERT_EQ(std::memcmp(&want, &got, sizeof want), 0)
            << "variant " << variant << " dir " << dir << " v " << v << ": " << want << " vs "
            << got;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 16 * 200 * 2);
}

// The Stribeck term skipped beyond (v / v_s)^2 > 40 (SlidingForce and the table): the dropped
// term (F_s - F_c) exp(-(v / v_s)^2) is below 1 ulp of the force for F_s - F_c <= F_c, here
// compared with the full expression (long double, no skip) from just beyond the cut to far
// beyond, for the shipped motors' levels and random ones with F_c <= F_s <= 2 F_c.
TEST(Friction, StribeckSkipChangesTheForceByLessThanOneUlp) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coulomb(1e-4, 1.0), ratio(1.0, 2.0), speed(6.33, 20.0);
  double worst = 0.0;
  for (int variant = 0; variant < 64; ++variant) {
    const double fc = variant == 0 ? 0.004 : coulomb(rng);
    const double fs = variant == 0 ? 0.005 : fc * ratio(rng);
    const double vs = variant == 0 ? 0.05 : 0.01 + 0.1 * coulomb(rng);
    const DryFriction<double> f(fc, fs, vs, 0.0);
    const SlidingForceTable<double> table(f);
    for (int k = 0; k < 500; ++k) {
      const double v = (k == 0 ? std::sqrt(40.0) * (1.0 + 1e-15) : speed(rng)) * vs;
      for (int dir : {1, -1}) {
        const double r = (v / vs) * (v / vs);
        ASSERT_GT(r, 40.0);
        const long double full =
            static_cast<long double>(dir) *
            (static_cast<long double>(fc) +
             static_cast<long double>(fs - fc) * std::exp(-static_cast<long double>(r)));
        const double ulp = std::nextafter(fc, 1.0) - fc;
        for (const double got : {f.SlidingForce(dir, dir * v), table.Force(dir, dir * v)}) {
          EXPECT_EQ(got, dir * fc);
          const double err =
              static_cast<double>(std::abs(static_cast<long double>(got) - full)) / ulp;
          EXPECT_LT(err, 1.0) << "F_c " << fc << " F_s " << fs << " v / v_s " << v / vs;
          worst = std::max(worst, err);
        }
      }
    }
  }
  std::printf("Stribeck term skipped beyond (v / v_s)^2 > 40: at most %.3f ulp of F_c\n", worst);
}

}  // namespace
}  // namespace pbtune
