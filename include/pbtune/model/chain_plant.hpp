// A plant on a serial chain (model/serial_chain.hpp): every joint rigid, or flexible after Spong
// (M. W. Spong, "Modeling and control of elastic joint robots", J. Dyn. Sys. Meas. Control 109,
// 1987): the motor drives the link through a linear spring, the rotor's kinetic energy is its own
// spin only (Spong's assumption: the rotor's angular velocity due to the links' motion is
// neglected), and the rotor's mass belongs to the links' inertial parameters.
//
// Coordinates (unactuated first, as everywhere in pbtune, plant.hpp):
//   q = (link coordinates of the flexible joints, in joint order;
//        then per joint in joint order its actuated coordinate: the motor of a flexible joint,
//        the link of a rigid one).
// A motor coordinate is expressed on the link side: theta = (motor shaft angle) / N with N the
// gear ratio, so its inertia is B = N^2 J_m and its generalized force is N times the motor torque.
//
//   chain:   M(q_l) qdd_l + C(q_l, qd_l) qd_l + g(q_l) = tau_l - d_l qd_l - K (q_l - theta) - d_s
//   (qd_l - thetad) motor:   B thetadd = u - d_m thetad + K (q_l - theta) + d_s (qd_l - thetad)
//   rigid:   (M(q_l) + diag(B)) qdd_l + C qd_l + g = u - d_l qd_l
//   V(q) = V_gravity(q_l) + 1/2 sum_flexible K (q_l - theta)^2,   H = 1/2 qd^T M qd + V.
//
// Units: per joint type, rad, N m, kg m^2, N m/rad, N m s/rad (revolute) or m, N, kg, N/m, N s/m
// (prismatic). Dry friction per coordinate (friction.hpp) is applied by the simulator, not here.
#pragma once

#include <vector>

#include "pbtune/model/friction.hpp"
#include "pbtune/model/serial_chain.hpp"

namespace pbtune {

template <typename T>
struct ChainJointDrive {
  bool flexible{false};
  T motor_inertia{0.0};   // B = N^2 J_m >= 0 (link side); on a rigid joint it adds to M_ii
  T stiffness{0.0};       // K > 0 on a flexible joint
  T spring_damping{0.0};  // d_s >= 0, damping of the spring (flexible joint)
  T link_viscous{0.0};    // d_l >= 0, on the link coordinate
  T motor_viscous{0.0};   // d_m >= 0, on the motor coordinate (flexible joint)

  template <typename U>
  ChainJointDrive<U> Cast() const {
    return {flexible,          U(motor_inertia), U(stiffness),
            U(spring_damping), U(link_viscous),  U(motor_viscous)};
  }
};

template <typename T>
struct ChainPlantParams {
  SerialChain<T> chain;
  std::vector<ChainJointDrive<T>> drives;  // one per chain joint
  std::vector<DryFriction<T>> friction;    // one per coordinate (the simulator applies it)
  // A payload on the last body (the overlay's `payload`): a point mass (kg) at payload_com (m, the
  // last body's frame). It is ALREADY part of chain's last body (the loader adds it with
  // AddPointMass); these members say how much of that body it is, so that identification can
  // move it (remove the old point mass, add the new one).
  T payload_mass{0.0};
  Vec3<T> payload_com{Vec3<T>::Zero()};

  int joints() const { return chain.dof(); }
  int l() const {
    int k = 0;
    for (const auto& d : drives) k += d.flexible ? 1 : 0;
    return k;
  }
  int m() const { return joints(); }
  int n() const { return l() + m(); }
  // The coordinate of joint j's link, and of its actuated coordinate (its motor when flexible).
  int LinkIndex(int j) const {
    int flexible_before = 0;
    for (int i = 0; i < j; ++i) flexible_before += drives[i].flexible ? 1 : 0;
    return drives[j].flexible ? flexible_before : l() + j;
  }
  int ActuatedIndex(int j) const { return l() + j; }

