// Mechanical port-Hamiltonian plants (paper eqs. (1)-(4)).
//
//   qdot = M(q)^{-1} p,   pdot = -grad_q H - D qdot + G u + tau_ext - f_friction,
//   H(q, p) = 1/2 p^T M(q)^{-1} p + V(q),   G = [0_{l x m}; I_m],  l = n - m.
//
// Coordinates are ordered unactuated first, actuated last. The simulator integrates the
// equivalent Lagrangian form in (q, qdot):
//
//   M(q) qddot + h(q, qdot) = -grad V(q) - D qdot + G u + tau_ext - f_friction,
//   h_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qdot_j qdot_k     (Coriolis/centrifugal),
//
// so p = M(q) qdot and the energy is the same function. Families:
//
// * Quanser 2-DoF serial flexible joint (Section IV, Table I), n = 4, m = 2,
//   q = (link1, link2, motor1, motor2), horizontal plane:
//     M = blkdiag([[a1 + a2 + 2 b cos q_u2, a2 + b cos q_u2], [a2 + b cos q_u2, a2]], I_1, I_2)
//     V = 1/2 (q_u - q_a)^T K_s (q_u - q_a)
// * Single axis, n = m = 1, revolute (rad, N m, kg m^2) or prismatic (m, N, kg):
//     M = inertia,  V = -load_force q  (a constant load force, e.g. gravity on a vertical axis).
// * Chain (a URDF and its overlay, io/urdf_plant.hpp): a serial chain with rigid or flexible
//   joints, M, the Coriolis/centrifugal terms, gravity and the springs as model/chain_plant.hpp,
//   n = l + m with l the flexible joints and m the joints. Every viscous term of the chain (the
//   link's d_l, the motor's d_m and the spring's d_s) is in `damping` (D_ll = d_l + d_s,
//   D_mm = d_m + d_s, D_lm = D_ml = -d_s, symmetric positive semidefinite), so the chain's drives
//   hold none of their own: D is the plant's whole damping structure, as for the other families.
//
// The dynamics below are written once, templated on the scalar, so they run with double
// (simulation, tuning) and with ceres::Jet (identification). Parameters that can be identified
// are of type T; structure (family, sizes) is plain.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "pbtune/enum_names.hpp"
#include "pbtune/model/chain_plant.hpp"
#include "pbtune/model/friction.hpp"

namespace pbtune {

// The most coordinates a plant has: a 6-joint arm with flexible joints (n = 12, m = 6). The
// plant loaders also keep m <= kMaxDof / 2, so that a PID's state (2 m entries) fits a Vec.
constexpr int kMaxDof = 12;
template <typename T>
using VecN = Eigen::Matrix<T, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
template <typename T>
using MatN = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using Vec = VecN<double>;
using Mat = MatN<double>;

enum class PlantFamily { kQuanser2Dsfj, kSingleAxis, kChain };
enum class JointKind { kRevolute, kPrismatic };

// The names of the families and joint kinds in plant files and messages (enum_names.hpp).
inline constexpr EnumName<PlantFamily> kPlantFamilyNames[] = {
    {PlantFamily::kQuanser2Dsfj, "quanser_2dsfj"},
    {PlantFamily::kSingleAxis, "single_axis"},
    {PlantFamily::kChain, "chain"}};
inline constexpr EnumName<JointKind> kJointKindNames[] = {{JointKind::kRevolute, "revolute"},
                                                          {JointKind::kPrismatic, "prismatic"}};
const char* ToString(PlantFamily family);
const char* ToString(JointKind joint);
// The value of a name in the table above; false for an unknown name.
bool ParsePlantFamily(const std::string& name, PlantFamily& family);
bool ParseJointKind(const std::string& name, JointKind& joint);

// Physical parameters. Only the fields of `family` are used.
template <typename T>
struct PlantParams {
  PlantFamily family{PlantFamily::kQuanser2Dsfj};
  // Quanser 2DSFJ (Table I).
  T a1{0.068};                                          // kg m^2
  T a2{0.013};                                          // kg m^2
  T b{0.018};                                           // kg m^2
  std::array<T, 2> motor_inertia{T(0.042), T(0.0070)};  // I_1, I_2, kg m^2
  std::array<T, 2> spring{T(9.4), T(4.2)};              // K_s1, K_s2, N m/rad
  // Single axis.
  JointKind joint{JointKind::kRevolute};
  T inertia{1.0};     // kg m^2 (revolute) or kg (prismatic)
  T load_force{0.0};  // N m (revolute) or N (prismatic), constant, positive along +q
  // Chain: the bodies, gravity and drives (the drives' viscous terms zero: they are in damping);
  // chain.friction is unused (the plant's friction below is the one).
  ChainPlantParams<T> chain;
  // Every family: viscous damping D (n x n, symmetric), N m s/rad (N s/m), and dry friction per
  // coordinate.
  MatN<T> damping;
  std::vector<DryFriction<T>> friction;

