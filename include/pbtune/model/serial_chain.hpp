// Rigid-body dynamics of a serial chain of revolute and prismatic joints on a fixed base, written
// once and templated on the scalar so that ceres::Jet flows through it (identification) as double
// does (simulation). Reference: R. Featherstone, Rigid Body Dynamics Algorithms, Springer 2008
// ("RBDA" below): spatial vectors (chapter 2), the recursive Newton-Euler algorithm (RNEA,
// section 5.3, table 5.1) and the composite-rigid-body algorithm (CRBA, section 6.2, table 6.2).
//
// The chain's equation of motion, q in R^n (rad for revolute, m for prismatic joints):
//
//   M(q) qddot + C(q, qdot) qdot + g(q) = tau,
//   RNEA(q, qdot, qddot) = M qddot + C qdot + g,   so   C qdot + g = RNEA(q, qdot, 0),
//                                                        g        = RNEA(q, 0, 0),
//   M(q) by the CRBA (symmetric positive definite when every body has positive mass).
//
// Kinematics follow URDF: body i's frame is the frame of joint i. At q_i = 0 it sits at
// `origin` in the frame of body i-1 (the base for i = 0); joint i then rotates the body about
// (revolute) or translates it along (prismatic) the unit `axis`, given in body i's frame. Body i's
// inertia (mass, centre of mass, rotational inertia about the centre of mass) is in body i's frame.
// Gravity is a vector in the base frame (m/s^2, e.g. (0, 0, -9.81) with z up).
//
// Members of type T are what identification may estimate (the bodies' inertial parameters);
// geometry and gravity are plain doubles. Fixed joints are not part of this model: a loader lumps
// a body attached by a fixed joint into its parent (see io/urdf_plant.hpp).
//
// Spatial vectors are kept as pairs of 3-vectors (angular part first, as in RBDA): a motion
// vector (w, v), a force vector (n, f). A transform X from frame A to frame B is stored as
// (E, r): E rotates A coordinates into B coordinates, r is B's origin in A coordinates
// (RBDA section 2.8, eq. 2.24 / table 2.2 "X = rot(E) xlt(r)").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cmath>
#include <string>
#include <vector>

namespace pbtune {

enum class ChainJointType { kRevolute, kPrismatic };

// The largest number of joints (the algorithms' work arrays are fixed-size: no allocation on the
// simulator's hot path). Loaders check it.
constexpr int kMaxChainDof = 16;

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

// One joint of the chain and the body it moves.
template <typename T>
struct ChainBody {
  std::string joint;  // the joint's name (URDF joint name)
  ChainJointType type{ChainJointType::kRevolute};
  Eigen::Vector3d axis{0.0, 0.0, 1.0};  // unit vector, body frame
  Eigen::Matrix3d origin_rotation{
      Eigen::Matrix3d::Identity()};  // body frame axes in the parent frame
  Eigen::Vector3d origin_translation{
      Eigen::Vector3d::Zero()};          // m, body origin in the parent frame
  T mass{1.0};                           // kg, > 0
  Vec3<T> com{Vec3<T>::Zero()};          // m, centre of mass in the body frame
  Mat3<T> inertia{Mat3<T>::Identity()};  // kg m^2, about the centre of mass, body-frame axes

  template <typename U>
  ChainBody<U> Cast() const {
    ChainBody<U> o;
    o.joint = joint, o.type = type, o.axis = axis;
    o.origin_rotation = origin_rotation, o.origin_translation = origin_translation;
    o.mass = U(mass);
    o.com = com.template cast<U>();
    o.inertia = inertia.template cast<U>();
    return o;
  }
};

template <typename T>
struct SerialChain {
  std::vector<ChainBody<T>> bodies;          // base to tip; joint i moves body i
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // m/s^2, base frame

  int dof() const { return static_cast<int>(bodies.size()); }

