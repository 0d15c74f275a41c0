#include "pbtune/model/chain_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace pbtune {
namespace {

// Plain 3-vectors and the few operations the passes need, all inline: the profile of the
// templated path showed its small Eigen helpers as separate calls.
struct V3 {
  double x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3& operator+=(V3& a, const V3& b) { return a = a + b; }
inline double Dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 Cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 Load(const double* p) { return {p[0], p[1], p[2]}; }

// A joint transform X = (E, r): E parent -> child coordinates, r the child's origin in the
// parent's coordinates (serial_chain.hpp's Transform).
struct Xform {
  double E[3][3];
  V3 r;
};
inline V3 Mul(const double (&E)[3][3], const V3& w) {
  return {E[0][0] * w.x + E[0][1] * w.y + E[0][2] * w.z,
          E[1][0] * w.x + E[1][1] * w.y + E[1][2] * w.z,
          E[2][0] * w.x + E[2][1] * w.y + E[2][2] * w.z};
}
inline V3 MulT(const double (&E)[3][3], const V3& f) {
  return {E[0][0] * f.x + E[1][0] * f.y + E[2][0] * f.z,
          E[0][1] * f.x + E[1][1] * f.y + E[2][1] * f.z,
          E[0][2] * f.x + E[1][2] * f.y + E[2][2] * f.z};
}

// A rigid-body inertia (m, h, Ibar), Ibar symmetric.
struct Inertia {
  double m;
  V3 h;
  double I[3][3];
};

inline Inertia InertiaOf(const ChainKernel::Body& b) {
  Inertia o;
  o.m = b.m;
  o.h = Load(b.h);
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) o.I[j][k] = b.Ibar[j][k];
  return o;
}

// I (w, v) = (Ibar w + h x v, m v - h x w), of a body's own inertia.
inline void Apply(const ChainKernel::Body& b, const V3& w, const V3& v, V3& n, V3& f) {
  const V3 h = Load(b.h);
  n = Mul(b.Ibar, w) + Cross(h, v);
  f = b.m * v - Cross(h, w);
}

// X^T I X added to `to` (serial_chain.hpp's InertiaToParent): u = E^T h,
//   h' = u + m r,  Ibar' = E^T Ibar E + d 1 - (u r^T + r u^T + m r r^T),  d = 2 r.u + m r.r.
inline void AddToParent(const Xform& X, const Inertia& I, Inertia& to) {
  const V3& r = X.r;
  const V3 u = MulT(X.E, I.h);
  to.m += I.m;
  to.h += u + I.m * r;
  double A[3][3];  // Ibar E
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k)
      A[j][k] = I.I[j][0] * X.E[0][k] + I.I[j][1] * X.E[1][k] + I.I[j][2] * X.E[2][k];
  const double d = 2.0 * Dot(r, u) + I.m * Dot(r, r);
  const double rv[3] = {r.x, r.y, r.z}, uv[3] = {u.x, u.y, u.z};
  for (int j = 0; j < 3; ++j) {
    for (int k = j; k < 3; ++k) {
      double x = X.E[0][j] * A[0][k] + X.E[1][j] * A[1][k] + X.E[2][j] * A[2][k] -
                 (uv[j] * rv[k] + rv[j] * uv[k] + I.m * rv[j] * rv[k]);
      if (j == k) x += d;
      to.I[j][k] += x;
      if (k != j) to.I[k][j] += x;
    }
  }
}

// X^T (n, f): a force from child to parent coordinates (E^T n + r x E^T f, E^T f).
inline void ForceToParent(const Xform& X, V3& n, V3& f) {
  f = MulT(X.E, f);
  n = MulT(X.E, n) + Cross(X.r, f);
}

// S^T (n, f) with S = (e_z, 0) or (0, e_z).
inline double Project(bool revolute, const V3& n, const V3& f) { return revolute ? n.z : f.z; }

void Transforms(const std::vector<ChainKernel::Body>& bodies, const double* q, Xform* X) {
  const int nb = static_cast<int>(bodies.size());
  for (int i = 0; i < nb; ++i) {
    const ChainKernel::Body& b = bodies[i];
    Xform& x = X[i];
    x.r = Load(b.r);
    if (b.revolute) {
      // E = Rz(q)^T Rf^T: rows 0 and 1 of Rf^T turn by q, row 2 stays.
      const double c = std::cos(q[i]), s = std::sin(q[i]);
      for (int k = 0; k < 3; ++k) {
        x.E[0][k] = c * b.Ef[0][k] + s * b.Ef[1][k];
        x.E[1][k] = c * b.Ef[1][k] - s * b.Ef[0][k];
        x.E[2][k] = b.Ef[2][k];
      }
    } else {
      // E = Rf^T; the origin moves by q along Rf e_z (row 2 of Rf^T), in parent coordinates.
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) x.E[j][k] = b.Ef[j][k];
      x.r += q[i] * Load(b.Ef[2]);
    }
  }
}