  int n() const {
    return family == PlantFamily::kQuanser2Dsfj ? 4
           : family == PlantFamily::kSingleAxis ? 1
                                                : chain.n();
  }
  int m() const {
    return family == PlantFamily::kQuanser2Dsfj ? 2
           : family == PlantFamily::kSingleAxis ? 1
                                                : chain.m();
  }

  template <typename U>
  PlantParams<U> Cast() const {
    PlantParams<U> o;
    o.family = family;
    o.a1 = U(a1), o.a2 = U(a2), o.b = U(b);
    for (int i = 0; i < 2; ++i)
      o.motor_inertia[i] = U(motor_inertia[i]), o.spring[i] = U(spring[i]);
    o.joint = joint;
    o.inertia = U(inertia), o.load_force = U(load_force);
    if (family == PlantFamily::kChain) o.chain = chain.template Cast<U>();
    o.damping = damping.template cast<U>();
    for (const auto& f : friction) o.friction.push_back(f.template Cast<U>());
    return o;
  }
};

// ---- Templated dynamics -------------------------------------------------------------------
// Kernels write into caller-owned arrays (no allocation: they sit on the simulator's hot path);
// the VecN versions below wrap them.

// The one kernel of the dynamics: M(q) (row-major n x n) and
//   F = tau - h(q, qdot) - grad V(q) - D qdot,
// every force of the Lagrangian form but inertia. Everything else below is built on it.
template <typename T>
void DynamicsInto(const PlantParams<T>& p, const T* q, const T* v, const T* tau, T* M, T* F) {
  using std::cos;
  using std::sin;
  const int n = p.n();
  for (int i = 0; i < n; ++i) {
    T dv(0.0);
    for (int j = 0; j < n; ++j) dv += p.damping(i, j) * v[j];
    F[i] = tau[i] - dv;
  }
  for (int i = 0; i < n * n; ++i) M[i] = T(0.0);
  if (p.family == PlantFamily::kQuanser2Dsfj) {
    const T c = cos(q[1]), s = sin(q[1]);
    M[0] = p.a1 + p.a2 + T(2.0) * p.b * c;
    M[1] = M[4] = p.a2 + p.b * c;
    M[5] = p.a2;
    M[10] = p.motor_inertia[0];
    M[15] = p.motor_inertia[1];
    const T bs = p.b * s;
    const T f0 = p.spring[0] * (q[0] - q[2]), f1 = p.spring[1] * (q[1] - q[3]);
    F[0] += bs * (T(2.0) * v[0] * v[1] + v[1] * v[1]) - f0;  // -h_0 - dV/dq_u1
    F[1] += -bs * v[0] * v[0] - f1;                          // -h_1 - dV/dq_u2
    F[2] += f0;
    F[3] += f1;
  } else if (p.family == PlantFamily::kSingleAxis) {
    M[0] = p.inertia;
    F[0] += p.load_force;
  } else {
    // The chain's M and forces on top of tau - D qdot (its drives hold no viscous term).
    T t[kMaxDof];
    for (int i = 0; i < n; ++i) t[i] = F[i];
    ChainPlantDynamicsInto(p.chain, q, v, t, M, F);
  }
}

template <typename T>
void MassMatrixInto(const PlantParams<T>& p, const T* q, T* M) {
  T zero[kMaxDof], F[kMaxDof];
  for (T& z : zero) z = T(0.0);
  DynamicsInto(p, q, zero, zero, M, F);
}

template <typename T>
void NetForceInto(const PlantParams<T>& p, const T* q, const T* v, const T* tau, T* F) {
  T M[kMaxDof * kMaxDof];
  DynamicsInto(p, q, v, tau, M, F);
}

// H = 1/2 qdot^T M(q) qdot + V(q), J.
template <typename T>
T EnergyOf(const PlantParams<T>& p, const T* q, const T* v) {
  if (p.family == PlantFamily::kChain) return ChainPlantEnergy(p.chain, q, v);
  T M[kMaxDof * kMaxDof];
  MassMatrixInto(p, q, M);
  const int n = p.n();
  T kinetic(0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) kinetic += T(0.5) * v[i] * M[i * n + j] * v[j];
  if (p.family == PlantFamily::kQuanser2Dsfj) {
    const T d0 = q[0] - q[2], d1 = q[1] - q[3];
    return kinetic + T(0.5) * (p.spring[0] * d0 * d0 + p.spring[1] * d1 * d1);
  }
  return kinetic - p.load_force * q[0];
}

template <typename T>
MatN<T> MassMatrix(const PlantParams<T>& p, const VecN<T>& q) {
  MatN<T> M(p.n(), p.n());
  T buf[kMaxDof * kMaxDof];
  MassMatrixInto(p, q.data(), buf);
  for (int i = 0; i < p.n(); ++i)
    for (int j = 0; j < p.n(); ++j) M(i, j) = buf[i * p.n() + j];
  return M;
}

template <typename T>
VecN<T> NetForce(const PlantParams<T>& p, const VecN<T>& q, const VecN<T>& v, const VecN<T>& tau) {
  VecN<T> F(p.n());
  NetForceInto(p, q.data(), v.data(), tau.data(), F.data());
  return F;
}

template <typename T>
T PotentialEnergy(const PlantParams<T>& p, const VecN<T>& q) {
  const VecN<T> zero = VecN<T>::Zero(p.n());
  return EnergyOf(p, q.data(), zero.data());
}

// grad V(q) = NetForce at rest with no input, negated.
template <typename T>
VecN<T> PotentialGradient(const PlantParams<T>& p, const VecN<T>& q) {
  const VecN<T> zero = VecN<T>::Zero(p.n());
  return -NetForce(p, q, zero, zero);
}

// h(q, qdot) of the Lagrangian form: what NetForce holds beyond -grad V - D qdot.
template <typename T>
VecN<T> BiasForces(const PlantParams<T>& p, const VecN<T>& q, const VecN<T>& v) {
  const VecN<T> zero = VecN<T>::Zero(p.n());
  return -NetForce(p, q, v, zero) - PotentialGradient(p, q) - p.damping * v;
}

// H(q, p) with p = M(q) qdot: 1/2 qdot^T M qdot + V(q). Units: J.
template <typename T>
T Energy(const PlantParams<T>& p, const VecN<T>& q, const VecN<T>& v) {
  return EnergyOf(p, q.data(), v.data());
}

// The chain's SolveMass: M symmetric positive definite and dense, so the free coordinates'
// block M_ff a_f = F_f is solved by an LDL^T factorisation without pivoting (exact derivatives
// with ceres::Jet; no pivoting is needed for a positive definite matrix), then
// stick_h = F_h - sum_f M_hf a_f.
template <typename T>
void SolveChainMass(int n, const T* M, const T* F, const bool* stuck, T* a, T* stick) {
  int free[kMaxDof];
  int nf = 0;
  for (int i = 0; i < n; ++i) {
    if (stuck != nullptr && stuck[i]) {
      a[i] = T(0.0);
    } else {
      free[nf++] = i;
    }
  }
  T L[kMaxDof * kMaxDof], d[kMaxDof], y[kMaxDof];
  for (int i = 0; i < nf; ++i) {
    for (int j = 0; j <= i; ++j) {
      T s = M[free[i] * n + free[j]];
      for (int k = 0; k < j; ++k) s -= L[i * kMaxDof + k] * L[j * kMaxDof + k] * d[k];
      if (i == j) {
        d[i] = s;
      } else {
        L[i * kMaxDof + j] = s / d[j];
      }
    }
  }
  for (int i = 0; i < nf; ++i) {
    T s = F[free[i]];
    for (int k = 0; k < i; ++k) s -= L[i * kMaxDof + k] * y[k];
    y[i] = s;
  }
  for (int i = nf - 1; i >= 0; --i) {
    T s = y[i] / d[i];
    for (int k = i + 1; k < nf; ++k) s -= L[k * kMaxDof + i] * a[free[k]];
    a[free[i]] = s;
  }
  if (stuck == nullptr) return;
  for (int i = 0; i < n; ++i) {
    if (!stuck[i]) continue;
    T s = F[i];
    for (int k = 0; k < nf; ++k) s -= M[i * n + free[k]] * a[free[k]];
    stick[i] = s;
  }
}

// Solves M a = F - f, where every coordinate with stuck[i] is held: a_i = 0, and its holding
// force f_i = F_i - sum_j M_ij a_j is returned in stick[i]. stuck may be null (nothing held).
// For the block-diagonal M of the 2DSFJ (its links form the only 2 x 2 block) and the single
// axis in closed form; for the chain by SolveChainMass. No pivoting: exact derivatives with
// ceres::Jet.
template <typename T>
void SolveMass(const PlantParams<T>& p, const T* M, const T* F, const bool* stuck, T* a, T* stick) {
  const int n = p.n();
  if (p.family == PlantFamily::kChain) {
    SolveChainMass(n, M, F, stuck, a, stick);
    return;
  }
  const int pi = p.family == PlantFamily::kQuanser2Dsfj ? 0 : -1, pj = pi + 1;
  auto held = [&](int i) { return stuck != nullptr && stuck[i]; };
  for (int i = 0; i < n; ++i) {
    if (i == pi) {
      const int j = pj;
      const T mii = M[i * n + i], mjj = M[j * n + j], mij = M[i * n + j];
      if (!held(i) && !held(j)) {
        const T det = mii * mjj - mij * mij;
        a[i] = (mjj * F[i] - mij * F[j]) / det;
        a[j] = (mii * F[j] - mij * F[i]) / det;
      } else if (held(i) && held(j)) {
        a[i] = a[j] = T(0.0), stick[i] = F[i], stick[j] = F[j];
      } else {
        const int h = held(i) ? i : j, f = held(i) ? j : i;
        a[h] = T(0.0);
        a[f] = F[f] / M[f * n + f];
        stick[h] = F[h] - mij * a[f];
      }
      ++i;  // j = i + 1 is done
    } else if (held(i)) {
      a[i] = T(0.0), stick[i] = F[i];
    } else {
      a[i] = F[i] / M[i * n + i];
    }
  }
}

// The 2DSFJ's DynamicsInto followed by SolveMass, fused and specialised for double: the
// simulator's hot path. It performs the same floating-point operations in the same order as
// the two generic kernels (only the products with the structural zeros of M and of a diagonal
// D are left out, and x + (+-0) = x), so its results are bit for bit theirs (tested). cos q_u2
// and sin q_u2 come from the caller, which computes them once per state.
class Quanser2DsfjKernel {
 public:
  explicit Quanser2DsfjKernel(const PlantParams<double>& p)
      : a12_(p.a1 + p.a2), a2_(p.a2), b_(p.b),
        two_b_(2.0 * p.b), inertia_{p.motor_inertia[0], p.motor_inertia[1]}, spring_{p.spring[0],
                                                                                     p.spring[1]} {
    diagonal_ = true;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        d_[i][j] = p.damping(i, j);
        if (i != j && d_[i][j] != 0.0) diagonal_ = false;
      }
    }
  }

  // qddot for generalized force tau (input, friction and external forces), holding every
  // coordinate with stuck[i] (a_i = 0, holding force in stick[i]); as SolveMass.
  void Accelerations(double c, double s, const double* q, const double* v, const double* tau,
                     const bool* stuck, double* a, double* stick) const {
    double F[4];
    if (diagonal_) {
      for (int i = 0; i < 4; ++i) F[i] = tau[i] - d_[i][i] * v[i];
    } else {
      for (int i = 0; i < 4; ++i) {
        double dv = 0.0;
        for (int j = 0; j < 4; ++j) dv += d_[i][j] * v[j];
        F[i] = tau[i] - dv;
      }
    }
    const double m00 = a12_ + two_b_ * c, m01 = a2_ + b_ * c, m11 = a2_;
    const double bs = b_ * s;
    const double f0 = spring_[0] * (q[0] - q[2]), f1 = spring_[1] * (q[1] - q[3]);
    F[0] += bs * (2.0 * v[0] * v[1] + v[1] * v[1]) - f0;
    F[1] += -bs * v[0] * v[0] - f1;
    F[2] += f0;
    F[3] += f1;
    if (!stuck[0] && !stuck[1]) {
      const double det = m00 * m11 - m01 * m01;
      a[0] = (m11 * F[0] - m01 * F[1]) / det;
      a[1] = (m00 * F[1] - m01 * F[0]) / det;
    } else if (stuck[0] && stuck[1]) {
      a[0] = a[1] = 0.0, stick[0] = F[0], stick[1] = F[1];
    } else {
      const int h = stuck[0] ? 0 : 1, f = stuck[0] ? 1 : 0;
      a[h] = 0.0;
      a[f] = F[f] / (f == 0 ? m00 : m11);
      stick[h] = F[h] - m01 * a[f];
    }
    for (int i = 2; i < 4; ++i) {
      if (stuck[i]) {
        a[i] = 0.0, stick[i] = F[i];
      } else {
        a[i] = F[i] / inertia_[i - 2];
      }
    }
  }

  // H = 1/2 qdot^T M qdot + V (as EnergyOf), with c = cos q_u2.
  double Energy(double c, const double* q, const double* v) const {
    const double m00 = a12_ + two_b_ * c, m01 = a2_ + b_ * c, m11 = a2_;
    double kinetic = 0.0;
    kinetic += 0.5 * v[0] * m00 * v[0];
    kinetic += 0.5 * v[0] * m01 * v[1];
    kinetic += 0.5 * v[1] * m01 * v[0];
    kinetic += 0.5 * v[1] * m11 * v[1];
    kinetic += 0.5 * v[2] * inertia_[0] * v[2];
    kinetic += 0.5 * v[3] * inertia_[1] * v[3];
    const double d0 = q[0] - q[2], d1 = q[1] - q[3];
    return kinetic + 0.5 * (spring_[0] * d0 * d0 + spring_[1] * d1 * d1);
  }

 private:
  double a12_, a2_, b_, two_b_;
  double inertia_[2], spring_[2];
  double d_[4][4];
  bool diagonal_{true};
};