  template <typename U>
  ChainPlantParams<U> Cast() const {
    ChainPlantParams<U> o;
    o.chain = chain.template Cast<U>();
    for (const auto& d : drives) o.drives.push_back(d.template Cast<U>());
    for (const auto& f : friction) o.friction.push_back(f.template Cast<U>());
    o.payload_mass = U(payload_mass);
    o.payload_com = payload_com.template cast<U>();
    return o;
  }
};

// Adds a point mass `mass` (kg; negative removes one) at `at` (m, the body's frame) to body b:
// the first moment and the rotational inertia about the body's origin add (RBDA eq. 2.63), and
// the centre of mass and the inertia about it follow from the sums.
template <typename T>
void AddPointMass(ChainBody<T>& b, const T& mass, const Vec3<T>& at) {
  const Mat3<T> one = Mat3<T>::Identity();
  const auto about_origin = [&one](const T& m, const Vec3<T>& c) {
    return Mat3<T>(m * (c.dot(c) * one - c * c.transpose()));
  };
  const T total = b.mass + mass;
  const Vec3<T> h = b.mass * b.com + mass * at;
  const Mat3<T> Ibar = b.inertia + about_origin(b.mass, b.com) + about_origin(mass, at);
  b.mass = total;
  b.com = h / total;
  b.inertia = Ibar - about_origin(total, b.com);
}

// M(q) (row-major n x n) and F = tau - C qd - g - grad V_spring - D qd: every force of the
// Lagrangian form but inertia and dry friction, as DynamicsInto of plant.hpp.
template <typename T>
void ChainPlantDynamicsInto(const ChainPlantParams<T>& p, const T* q, const T* v, const T* tau,
                            T* M, T* F) {
  const int nj = p.joints(), n = p.n();
  int link[kMaxChainDof];
  T ql[kMaxChainDof], vl[kMaxChainDof], h[kMaxChainDof], Mc[kMaxChainDof * kMaxChainDof];
  for (int j = 0; j < nj; ++j) {
    link[j] = p.LinkIndex(j);
    ql[j] = q[link[j]], vl[j] = v[link[j]];
  }
  DynamicsTermsInto(p.chain, ql, vl, Mc, h, static_cast<T*>(nullptr));
  for (int i = 0; i < n * n; ++i) M[i] = T(0.0);
  for (int i = 0; i < n; ++i) F[i] = tau[i];
  for (int i = 0; i < nj; ++i) {
    for (int j = 0; j < nj; ++j) M[link[i] * n + link[j]] = Mc[i * nj + j];
  }
  for (int j = 0; j < nj; ++j) {
    const ChainJointDrive<T>& d = p.drives[j];
    const int li = link[j];
    F[li] -= h[j] + d.link_viscous * v[li];
    if (d.flexible) {
      const int mi = p.ActuatedIndex(j);
      M[mi * n + mi] = d.motor_inertia;
      const T spring = d.stiffness * (q[li] - q[mi]) + d.spring_damping * (v[li] - v[mi]);
      F[li] -= spring;
      F[mi] += spring - d.motor_viscous * v[mi];
    } else {
      M[li * n + li] += d.motor_inertia;
    }
  }
}

// H = 1/2 qd^T M qd + V_gravity + V_spring, J.
template <typename T>
T ChainPlantEnergy(const ChainPlantParams<T>& p, const T* q, const T* v) {
  const int nj = p.joints(), n = p.n();
  T M[4 * kMaxChainDof * kMaxChainDof], F[2 * kMaxChainDof], zero[2 * kMaxChainDof],
      ql[kMaxChainDof];
  for (T& z : zero) z = T(0.0);
  ChainPlantDynamicsInto(p, q, zero, zero, M, F);
  T H(0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) H += T(0.5) * v[i] * M[i * n + j] * v[j];
  for (int j = 0; j < nj; ++j) {
    ql[j] = q[p.LinkIndex(j)];
    if (p.drives[j].flexible) {
      const T e = q[p.LinkIndex(j)] - q[p.ActuatedIndex(j)];
      H += T(0.5) * p.drives[j].stiffness * e * e;
    }
  }
  return H + GravityPotential(p.chain, ql);
}

}  // namespace pbtune