// RNEA with qdd = 0 (RBDA table 5.1): h = C(q, qd) qd + g(q), gravity as the base's fictitious
// acceleration a0 = -gravity.
void Bias(const std::vector<ChainKernel::Body>& bodies, const Xform* X, const double* qd,
          const double* gravity, double* h) {
  const int nb = static_cast<int>(bodies.size());
  V3 fn[kMaxChainDof], ff[kMaxChainDof];
  V3 w{0.0, 0.0, 0.0}, v{0.0, 0.0, 0.0}, dw{0.0, 0.0, 0.0};
  V3 dv{-gravity[0], -gravity[1], -gravity[2]};
  for (int i = 0; i < nb; ++i) {
    const ChainKernel::Body& b = bodies[i];
    const Xform& x = X[i];
    // v_i = X v_{i-1} + S qd_i;  a_i = X a_{i-1} + v_i x S qd_i (the base is at rest).
    V3 wi{0.0, 0.0, 0.0}, vi{0.0, 0.0, 0.0}, dwi{0.0, 0.0, 0.0}, dvi = Mul(x.E, dv);
    if (i > 0) {
      wi = Mul(x.E, w), vi = Mul(x.E, v - Cross(x.r, w));
      dwi = Mul(x.E, dw), dvi = Mul(x.E, dv - Cross(x.r, dw));
    }
    const double s = qd[i];
    if (b.revolute) {
      // (w + e_z s) x e_z s = s (w_y, -w_x, 0).
      dwi += V3{s * wi.y, -s * wi.x, 0.0};
      dvi += V3{s * vi.y, -s * vi.x, 0.0};
      wi.z += s;
    } else {
      dvi += V3{s * wi.y, -s * wi.x, 0.0};
      vi.z += s;
    }
    w = wi, v = vi, dw = dwi, dv = dvi;
    // f_i = I_i a_i + v_i x* I_i v_i, v x* (n, f) = (w x n + v x f, w x f).
    V3 n1, f1, n2, f2;
    Apply(b, dw, dv, n1, f1);
    Apply(b, w, v, n2, f2);
    fn[i] = n1 + Cross(w, n2) + Cross(v, f2);
    ff[i] = f1 + Cross(w, f2);
  }
  for (int i = nb - 1; i >= 0; --i) {
    h[i] = Project(bodies[i].revolute, fn[i], ff[i]);
    if (i > 0) {
      ForceToParent(X[i], fn[i], ff[i]);
      fn[i - 1] += fn[i], ff[i - 1] += ff[i];
    }
  }
}

// Composite inertias (RBDA table 6.2), each in its body's joint frame.
void Composites(const std::vector<ChainKernel::Body>& bodies, const Xform* X, Inertia* Ic) {
  const int nb = static_cast<int>(bodies.size());
  for (int i = 0; i < nb; ++i) Ic[i] = InertiaOf(bodies[i]);
  for (int i = nb - 1; i > 0; --i) AddToParent(X[i], Ic[i], Ic[i - 1]);
}

// The CRBA's M from the composite inertias, row-major with leading dimension ld.
void Mass(const std::vector<ChainKernel::Body>& bodies, const Xform* X, const Inertia* Ic, int ld,
          double* M) {
  const int nb = static_cast<int>(bodies.size());
  for (int i = nb - 1; i >= 0; --i) {
    // F = I^c_i S_i: (Ibar e_z, e_z x h) revolute, (h x e_z, m e_z) prismatic.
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
    for (int j = i; j > 0; --j) {
      ForceToParent(X[j], fn, ff);
      M[i * ld + (j - 1)] = M[(j - 1) * ld + i] = Project(bodies[j - 1].revolute, fn, ff);
    }
  }
}

// g from the composite inertias: g_i = S_i^T I^c_i (0, -gravity in J_i).
void GravityTerms(const std::vector<ChainKernel::Body>& bodies, const Xform* X, const Inertia* Ic,
                  const double* gravity, double* g) {
  V3 a{-gravity[0], -gravity[1], -gravity[2]};
  for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
    a = Mul(X[i].E, a);
    g[i] = bodies[i].revolute ? Ic[i].h.x * a.y - Ic[i].h.y * a.x : Ic[i].m * a.z;
  }
}

// 1/2 qd^T M qd + V_gravity by one pass of body velocities: the kinetic energy is
// 1/2 sum_i v_i^T I_i v_i, and V = -sum_i m_i gravity . p_ci with gravity . p_ci = s_i + g_i . c_i
// (s_i = gravity . (origin of J_i), g_i = gravity in J_i): s_i = s_{i-1} + g_{i-1} . r_i.
double ChainEnergy(const std::vector<ChainKernel::Body>& bodies, const Xform* X, const double* qd,
                   const double* gravity) {
  V3 w{0.0, 0.0, 0.0}, v{0.0, 0.0, 0.0};
  V3 gi{gravity[0], gravity[1], gravity[2]};
  double s = 0.0, twice_kinetic = 0.0, potential = 0.0;
  for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
    const ChainKernel::Body& b = bodies[i];
    const Xform& x = X[i];
    s += Dot(gi, x.r);
    gi = Mul(x.E, gi);
    V3 wi = Mul(x.E, w), vi = Mul(x.E, v - Cross(x.r, w));
    if (b.revolute) {
      wi.z += qd[i];
    } else {
      vi.z += qd[i];
    }
    w = wi, v = vi;
    V3 n, f;
    Apply(b, w, v, n, f);
    twice_kinetic += Dot(w, n) + Dot(v, f);
    potential -= b.m * s + Dot(gi, Load(b.h));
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
    b.revolute = cb.type == ChainJointType::kRevolute;
    b.m = cb.mass;
    bodies_.push_back(b);
    Ra_parent = Ra;
  }
}