// qddot = M(q)^{-1} NetForce, friction (if any) already inside tau.
template <typename T>
VecN<T> ForwardDynamics(const PlantParams<T>& p, const VecN<T>& q, const VecN<T>& v,
                        const VecN<T>& tau) {
  T M[kMaxDof * kMaxDof], F[kMaxDof];
  DynamicsInto(p, q.data(), v.data(), tau.data(), M, F);
  VecN<T> a(p.n());
  SolveMass<T>(p, M, F, nullptr, a.data(), nullptr);
  return a;
}

// Inverse dynamics: the generalized force tau that produces qddot at (q, qdot).
template <typename T>
VecN<T> InverseDynamics(const PlantParams<T>& p, const VecN<T>& q, const VecN<T>& v,
                        const VecN<T>& a) {
  const VecN<T> zero = VecN<T>::Zero(p.n());
  return MassMatrix(p, q) * a - NetForce(p, q, v, zero);
}

// ---- Named parameters (identification, uncertainty) ------------------------------------------
// One physical parameter of one coordinate, as the plant file and an identify config name it
// ("motor1.coulomb"). Units: the coordinate's force (N m or N) for coulomb, breakaway, offset;
// its velocity (rad/s or m/s) for stribeck_velocity; N m s/rad (N s/m) for viscous (the diagonal
// of D); kg m^2 (kg) for inertia (a 2DSFJ motor's I_i, a single axis' inertia or mass); N m/rad
// for spring_stiffness (the 2DSFJ spring K_s,i between link i and motor i, named on the motor).
enum class ParamKind {
  kCoulomb,
  kBreakaway,
  kStribeckVelocity,
  kOffset,
  kViscous,
  kInertia,
  kSpringStiffness,
  kSpringDamping,
  kPayloadMass,
  kPayloadComX,
  kPayloadComY,
  kPayloadComZ,
  // A chain link's own inertial parameters (the body its joint moves, every link fixed to it
  // lumped in; without the payload): mass (kg), centre of mass (m, the link's frame), rotational
  // inertia about the centre of mass (kg m^2, the link frame's axes). Named on the joint's link
  // coordinate; chain only.
  kLinkMass,
  kLinkComX,
  kLinkComY,
  kLinkComZ,
  kLinkIxx,
  kLinkIxy,
  kLinkIxz,
  kLinkIyy,
  kLinkIyz,
  kLinkIzz
};
// The parameters' names in files and messages (enum_names.hpp).
inline constexpr EnumName<ParamKind> kParamKindNames[] = {
    {ParamKind::kCoulomb, "coulomb"},
    {ParamKind::kBreakaway, "breakaway"},
    {ParamKind::kStribeckVelocity, "stribeck_velocity"},
    {ParamKind::kOffset, "offset"},
    {ParamKind::kViscous, "viscous"},
    {ParamKind::kInertia, "inertia"},
    {ParamKind::kSpringStiffness, "spring_stiffness"},
    {ParamKind::kSpringDamping, "spring_damping"},
    {ParamKind::kPayloadMass, "payload_mass"},
    {ParamKind::kPayloadComX, "payload_com_x"},
    {ParamKind::kPayloadComY, "payload_com_y"},
    {ParamKind::kPayloadComZ, "payload_com_z"},
    {ParamKind::kLinkMass, "link_mass"},
    {ParamKind::kLinkComX, "link_com_x"},
    {ParamKind::kLinkComY, "link_com_y"},
    {ParamKind::kLinkComZ, "link_com_z"},
    {ParamKind::kLinkIxx, "link_ixx"},
    {ParamKind::kLinkIxy, "link_ixy"},
    {ParamKind::kLinkIxz, "link_ixz"},
    {ParamKind::kLinkIyy, "link_iyy"},
    {ParamKind::kLinkIyz, "link_iyz"},
    {ParamKind::kLinkIzz, "link_izz"},
};
// Whether the kind is a link's inertial parameter (kLinkMass .. kLinkIzz).
constexpr bool IsLinkInertial(ParamKind kind) {
  return static_cast<int>(kind) >= static_cast<int>(ParamKind::kLinkMass) &&
         static_cast<int>(kind) <= static_cast<int>(ParamKind::kLinkIzz);
}
// The (row, column) of a link inertia kind in the 3 x 3 tensor (kLinkIxx .. kLinkIzz, the upper
// triangle), and the axis (0, 1, 2) of a centre-of-mass kind in `row`.
struct LinkEntry {
  int row{0}, col{0};
};
constexpr LinkEntry LinkEntryOf(ParamKind kind) {
  switch (kind) {
    case ParamKind::kLinkComX: return {0, 0};
    case ParamKind::kLinkComY: return {1, 0};
    case ParamKind::kLinkComZ: return {2, 0};
    case ParamKind::kLinkIxx: return {0, 0};
    case ParamKind::kLinkIxy: return {0, 1};
    case ParamKind::kLinkIxz: return {0, 2};
    case ParamKind::kLinkIyy: return {1, 1};
    case ParamKind::kLinkIyz: return {1, 2};
    case ParamKind::kLinkIzz: return {2, 2};
    default: return {0, 0};
  }
}
const char* ToString(ParamKind kind);
bool ParseParamKind(const std::string& name, ParamKind& kind);  // false for an unknown name

