#include "pbtune/model/chain_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "chain_kernel_ops.hpp"

namespace pbtune {
namespace {

using namespace chain_kernel_ops;  // NOLINT: this file's own small algebra

// The passes are flattened (GCC's flatten: every call inside inlined), so that Rot, RotT and
// Congruence of each kind become straight-line code in the pass.
#define PBTUNE_FLATTEN __attribute__((flatten))

// A rigid-body inertia (m, h, Ibar), Ibar symmetric.
struct Inertia {
  double m;
  V3 h;
  double I[3][3];
};

// X^T I X + own into `to` (serial_chain.hpp's InertiaToParent): u = E^T h,
//   h' = u + m r,  Ibar' = E^T Ibar E + d 1 - (u r^T + r u^T + m r r^T),  d = 2 r.u + m r.r.
template <class R>
inline void ToParent(R rot, const Xform& X, const Inertia& I, const ChainKernel::Body& own,
                     Inertia& to) {
  const V3& r = X.r;
  const V3 u = RotT(rot, X, I.h);
  to.m = own.m + I.m;
  double B[3][3];
  Congruence(rot, X, I.I, B);
  if constexpr (!R::kShift) {
    to.h = Load(own.h) + u;
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) to.I[j][k] = own.Ibar[j][k] + B[j][k];
    return;
  }
  to.h = Load(own.h) + u + I.m * r;
  const double d = 2.0 * Dot(r, u) + I.m * Dot(r, r);
  const double rv[3] = {r.x, r.y, r.z}, uv[3] = {u.x, u.y, u.z};
  for (int j = 0; j < 3; ++j) {
    for (int k = j; k < 3; ++k) {
      double x = own.Ibar[j][k] + B[j][k] - (uv[j] * rv[k] + rv[j] * uv[k] + I.m * rv[j] * rv[k]);
      if (j == k) x += d;
      to.I[j][k] = x;
      to.I[k][j] = x;
    }
  }
}

// X^T (n, f): a force from child to parent coordinates (E^T n + r x E^T f, E^T f).
template <class R>
inline void ForceToParent(R rot, const Xform& X, V3& n, V3& f) {
  f = RotT(rot, X, f);
  n = RotT(rot, X, n);
  if constexpr (R::kShift) n += Cross(X.r, f);
}

// S^T (n, f) with S = (e_z, 0) or (0, e_z).
inline double Project(bool revolute, const V3& n, const V3& f) { return revolute ? n.z : f.z; }

// S_parent^T X^T (n, f) alone: the z component of E^T f or of E^T n + r x E^T f.
template <class R>
inline double ProjectedToParent(R rot, const Xform& X, bool revolute_parent, const V3& n,
                                const V3& f) {
  const V3 fp = RotT(rot, X, f);
  if (!revolute_parent) return fp.z;
  if constexpr (!R::kShift) return RotT(rot, X, n).z;
  return RotT(rot, X, n).z + (X.r.x * fp.y - X.r.y * fp.x);
}

// The joint transforms at q; with `trig`, the sine and cosine of an angle equal bit for bit to
// the one of the call before are taken from it, and the new ones stored.
void Transforms(const std::vector<ChainKernel::Body>& bodies, const double* q, Xform* X,
                ChainTrigCache* trig = nullptr) {
  const int nb = static_cast<int>(bodies.size());
  for (int i = 0; i < nb; ++i) {
    const ChainKernel::Body& b = bodies[i];
    Xform& x = X[i];
    x.r = Load(b.r);
    x.kind = b.kind;
    x.shift = b.shift;
    if (b.revolute) {
      if (trig == nullptr) {
        SinCos(q[i], x.s, x.c);
      } else {
        std::uint64_t bits;
        std::memcpy(&bits, &q[i], sizeof bits);
        if (bits != trig->bits[i]) {
          trig->bits[i] = bits;
          SinCos(q[i], trig->s[i], trig->c[i]);
        }
        x.s = trig->s[i], x.c = trig->c[i];
      }
    } else {
      // The origin moves by q along Rf e_z (row 2 of Rf^T), in parent coordinates.
      x.c = 1.0, x.s = 0.0;
      x.r += q[i] * Load(b.Ef[2]);
    }
    if (b.kind == ChainKernel::kGeneral) {
      // E = Rz(q)^T Rf^T: rows 0 and 1 of Rf^T turn by q, row 2 stays.
      for (int k = 0; k < 3; ++k) {
        x.E[0][k] = x.c * b.Ef[0][k] + x.s * b.Ef[1][k];
        x.E[1][k] = x.c * b.Ef[1][k] - x.s * b.Ef[0][k];
        x.E[2][k] = b.Ef[2][k];
      }
    }
  }
}

// RNEA with qdd = 0 (RBDA table 5.1), its forward pass: the force f_i = I_i a_i + v_i x* I_i v_i
// on each body, gravity as the base's fictitious acceleration -gravity. The recursion carries
// the angular velocity w, the angular acceleration dw and the classical acceleration ac of each
// frame's origin (Luh, Walker and Paul's form; ac = dv + w x v of RBDA's spatial dv):
//   w_i = E w + e_z s,  dw_i = E dw + (E w) x e_z s (revolute; prismatic: w_i = E w, dw_i = E dw),
//   ac_i = E (ac + dw x r + w x (w x r)) (+ 2 (E w) x e_z s prismatic, the Coriolis term).
// With v x v = 0 and Jacobi's identity (w x (h x v) - v x (h x w) = h x (w x v)) the force is
//   f_n = Ibar dw + w x (Ibar w) + h x ac,  f_f = m ac - h x dw - w x (h x w).
PBTUNE_FLATTEN void BodyForces(const std::vector<ChainKernel::Body>& bodies, const Xform* X,
                               const double* qd, const double* gravity, V3* fn, V3* ff) {
  const int nb = static_cast<int>(bodies.size());
  // Body 0, moved from the base at rest: w = e_z s (revolute) or 0, dw = 0, ac = E (-gravity),
  // so w x (Ibar w) = s^2 (-Ibar_yz, Ibar_xz, 0) and w x (h x w) = s^2 (h_x, h_y, 0).
  V3 w{0.0, 0.0, 0.0}, dw{0.0, 0.0, 0.0};
  V3 ac{-gravity[0], -gravity[1], -gravity[2]};
  {
    const ChainKernel::Body& b = bodies[0];
    Dispatch(X[0], [&](auto rot) { ac = Rot(rot, X[0], ac); });
    const V3 h = Load(b.h);
    fn[0] = Cross(h, ac);
    ff[0] = b.m * ac;
    if (b.revolute) {
      const double s = qd[0], ss = s * s;
      w.z = s;
      fn[0] += V3{-ss * b.Ibar[1][2], ss * b.Ibar[0][2], 0.0};
      ff[0] = ff[0] - V3{ss * h.x, ss * h.y, 0.0};
    }
  }
  for (int i = 1; i < nb; ++i) {
    const ChainKernel::Body& b = bodies[i];
    const Xform& x = X[i];
    V3 wi, dwi, aci;
    Dispatch(x, [&](auto rot) {
      wi = Rot(rot, x, w), dwi = Rot(rot, x, dw);
      if constexpr (decltype(rot)::kShift) {
        aci = Rot(rot, x, ac + Cross(dw, x.r) + Cross(w, Cross(w, x.r)));
      } else {
        aci = Rot(rot, x, ac);
      }
    });
    const double s = qd[i];
    const V3 wxs{s * wi.y, -s * wi.x, 0.0};  // (E w) x e_z s
    if (b.revolute) {
      dwi += wxs;
      wi.z += s;
    } else {
      aci += 2.0 * wxs;
    }
    w = wi, dw = dwi, ac = aci;
    const V3 h = Load(b.h);
    fn[i] = Mul(b.Ibar, dw) + Cross(w, Mul(b.Ibar, w)) + Cross(h, ac);
    ff[i] = b.m * ac - Cross(h, dw) - Cross(w, Cross(h, w));
  }
}

// The backward passes, fused: the RNEA's h_i = S_i^T f_i with f_{i-1} += X_i^T f_i, and the
// composite inertias (RBDA table 6.2) I^c_{i-1} = I_{i-1} + X_i^T I^c_i X_i, each in its body's
// joint frame. Of the force across joint 1 only S_0^T X_1^T f_1 is needed.
PBTUNE_FLATTEN void Backward(const std::vector<ChainKernel::Body>& bodies, const Xform* X, V3* fn,
                             V3* ff, double* h, Inertia* Ic) {
  const int nb = static_cast<int>(bodies.size());
  const ChainKernel::Body& last = bodies[nb - 1];
  Ic[nb - 1].m = last.m;
  Ic[nb - 1].h = Load(last.h);
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) Ic[nb - 1].I[j][k] = last.Ibar[j][k];
  double h0 = 0.0;
  for (int i = nb - 1; i > 0; --i) {
    h[i] = Project(bodies[i].revolute, fn[i], ff[i]);
    Dispatch(X[i], [&](auto rot) {
      if (i > 1) {
        ForceToParent(rot, X[i], fn[i], ff[i]);
      } else {
        h0 = ProjectedToParent(rot, X[1], bodies[0].revolute, fn[1], ff[1]);
      }
      ToParent(rot, X[i], Ic[i], bodies[i - 1], Ic[i - 1]);
    });
    if (i > 1) fn[i - 1] += fn[i], ff[i - 1] += ff[i];
  }
  h[0] = Project(bodies[0].revolute, fn[0], ff[0]) + h0;
}