  template <typename U>
  SerialChain<U> Cast() const {
    SerialChain<U> o;
    for (const auto& b : bodies) o.bodies.push_back(b.template Cast<U>());
    o.gravity = gravity;
    return o;
  }
};

namespace chain_detail {

// Rigid-body inertia in a frame: mass m, first moment h = m c, rotational inertia Ibar about the
// frame's origin (RBDA eq. 2.63 and appendix A.2: I = [Ibar, hx; hx^T, m 1]).
template <typename T>
struct RigidInertia {
  T m;
  Vec3<T> h;
  Mat3<T> Ibar;
};

template <typename T>
struct Transform {
  Mat3<T> E;  // parent coordinates -> child coordinates
  Vec3<T> r;  // child origin, parent coordinates
};

// The inertia of body b in its own frame: Ibar = I_c + m (c^T c 1 - c c^T) (parallel axes).
template <typename T>
RigidInertia<T> BodyInertia(const ChainBody<T>& b) {
  RigidInertia<T> I;
  I.m = b.mass;
  I.h = b.mass * b.com;
  I.Ibar =
      b.inertia + b.mass * (b.com.dot(b.com) * Mat3<T>::Identity() - b.com * b.com.transpose());
  return I;
}

// Transform from body i-1's frame to body i's frame at joint position qi (RBDA section 4.1: X_i =
// X_J(q_i) X_T,i).
template <typename T>
Transform<T> JointTransform(const ChainBody<T>& b, const T& qi) {
  using std::cos;
  using std::sin;
  Transform<T> X;
  const Mat3<T> Rt = b.origin_rotation.template cast<T>();  // body axes at q = 0, parent coords
  const Vec3<T> a = b.axis.template cast<T>();
  if (b.type == ChainJointType::kRevolute) {
    // Rodrigues: R(a, q) = cos q 1 + sin q [a]x + (1 - cos q) a a^T; the body's axes in parent
    // coordinates are Rt R(a, q), so E = (Rt R)^T = R^T Rt^T.
    const T c = cos(qi), s = sin(qi);
    Mat3<T> ax;
    ax << T(0.0), -a[2], a[1], a[2], T(0.0), -a[0], -a[1], a[0], T(0.0);
    const Mat3<T> R = c * Mat3<T>::Identity() + s * ax + (T(1.0) - c) * (a * a.transpose());
    X.E = R.transpose() * Rt.transpose();
    X.r = b.origin_translation.template cast<T>();
  } else {
    X.E = Rt.transpose();
    X.r = b.origin_translation.template cast<T>() + Rt * a * qi;
  }
  return X;
}

// X m: a motion vector (w, v) from parent to child coordinates: (E w, E (v - r x w)).
template <typename T>
void MotionToChild(const Transform<T>& X, const Vec3<T>& w, const Vec3<T>& v, Vec3<T>& wo,
                   Vec3<T>& vo) {
  wo = X.E * w;
  vo = X.E * (v - X.r.cross(w));
}

// X^T f: a force vector (n, f) from child to parent coordinates: (E^T n + r x E^T f, E^T f).
template <typename T>
void ForceToParent(const Transform<T>& X, const Vec3<T>& n, const Vec3<T>& f, Vec3<T>& no,
                   Vec3<T>& fo) {
  fo = X.E.transpose() * f;
  no = X.E.transpose() * n + X.r.cross(fo);
}

// I m = (Ibar w + h x v, m v - h x w).
template <typename T>
void Apply(const RigidInertia<T>& I, const Vec3<T>& w, const Vec3<T>& v, Vec3<T>& n, Vec3<T>& f) {
  n = I.Ibar * w + I.h.cross(v);
  f = I.m * v - I.h.cross(w);
}

// X^T I X: an inertia from child to parent coordinates (u = E^T h):
//   h' = u + m r,  Ibar' = E^T Ibar E + 2 (r . u) 1 - u r^T - r u^T + m (r^T r 1 - r r^T).
template <typename T>
RigidInertia<T> InertiaToParent(const Transform<T>& X, const RigidInertia<T>& I) {
  RigidInertia<T> o;
  const Vec3<T>& r = X.r;
  const Vec3<T> u = X.E.transpose() * I.h;
  o.m = I.m;
  o.h = u + I.m * r;
  // E^T Ibar E with one product kept (A = Ibar E), then the symmetric terms entry by entry:
  // Ibar'_jk = (E^T A)_jk + d delta_jk - (u_j r_k + r_j u_k + m r_j r_k), d = 2 r.u + m r.r.
  const Mat3<T> A = I.Ibar * X.E;
  const T d = T(2.0) * r.dot(u) + I.m * r.dot(r);
  for (int j = 0; j < 3; ++j) {
    for (int k = j; k < 3; ++k) {
      T x = X.E.col(j).dot(A.col(k)) - (u[j] * r[k] + r[j] * u[k] + I.m * r[j] * r[k]);
      if (j == k) x += d;
      o.Ibar(j, k) = x;
      o.Ibar(k, j) = x;
    }
  }
  return o;
}

// S^T f for the joint's motion subspace S = (a, 0) (revolute) or (0, a) (prismatic).
template <typename T>
T Project(const ChainBody<T>& b, const Vec3<T>& n, const Vec3<T>& f) {
  const Vec3<T> a = b.axis.template cast<T>();
  return b.type == ChainJointType::kRevolute ? a.dot(n) : a.dot(f);
}

}  // namespace chain_detail

namespace chain_detail {

// Every body's inertia in its own frame (computed once per evaluation and shared by the passes).
template <typename T>
void BodyInertias(const SerialChain<T>& chain, RigidInertia<T>* I) {
  for (int i = 0; i < chain.dof(); ++i) I[i] = BodyInertia(chain.bodies[i]);
}

// The RNEA's passes on transforms X and body inertias I computed once per state (RBDA table 5.1,
// c_J = 0 for these joints). a0 = -gravity (or 0): the fictitious base acceleration.
template <typename T>
void Rnea(const SerialChain<T>& chain, const Transform<T>* X, const RigidInertia<T>* I, const T* qd,
          const T* qdd, const Vec3<T>& a0, T* tau) {
  const int n = chain.dof();
  Vec3<T> fn[kMaxChainDof], ff[kMaxChainDof];
  Vec3<T> w = Vec3<T>::Zero(), v = Vec3<T>::Zero(), dw = Vec3<T>::Zero(), dv = a0;
  for (int i = 0; i < n; ++i) {
    const ChainBody<T>& b = chain.bodies[i];
    Vec3<T> wi, vi, dwi, dvi;
    MotionToChild(X[i], w, v, wi, vi);
    MotionToChild(X[i], dw, dv, dwi, dvi);
    const Vec3<T> a = b.axis.template cast<T>();
    // v_i = X v_{i-1} + S qd_i;  a_i = X a_{i-1} + S qdd_i + v_i x S qd_i.
    const Vec3<T> vJ = a * (qd ? qd[i] : T(0.0));
    const Vec3<T> aJ = a * (qdd ? qdd[i] : T(0.0));
    if (b.type == ChainJointType::kRevolute) {
      wi += vJ;
      dwi += aJ + wi.cross(vJ);
      dvi += vi.cross(vJ);
    } else {
      vi += vJ;
      dvi += aJ + wi.cross(vJ);
    }
    w = wi, v = vi, dw = dwi, dv = dvi;
    // f_i = I_i a_i + v_i x* I_i v_i, with v x* (n, f) = (w x n + v x f, w x f).
    Vec3<T> n1, f1;
    Apply(I[i], dw, dv, n1, f1);
    if (qd) {
      Vec3<T> n2, f2;
      Apply(I[i], w, v, n2, f2);
      n1 += w.cross(n2) + v.cross(f2);
      f1 += w.cross(f2);
    }
    fn[i] = n1, ff[i] = f1;
  }
  for (int i = n - 1; i >= 0; --i) {
    tau[i] = Project(chain.bodies[i], fn[i], ff[i]);
    if (i > 0) {
      Vec3<T> np, fp;
      ForceToParent(X[i], fn[i], ff[i], np, fp);
      fn[i - 1] += np, ff[i - 1] += fp;
    }
  }
}

// The composite inertias I^c_i of bodies i..n-1, each in body i's frame (RBDA table 6.2).
template <typename T>
void CompositeInertias(const SerialChain<T>& chain, const Transform<T>* X, const RigidInertia<T>* I,
                       RigidInertia<T>* Ic) {
  const int n = chain.dof();
  for (int i = 0; i < n; ++i) Ic[i] = I[i];
  for (int i = n - 1; i > 0; --i) {
    const RigidInertia<T> up = InertiaToParent(X[i], Ic[i]);
    Ic[i - 1].m += up.m, Ic[i - 1].h += up.h, Ic[i - 1].Ibar += up.Ibar;
  }
}

// The CRBA on transforms X and composite inertias Ic (RBDA table 6.2).
template <typename T>
void Crba(const SerialChain<T>& chain, const Transform<T>* X, const RigidInertia<T>* Ic, T* M) {
  const int n = chain.dof();
  for (int i = n - 1; i >= 0; --i) {
    // F = I^c_i S_i, M_ii = S_i^T F; then F travels to the base, M_ij = S_j^T F.
    const ChainBody<T>& b = chain.bodies[i];
    const Vec3<T> a = b.axis.template cast<T>();
    Vec3<T> fn, ff;
    if (b.type == ChainJointType::kRevolute) {  // I (a, 0) = (Ibar a, -h x a)
      fn = Ic[i].Ibar * a;
      ff = a.cross(Ic[i].h);
    } else {  // I (0, a) = (h x a, m a)
      fn = Ic[i].h.cross(a);
      ff = Ic[i].m * a;
    }
    M[i * n + i] = Project(b, fn, ff);
    for (int j = i; j > 0; --j) {
      Vec3<T> np, fp;
      ForceToParent(X[j], fn, ff, np, fp);
      fn = np, ff = fp;
      M[i * n + (j - 1)] = M[(j - 1) * n + i] = Project(chain.bodies[j - 1], fn, ff);
    }
  }
}

// g(q) from the composite inertias: at rest every body has the base's fictitious acceleration
// (0, -gravity), so the force across joint i is I^c_i (0, a_i) = (h x a_i, m a_i) with a_i =
// -gravity in body i's coordinates, and g_i = S_i^T of it (the RNEA's g without its passes).
template <typename T>
void GravityFromComposites(const SerialChain<T>& chain, const Transform<T>* X,
                           const RigidInertia<T>* Ic, T* g) {
  Vec3<T> a = -chain.gravity.template cast<T>();
  for (int i = 0; i < chain.dof(); ++i) {
    a = X[i].E * a;
    const Vec3<T> axis = chain.bodies[i].axis.template cast<T>();
    g[i] = chain.bodies[i].type == ChainJointType::kRevolute ? axis.dot(Ic[i].h.cross(a))
                                                             : axis.dot(Ic[i].m * a);
  }
}

template <typename T>
void Transforms(const SerialChain<T>& chain, const T* q, Transform<T>* X) {
  for (int i = 0; i < chain.dof(); ++i) X[i] = JointTransform(chain.bodies[i], q[i]);
}

}  // namespace chain_detail

// RNEA (RBDA table 5.1), fixed base, gravity as a fictitious base acceleration a_0 = (0, -g):
// tau = M(q) qdd + C(q, qd) qd + g(q). q, qd, qdd, tau: arrays of chain.dof() entries; N m
// (revolute) or N (prismatic). With gravity = false the gravity term is left out.
template <typename T>
void InverseDynamicsInto(const SerialChain<T>& chain, const T* q, const T* qd, const T* qdd, T* tau,
                         bool gravity = true) {
  chain_detail::Transform<T> X[kMaxChainDof];
  chain_detail::RigidInertia<T> I[kMaxChainDof];
  chain_detail::Transforms(chain, q, X);
  chain_detail::BodyInertias(chain, I);
  const Vec3<T> a0 = gravity ? Vec3<T>(-chain.gravity.template cast<T>()) : Vec3<T>::Zero();
  chain_detail::Rnea(chain, X, I, qd, qdd, a0, tau);
}

// CRBA (RBDA table 6.2): the joint-space inertia matrix M(q), row-major n x n into M.
template <typename T>
void MassMatrixInto(const SerialChain<T>& chain, const T* q, T* M) {
  chain_detail::Transform<T> X[kMaxChainDof];
  chain_detail::RigidInertia<T> I[kMaxChainDof], Ic[kMaxChainDof];
  chain_detail::Transforms(chain, q, X);
  chain_detail::BodyInertias(chain, I);
  chain_detail::CompositeInertias(chain, X, I, Ic);
  chain_detail::Crba(chain, X, Ic, M);
}

// C(q, qd) qd + g(q) = RNEA(q, qd, 0): every force but inertia's, N m (N).
template <typename T>
void BiasForcesInto(const SerialChain<T>& chain, const T* q, const T* qd, T* h) {
  InverseDynamicsInto(chain, q, qd, static_cast<const T*>(nullptr), h, true);
}

// g(q) = RNEA(q, 0, 0), N m (N), computed from the composite inertias (GravityFromComposites).
template <typename T>
void GravityInto(const SerialChain<T>& chain, const T* q, T* g) {
  chain_detail::Transform<T> X[kMaxChainDof];
  chain_detail::RigidInertia<T> I[kMaxChainDof], Ic[kMaxChainDof];
  chain_detail::Transforms(chain, q, X);
  chain_detail::BodyInertias(chain, I);
  chain_detail::CompositeInertias(chain, X, I, Ic);
  chain_detail::GravityFromComposites(chain, X, Ic, g);
}

// M(q), C(q, qd) qd + g(q) and (when g is not null) g(q) at one state, with one set of joint
// transforms (one sine and cosine per revolute joint), body inertias and composite inertias: what
// a simulator step needs (the same numbers as the three functions above, bit for bit).
template <typename T>
void DynamicsTermsInto(const SerialChain<T>& chain, const T* q, const T* qd, T* M, T* h, T* g) {
  chain_detail::Transform<T> X[kMaxChainDof];
  chain_detail::RigidInertia<T> I[kMaxChainDof], Ic[kMaxChainDof];
  chain_detail::Transforms(chain, q, X);
  chain_detail::BodyInertias(chain, I);
  chain_detail::CompositeInertias(chain, X, I, Ic);
  chain_detail::Crba(chain, X, Ic, M);
  const Vec3<T> a0 = -chain.gravity.template cast<T>();
  chain_detail::Rnea(chain, X, I, qd, static_cast<const T*>(nullptr), a0, h);
  if (g != nullptr) chain_detail::GravityFromComposites(chain, X, Ic, g);
}

// Potential energy of gravity, V = -sum_i m_i g . p_ci (J), with p_ci body i's centre of mass in
// the base frame; g(q) = grad V. And the kinetic energy 1/2 qd^T M qd (J).
template <typename T>
T GravityPotential(const SerialChain<T>& chain, const T* q) {
  using namespace chain_detail;
  Mat3<T> R = Mat3<T>::Identity();  // body axes in base coordinates
  Vec3<T> p = Vec3<T>::Zero();      // body origin in base coordinates
  T V(0.0);
  const Vec3<T> g = chain.gravity.template cast<T>();
  for (int i = 0; i < chain.dof(); ++i) {
    const Transform<T> X = JointTransform(chain.bodies[i], q[i]);
    p = p + R * X.r;
    R = R * X.E.transpose();
    V -= chain.bodies[i].mass * g.dot(p + R * chain.bodies[i].com);
  }
  return V;
}

}  // namespace pbtune