// direction: 0 for a parameter of both directions of motion (symmetric), +1 or -1 for the level
// of positive or negative motion only (coulomb, breakaway, stribeck_velocity; viscous: the total
// viscous coefficient of that direction, D_cc plus friction's sliding term d_f of the direction).
struct ParameterId {
  int coordinate{0};
  ParamKind kind{ParamKind::kCoulomb};
  int direction{0};
  bool operator==(const ParameterId& o) const {
    return coordinate == o.coordinate && kind == o.kind && direction == o.direction;
  }
};

// Whether the family has this parameter on this coordinate (inertia and spring stiffness only
// on a 2DSFJ motor or the single axis; no spring on a single axis). A chain's coordinates are
// not known from its family: for the chain this checks the kind only, ChainHasParameter the
// coordinate. The chain's named parameters: friction and viscous terms of every coordinate;
// `inertia` (the drive's motor_inertia B = N^2 J_m, link side) of an actuated coordinate;
// `spring_stiffness` and `spring_damping` of a flexible joint, on its motor coordinate; the
// payload (`payload_mass`, `payload_com_x/y/z`) on the last joint's link coordinate; a link's
// inertial parameters (`link_mass`, `link_com_x/y/z`, `link_ixx` .. `link_izz`) on its joint's
// link coordinate. Payload, spring damping, link parameters: chain only.
bool ParameterExists(PlantFamily family, const ParameterId& id);
// The chain's rule of coordinates above (precondition: p.family is kChain, ParameterExists).
bool ChainHasParameter(const PlantParams<double>& p, const ParameterId& id);