// The CRBA's M from the composite inertias, row-major with leading dimension ld: column i is
// F = I^c_i S_i ((Ibar e_z, e_z x h) revolute, (h x e_z, m e_z) prismatic) taken to each
// parent j - 1 by X_j^T, M_{i, j-1} = S_{j-1}^T F; at joint 1 only the projection is needed.
PBTUNE_FLATTEN void Mass(const std::vector<ChainKernel::Body>& bodies, const Xform* X,
                         const Inertia* Ic, int ld, double* M) {
  const int nb = static_cast<int>(bodies.size());
  for (int i = nb - 1; i >= 0; --i) {
    const Inertia& I = Ic[i];
    V3 fn, ff;
    if (bodies[i].revolute) {
      fn = {I.I[0][2], I.I[1][2], I.I[2][2]};
      ff = {-I.h.y, I.h.x, 0.0};
      M[i * ld + i] = fn.z;
    } else {
      fn = {I.h.y, -I.h.x, 0.0};
      ff = {0.0, 0.0, I.m};
      M[i * ld + i] = I.m;
    }
    for (int j = i; j > 1; --j) {
      Dispatch(X[j], [&](auto rot) { ForceToParent(rot, X[j], fn, ff); });
      M[i * ld + (j - 1)] = M[(j - 1) * ld + i] = Project(bodies[j - 1].revolute, fn, ff);
    }
    if (i > 0) {
      double m0 = 0.0;
      Dispatch(X[1],
               [&](auto rot) { m0 = ProjectedToParent(rot, X[1], bodies[0].revolute, fn, ff); });
      M[i * ld] = M[i] = m0;
    }
  }
}