void ChainKernel::TermsInto(const double* q, const double* qd, double* M, double* h,
                            double* g) const {
  Xform X[kMaxChainDof];
  Inertia Ic[kMaxChainDof];
  Transforms(bodies_, q, X);
  Composites(bodies_, X, Ic);
  Mass(bodies_, X, Ic, dof(), M);
  Bias(bodies_, X, qd, gravity_, h);
  if (g != nullptr) GravityTerms(bodies_, X, Ic, gravity_, g);
}

double ChainKernel::Energy(const double* q, const double* qd) const {
  Xform X[kMaxChainDof];
  Transforms(bodies_, q, X);
  return ChainEnergy(bodies_, X, qd, gravity_);
}

ChainPlantKernel::ChainPlantKernel(const PlantParams<double>& p)
    : chain_(p.chain.chain), n_(p.n()) {
  const ChainPlantParams<double>& c = p.chain;
  for (int j = 0; j < c.joints(); ++j) {
    const ChainJointDrive<double>& d = c.drives[j];
    drives_.push_back({c.LinkIndex(j), c.ActuatedIndex(j), d.flexible, d.motor_inertia, d.stiffness,
                       d.spring_damping, d.link_viscous, d.motor_viscous});
    link_order_.push_back(j);
  }
  std::sort(link_order_.begin(), link_order_.end(),
            [&](int a, int b) { return drives_[a].link < drives_[b].link; });
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j)
      if (p.damping(i, j) != 0.0) damping_.push_back({i, j, p.damping(i, j)});
}

void ChainPlantKernel::Accelerations(const double* q, const double* v, const double* tau,
                                     const bool* stuck, double* a, double* stick) const {
  const int nj = chain_.dof();
  double ql[kMaxChainDof], vl[kMaxChainDof], h[kMaxChainDof];
  double Mc[kMaxChainDof * kMaxChainDof];
  for (int j = 0; j < nj; ++j) ql[j] = q[drives_[j].link], vl[j] = v[drives_[j].link];
  Xform X[kMaxChainDof];
  Inertia Ic[kMaxChainDof];
  Transforms(chain_.bodies_, ql, X);
  Composites(chain_.bodies_, X, Ic);
  Mass(chain_.bodies_, X, Ic, nj, Mc);
  Bias(chain_.bodies_, X, vl, chain_.gravity_, h);

  // F = tau - D qd - h - spring (DynamicsInto, ChainPlantDynamicsInto).
  double F[kMaxDof];
  for (int i = 0; i < n_; ++i) F[i] = tau[i];
  {
    double dv[kMaxDof] = {};
    for (const DampingEntry& e : damping_) dv[e.i] += e.d * v[e.j];
    for (int i = 0; i < n_; ++i) F[i] -= dv[i];
  }
  for (int j = 0; j < nj; ++j) {
    const Drive& d = drives_[j];
    const int li = d.link;
    F[li] -= h[j] + d.link_viscous * v[li];
    if (d.flexible) {
      const int mi = d.actuated;
      const double spring = d.stiffness * (q[li] - q[mi]) + d.spring_damping * (v[li] - v[mi]);
      F[li] -= spring;
      F[mi] += spring - d.motor_viscous * v[mi];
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
  int nf = 0;
  for (int j : link_order_) {
    if (stuck != nullptr && stuck[drives_[j].link]) {
      a[drives_[j].link] = 0.0;
    } else {
      free[nf++] = j;
    }
  }
  double L[kMaxChainDof][kMaxChainDof], d[kMaxChainDof], dinv[kMaxChainDof];
  double y[kMaxChainDof], x[kMaxChainDof];
  for (int i = 0; i < nf; ++i) {
    for (int j = 0; j <= i; ++j) {
      double s = Mc[free[i] * nj + free[j]];
      for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k] * d[k];
      if (i == j) {
        d[i] = s, dinv[i] = 1.0 / s;
      } else {
        L[i][j] = s * dinv[j];
      }
    }
  }
  for (int i = 0; i < nf; ++i) {
    double s = F[drives_[free[i]].link];
    for (int k = 0; k < i; ++k) s -= L[i][k] * y[k];
    y[i] = s;
  }
  for (int i = nf - 1; i >= 0; --i) {
    double s = y[i] * dinv[i];
    for (int k = i + 1; k < nf; ++k) s -= L[k][i] * x[k];
    x[i] = s;
    a[drives_[free[i]].link] = s;
  }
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
  double H = chain_.Energy(ql, vl);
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