// The parameter inside PlantParams (precondition: ParameterExists). A level of negative motion
// (direction -1) is friction's `negative` member (used when the friction is asymmetric); the
// viscous term of one direction is friction's sliding d_f of that direction, the part of the
// direction's total viscous coefficient D_cc + d_f that is its own (moving it moves the total).
template <typename T>
T& ParameterOf(PlantParams<T>& p, const ParameterId& id) {
  const int c = id.coordinate;
  const bool neg = id.direction < 0;
  switch (id.kind) {
    case ParamKind::kCoulomb: return neg ? p.friction[c].negative.coulomb : p.friction[c].coulomb;
    case ParamKind::kBreakaway:
      return neg ? p.friction[c].negative.breakaway : p.friction[c].breakaway;
    case ParamKind::kStribeckVelocity:
      return neg ? p.friction[c].negative.stribeck_velocity : p.friction[c].stribeck_velocity;
    case ParamKind::kOffset: return p.friction[c].offset;
    case ParamKind::kViscous:
      if (id.direction == 0) return p.damping(c, c);
      return neg ? p.friction[c].negative.viscous : p.friction[c].viscous;
    case ParamKind::kInertia:
      if (p.family == PlantFamily::kChain) return p.chain.drives[c - p.chain.l()].motor_inertia;
      return p.family == PlantFamily::kQuanser2Dsfj ? p.motor_inertia[c - 2] : p.inertia;
    case ParamKind::kSpringStiffness:
      if (p.family == PlantFamily::kChain) return p.chain.drives[c - p.chain.l()].stiffness;
      return p.spring[c - 2];
    // A chain's only (a flexible joint's motor coordinate; the tip's link coordinate): the
    // spring's damping lives in D (D_ll, D_mm, D_lm), so this member (0) is not the value, and the
    // payload members say what the tip body holds; identify moves both through SetParameter.
    case ParamKind::kSpringDamping: return p.chain.drives[c - p.chain.l()].spring_damping;
    case ParamKind::kPayloadMass: return p.chain.payload_mass;
    case ParamKind::kPayloadComX: return p.chain.payload_com[0];
    case ParamKind::kPayloadComY: return p.chain.payload_com[1];
    case ParamKind::kPayloadComZ: return p.chain.payload_com[2];
    // The body's member (the payload included on the tip; the upper triangle's entry of a
    // product of inertia): identify's SetParameter sets a link's own value (identify.hpp).
    case ParamKind::kLinkMass:
    case ParamKind::kLinkComX:
    case ParamKind::kLinkComY:
    case ParamKind::kLinkComZ:
    case ParamKind::kLinkIxx:
    case ParamKind::kLinkIxy:
    case ParamKind::kLinkIxz:
    case ParamKind::kLinkIyy:
    case ParamKind::kLinkIyz:
    case ParamKind::kLinkIzz: {
      int j = 0;
      while (j + 1 < p.chain.joints() && p.chain.LinkIndex(j) != c) ++j;
      ChainBody<T>& b = p.chain.chain.bodies[static_cast<std::size_t>(j)];
      const LinkEntry e = LinkEntryOf(id.kind);
      if (id.kind == ParamKind::kLinkMass) return b.mass;
      if (id.kind == ParamKind::kLinkComX || id.kind == ParamKind::kLinkComY ||
          id.kind == ParamKind::kLinkComZ)
        return b.com[e.row];
      return b.inertia(e.row, e.col);
    }
  }
  return p.inertia;  // unreachable
}