// g from the composite inertias: g_i = S_i^T I^c_i (0, -gravity in J_i).
PBTUNE_FLATTEN void GravityTerms(const std::vector<ChainKernel::Body>& bodies, const Xform* X,
                                 const Inertia* Ic, const double* gravity, double* g) {
  V3 a{-gravity[0], -gravity[1], -gravity[2]};
  for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
    Dispatch(X[i], [&](auto rot) { a = Rot(rot, X[i], a); });
    g[i] = bodies[i].revolute ? Ic[i].h.x * a.y - Ic[i].h.y * a.x : Ic[i].m * a.z;
  }
}

// 1/2 qd^T M qd + V_gravity by one pass of body velocities: the kinetic energy is
// 1/2 sum_i v_i^T I_i v_i, and V = -sum_i m_i gravity . p_ci with gravity . p_ci = s_i + g_i . c_i
// (s_i = gravity . (origin of J_i), g_i = gravity in J_i): s_i = s_{i-1} + g_{i-1} . r_i.
PBTUNE_FLATTEN double ChainEnergy(const std::vector<ChainKernel::Body>& bodies, const Xform* X,
                                  const double* qd, const double* gravity) {
  V3 w{0.0, 0.0, 0.0}, v{0.0, 0.0, 0.0};
  V3 gi{gravity[0], gravity[1], gravity[2]};
  double s = 0.0, twice_kinetic = 0.0, potential = 0.0;
  for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
    const ChainKernel::Body& b = bodies[i];
    const Xform& x = X[i];
    s += Dot(gi, x.r);
    // v_i = X_i v_{i-1} + S_i qd_i (the base at rest).
    V3 wi{0.0, 0.0, 0.0}, vi{0.0, 0.0, 0.0};
    Dispatch(x, [&](auto rot) {
      gi = Rot(rot, x, gi);
      if (i == 0) return;
      wi = Rot(rot, x, w);
      vi = Rot(rot, x, decltype(rot)::kShift ? v - Cross(x.r, w) : v);
    });
    if (b.revolute) {
      wi.z += qd[i];
    } else {
      vi.z += qd[i];
    }
    w = wi, v = vi;
    const V3 h = Load(b.h);
    // v^T I v = w . (Ibar w + h x v) + v . (m v - h x w).
    twice_kinetic += Dot(w, Mul(b.Ibar, w) + Cross(h, v)) + Dot(v, b.m * v - Cross(h, w));
    potential -= b.m * s + Dot(gi, h);
  }
  return 0.5 * twice_kinetic + potential;
}