// A parameter's standard deviation (a plant file's `standard_deviation`, from identify).
struct ParameterUncertainty {
  ParameterId id;
  double std_dev{0.0};  // the parameter's unit
};

// ---- Plant description (double) ------------------------------------------------------------

// Actuator per input: |u_i| <= limit_i (hard clamp), SI force (N m or N) internally.
struct Actuator {
  Vec limit;                        // N m (N); +inf = unlimited
  Vec force_per_amp;                // N m/A (N/A); 1 when the plant file gives none
  bool force_per_amp_given{false};  // the plant file states force_per_amp (gains in A need it)
};

// Encoder per coordinate: measured = resolution * round(q / resolution); 0 = exact.
struct Encoder {
  Vec resolution;  // rad/count (m/count)
};

struct Plant {
  std::string name;
  PlantParams<double> params;
  std::vector<std::string> coordinates;  // n names, unactuated first
  Actuator actuator;
  Encoder encoder;
  std::vector<ParameterUncertainty> uncertainty;  // empty unless identified

  int n() const { return params.n(); }
  int m() const { return params.m(); }
  int l() const { return n() - m(); }
  // Unit of a position, a force and a velocity of coordinate i, for files and tables.
  const char* PositionUnit() const;
  const char* ForceUnit() const;
  const char* VelocityUnit() const;
  // "motor1.coulomb" and the parameter's unit ("N m"). The key is the plant file's name of the
  // quantity: "mass" for the inertia of a prismatic single axis (kg), else ToString(kind).
  std::string ParameterKey(ParamKind kind) const;
  std::string ParameterName(const ParameterId& id) const;
  std::string ParameterUnit(const ParameterId& id) const;
  bool HasFriction() const;