// A rotation Ra with Ra e_z = a (a unit): the identity for a = e_z.
Eigen::Matrix3d AxisFrame(const Eigen::Vector3d& a) {
  if (a == Eigen::Vector3d::UnitZ()) return Eigen::Matrix3d::Identity();
  // x' perpendicular to a, from the base axis least aligned with it; y' = a x x'.
  int least = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(a[k]) < std::abs(a[least])) least = k;
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(least);
  const Eigen::Vector3d x = (e - a.dot(e) * a).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = a.cross(x);
  R.col(2) = a;
  return R;
}

// The signed permutation Ef is within kFixedRotationTolerance of (its index), or kGeneral.
int FixedRotationKind(const double (&Ef)[3][3]) {
  for (int K = 0; K < ChainKernel::kFixedRotations; ++K) {
    const SignedPermutation& P = kSignedPermutations[K];
    bool near = true;
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        near = near && std::abs(Ef[j][k] - (k == P.p[j] ? P.s[j] : 0.0)) <=
                           ChainKernel::kFixedRotationTolerance;
    if (near) return K;
  }
  return ChainKernel::kGeneral;
}

// M_ff x = rhs for the rows and columns `free` of M (row-major, nj x nj) by LDL^T without
// pivoting (M is positive definite), with W_ik = L_ik d_k kept so that each term of the
// factorisation is one product. NF > 0: nf == NF, known at compile time (the loops unroll).
template <int NF>
inline void SolveFree(int nf_at_run_time, const double* M, int nj, const int* free,
                      const double* rhs, double* x) {
  const int nf = NF > 0 ? NF : nf_at_run_time;
  double L[kMaxChainDof][kMaxChainDof], W[kMaxChainDof][kMaxChainDof], dinv[kMaxChainDof];
  double y[kMaxChainDof];
  for (int i = 0; i < nf; ++i) {
    const double* row = M + free[i] * nj;
    for (int j = 0; j < i; ++j) {
      double s = row[free[j]];
      for (int k = 0; k < j; ++k) s -= W[i][k] * L[j][k];
      W[i][j] = s, L[i][j] = s * dinv[j];
    }
    double d = row[free[i]];
    for (int k = 0; k < i; ++k) d -= W[i][k] * L[i][k];
    dinv[i] = 1.0 / d;
  }
  for (int i = 0; i < nf; ++i) {
    double s = rhs[i];
    for (int k = 0; k < i; ++k) s -= L[i][k] * y[k];
    y[i] = s;
  }
  for (int i = nf - 1; i >= 0; --i) {
    double s = y[i] * dinv[i];
    for (int k = i + 1; k < nf; ++k) s -= L[k][i] * x[k];
    x[i] = s;
  }
}

}  // namespace

ChainKernel::ChainKernel(const SerialChain<double>& chain) {
  for (int k = 0; k < 3; ++k) gravity_[k] = chain.gravity[k];
  Eigen::Matrix3d Ra_parent = Eigen::Matrix3d::Identity();
  for (const ChainBody<double>& cb : chain.bodies) {
    const Eigen::Vector3d a = cb.axis.normalized();
    const Eigen::Matrix3d Ra = AxisFrame(a);
    Body b{};
    const Eigen::Matrix3d Ef = (Ra_parent.transpose() * cb.origin_rotation * Ra).transpose();
    const Eigen::Vector3d r = Ra_parent.transpose() * cb.origin_translation;
    const Eigen::Vector3d c = Ra.transpose() * cb.com;
    const Eigen::Matrix3d Icom = Ra.transpose() * cb.inertia * Ra;
    const Eigen::Matrix3d Ibar =
        Icom + cb.mass * (c.dot(c) * Eigen::Matrix3d::Identity() - c * c.transpose());
    for (int j = 0; j < 3; ++j) {
      b.r[j] = r[j];
      b.h[j] = cb.mass * c[j];
      for (int k = 0; k < 3; ++k) b.Ef[j][k] = Ef(j, k), b.Ibar[j][k] = Ibar(j, k);
    }
    b.kind = FixedRotationKind(b.Ef);
    if (b.kind != kGeneral) {  // Ef taken as the signed permutation itself
      const SignedPermutation& P = kSignedPermutations[b.kind];
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) b.Ef[j][k] = k == P.p[j] ? P.s[j] : 0.0;
    }
    b.revolute = cb.type == ChainJointType::kRevolute;
    b.shift = !b.revolute || r != Eigen::Vector3d::Zero();
    b.m = cb.mass;
    bodies_.push_back(b);
    Ra_parent = Ra;
  }
}

void ChainKernel::TermsInto(const double* q, const double* qd, double* M, double* h,
                            double* g) const {
  Xform X[kMaxChainDof];
  Inertia Ic[kMaxChainDof];
  V3 fn[kMaxChainDof], ff[kMaxChainDof];
  Transforms(bodies_, q, X);
  BodyForces(bodies_, X, qd, gravity_, fn, ff);
  Backward(bodies_, X, fn, ff, h, Ic);
  Mass(bodies_, X, Ic, dof(), M);
  if (g != nullptr) GravityTerms(bodies_, X, Ic, gravity_, g);
}

double ChainKernel::Energy(const double* q, const double* qd) const {
  Xform X[kMaxChainDof];
  Transforms(bodies_, q, X);
  return ChainEnergy(bodies_, X, qd, gravity_);
}

std::vector<int> ChainKernel::FixedRotationKinds() const {
  std::vector<int> out;
  for (const Body& b : bodies_) out.push_back(b.kind);
  return out;
}

ChainPlantKernel::ChainPlantKernel(const PlantParams<double>& p)
    : chain_(p.chain.chain), n_(p.n()) {
  const ChainPlantParams<double>& c = p.chain;
  Eigen::MatrixXd D = p.damping;  // with the drives' dampings (as PlantFromUrdf moves them)
  for (int j = 0; j < c.joints(); ++j) {
    const ChainJointDrive<double>& d = c.drives[j];
    const int li = c.LinkIndex(j), mi = c.ActuatedIndex(j);
    drives_.push_back({li, mi, d.flexible, d.motor_inertia, d.stiffness});
    link_order_.push_back(j);
    D(li, li) += d.link_viscous;
    if (d.flexible) {
      D(li, li) += d.spring_damping;
      D(mi, mi) += d.motor_viscous + d.spring_damping;
      D(li, mi) -= d.spring_damping;
      D(mi, li) -= d.spring_damping;
    }
  }
  std::sort(link_order_.begin(), link_order_.end(),
            [&](int a, int b) { return drives_[a].link < drives_[b].link; });
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j)
      if (D(i, j) != 0.0) damping_.push_back({i, j, D(i, j)});
}