  // The desired configuration q* for an actuated target q_a*: the assignable equilibrium (5)
  // with grad_{q_u} V(q*) = 0 (for the 2DSFJ q_u* = q_a*). For a chain the links of its flexible
  // joints solve g_u(q_l) + K (q_u - theta*) = 0 by Newton's method from q_u = theta* (exact in
  // one step without gravity); throws NumericalError when that does not converge (a spring too
  // weak for the gravity it holds). From link targets instead: model/equilibrium.hpp.
  Vec Equilibrium(const Vec& qa_star) const;

  // Throws InvalidParameter (key as in the plant file) when a parameter breaks a rule:
  // positive inertias and stiffnesses, symmetric D with non-negative diagonal,
  // 0 <= F_c <= F_s, v_s >= 0, positive limits and force-per-amp, resolution >= 0. A chain (keys
  // as in the overlay, joints.<joint>...): 1 <= n <= kMaxDof and m <= kMaxDof / 2, joints all
  // revolute or all prismatic (one unit per file column), bodies of positive finite mass, a
  // flexible joint's stiffness and motor inertia > 0, a rigid one's motor inertia >= 0, no
  // viscous term in the drives (it is in D), D positive semidefinite, finite gravity.
  void Validate() const;

  // The same plant without dry friction, actuator limits or quantisation: the model the
  // theory covers.
  Plant Ideal() const;
};

// Default Table I plant (no dry friction, no limits, exact encoders).
Plant MakeQuanser2Dsfj();
// Single axis with the given inertia (kg m^2 or kg) and viscous damping (N m s/rad or N s/m).
Plant MakeSingleAxis(JointKind joint, double inertia, double damping);

}  // namespace pbtune