void ChainPlantKernel::Accelerations(const double* q, const double* v, const double* tau,
                                     const bool* stuck, double* a, double* stick) const {
  const int nj = chain_.dof();
  double ql[kMaxChainDof], vl[kMaxChainDof], h[kMaxChainDof];
  double Mc[kMaxChainDof * kMaxChainDof];
  int g = 0;
  do {  // a chain has a joint (ChainKernel's precondition); GCC cannot tell with a for loop
    ql[g] = q[drives_[g].link], vl[g] = v[drives_[g].link];
  } while (++g < nj);
  Xform X[kMaxChainDof];
  Inertia Ic[kMaxChainDof];
  V3 fn[kMaxChainDof], ff[kMaxChainDof];
  Transforms(chain_.bodies_, ql, X, &trig_);
  BodyForces(chain_.bodies_, X, vl, chain_.gravity_, fn, ff);
  Backward(chain_.bodies_, X, fn, ff, h, Ic);
  Mass(chain_.bodies_, X, Ic, nj, Mc);

  // F = tau - D qd - h - spring (DynamicsInto, ChainPlantDynamicsInto).
  double F[kMaxDof], dv[kMaxDof] = {};
  for (const DampingEntry& e : damping_) dv[e.i] += e.d * v[e.j];
  for (int i = 0; i < n_; ++i) F[i] = tau[i] - dv[i];
  for (int j = 0; j < nj; ++j) {
    const Drive& d = drives_[j];
    const int li = d.link;
    F[li] -= h[j];
    if (d.flexible) {
      const int mi = d.actuated;
      const double spring = d.stiffness * (q[li] - q[mi]);
      F[li] -= spring;
      F[mi] += spring;
      // The motor: B thetadd = F (no coupling in M).
      if (stuck != nullptr && stuck[mi]) {
        a[mi] = 0.0, stick[mi] = F[mi];
      } else {
        a[mi] = F[mi] / d.motor_inertia;
      }
    } else {
      Mc[j * nj + j] += d.motor_inertia;  // the rotor's N^2 J_m (armature)
    }
  }

  // The links' free block by LDL^T without pivoting (SolveChainMass), in plant order.
  int free[kMaxChainDof];
  double rhs[kMaxChainDof], x[kMaxChainDof];
  int nf = 0;
  for (int j : link_order_) {
    const int li = drives_[j].link;
    if (stuck != nullptr && stuck[li]) {
      a[li] = 0.0;
    } else {
      free[nf] = j, rhs[nf] = F[li];
      ++nf;
    }
  }
  switch (nf) {  // the sizes of the shipped arms (and the PUMA's with wrist joints held) unrolled
    case 6: SolveFree<6>(6, Mc, nj, free, rhs, x); break;
    case 5: SolveFree<5>(5, Mc, nj, free, rhs, x); break;
    case 4: SolveFree<4>(4, Mc, nj, free, rhs, x); break;
    case 3: SolveFree<3>(3, Mc, nj, free, rhs, x); break;
    case 2: SolveFree<2>(2, Mc, nj, free, rhs, x); break;
    default: SolveFree<0>(nf, Mc, nj, free, rhs, x);
  }
  for (int i = 0; i < nf; ++i) a[drives_[free[i]].link] = x[i];
  if (stuck == nullptr) return;
  for (int j = 0; j < nj; ++j) {
    const int li = drives_[j].link;
    if (!stuck[li]) continue;
    double s = F[li];
    for (int k = 0; k < nf; ++k) s -= Mc[j * nj + free[k]] * x[k];
    stick[li] = s;
  }
}

double ChainPlantKernel::Energy(const double* q, const double* v) const {
  const int nj = chain_.dof();
  double ql[kMaxChainDof], vl[kMaxChainDof];
  for (int j = 0; j < nj; ++j) ql[j] = q[drives_[j].link], vl[j] = v[drives_[j].link];
  Xform X[kMaxChainDof];
  Transforms(chain_.bodies_, ql, X, &trig_);
  double H = ChainEnergy(chain_.bodies_, X, vl, chain_.gravity_);
  for (const Drive& d : drives_) {
    const double w = v[d.actuated];  // the rotor (a rigid joint's armature spins with the link)
    H += 0.5 * d.motor_inertia * w * w;
    if (d.flexible) {
      const double e = q[d.link] - q[d.actuated];
      H += 0.5 * d.stiffness * e * e;
    }
  }
  return H;
}

}  // namespace pbtune
