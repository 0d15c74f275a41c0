// The small algebra of src/model/chain_kernel.cpp (private to it): 3-vectors, glibc's sincos,
// the 24 signed-permutation rotations, a joint transform and its application per kind of fixed
// rotation (Rot, RotT, Congruence), and the jump that chooses the kind (Dispatch). See
// include/pbtune/model/chain_kernel.hpp for what the kinds are and why.
#pragma once

#include <array>
#include <cmath>

#include "pbtune/model/chain_kernel.hpp"

namespace pbtune {
namespace chain_kernel_ops {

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
// Component k of a (k a constant where it matters, so that the choice folds away).
inline double Get(const V3& a, int k) { return k == 0 ? a.x : k == 1 ? a.y : a.z; }
inline double& At(V3& a, int k) { return k == 0 ? a.x : k == 1 ? a.y : a.z; }
inline V3 Mul(const double (&A)[3][3], const V3& w) {
  return {A[0][0] * w.x + A[0][1] * w.y + A[0][2] * w.z,
          A[1][0] * w.x + A[1][1] * w.y + A[1][2] * w.z,
          A[2][0] * w.x + A[2][1] * w.y + A[2][2] * w.z};
}

// sin x and cos x in one call: glibc's sincos, which gives the values of std::sin and std::cos
// (the same code; no argument of 2e7 random ones in [-20, 20] rad differed). It is called by
// another name because GCC turns a call of sincos into separate calls of sin and cos.
#if defined(__GLIBC__)
extern "C" void pbtune_glibc_sincos(double x, double* s, double* c) __asm__("sincos");
inline void SinCos(double x, double& s, double& c) { pbtune_glibc_sincos(x, &s, &c); }
#else
inline void SinCos(double x, double& s, double& c) { s = std::sin(x), c = std::cos(x); }
#endif

// The 24 rotations that are signed permutations, (P w)_j = s_j w_{p_j}: the fixed rotations of
// DH-like frames (twists of 0, +-90 and 180 degrees). The identity is the first.
struct SignedPermutation {
  int p[3];
  double s[3];
};
constexpr std::array<SignedPermutation, ChainKernel::kFixedRotations> MakeSignedPermutations() {
  constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  constexpr int kParity[6] = {1, -1, -1, 1, 1, -1};
  std::array<SignedPermutation, ChainKernel::kFixedRotations> out{};
  int n = 0;
  for (int k = 0; k < 6; ++k) {
    for (int signs = 0; signs < 8; ++signs) {
      const double s0 = (signs & 1) ? -1.0 : 1.0, s1 = (signs & 2) ? -1.0 : 1.0,
                   s2 = (signs & 4) ? -1.0 : 1.0;
      if (kParity[k] * s0 * s1 * s2 < 0.0) continue;  // a reflection (determinant -1)
      out[n] = {{kPerm[k][0], kPerm[k][1], kPerm[k][2]}, {s0, s1, s2}};
      ++n;
    }
  }
  return out;
}
constexpr std::array<SignedPermutation, ChainKernel::kFixedRotations> kSignedPermutations =
    MakeSignedPermutations();

// A joint transform X = (E, r), E = Rz(q)^T Rf^T parent -> child coordinates, r the child's
// origin in parent coordinates (serial_chain.hpp's Transform). (c, s) = (cos q, sin q) for a
// revolute joint, (1, 0) for a prismatic one; E itself is formed only for a general Rf.
struct Xform {
  double c, s;
  V3 r;
  int kind;
  bool shift;  // r != 0 (or prismatic); else X is a rotation alone
  double E[3][3];
};

// How E is applied, chosen per joint at compile time: Rf^T one of the signed permutations (only
// the turn by (c, s) is arithmetic) or a general rotation (E formed, 3 x 3 products).
// Shift: whether X has a translation (false: r = 0, the translation's terms left out).
template <int K, bool Shift>
struct Fixed {
  static constexpr SignedPermutation P = kSignedPermutations[K];
  static constexpr bool kShift = Shift;
};
template <bool Shift>
struct General {
  static constexpr bool kShift = Shift;
};

// E w.
template <int K, bool S>
inline V3 Rot(Fixed<K, S>, const Xform& X, const V3& w) {
  constexpr SignedPermutation P = Fixed<K, S>::P;
  const double u0 = P.s[0] * Get(w, P.p[0]), u1 = P.s[1] * Get(w, P.p[1]),
               u2 = P.s[2] * Get(w, P.p[2]);
  return {X.c * u0 + X.s * u1, X.c * u1 - X.s * u0, u2};
}
template <bool S>
inline V3 Rot(General<S>, const Xform& X, const V3& w) {
  return Mul(X.E, w);
}

// E^T f.
template <int K, bool S>
inline V3 RotT(Fixed<K, S>, const Xform& X, const V3& f) {
  constexpr SignedPermutation P = Fixed<K, S>::P;
  const double g[3] = {X.c * f.x - X.s * f.y, X.s * f.x + X.c * f.y, f.z};
  V3 o;
  for (int j = 0; j < 3; ++j) At(o, P.p[j]) = P.s[j] * g[j];
  return o;
}
template <bool S>
inline V3 RotT(General<S>, const Xform& X, const V3& f) {
  const auto& E = X.E;
  return {E[0][0] * f.x + E[1][0] * f.y + E[2][0] * f.z,
          E[0][1] * f.x + E[1][1] * f.y + E[2][1] * f.z,
          E[0][2] * f.x + E[1][2] * f.y + E[2][2] * f.z};
}

// E^T I E of a symmetric I into B.
template <int K, bool S>
inline void Congruence(Fixed<K, S>, const Xform& X, const double (&I)[3][3], double (&B)[3][3]) {
  constexpr SignedPermutation P = Fixed<K, S>::P;
  // Rz I Rz^T (E = Rz^T P, so E^T I E = P^T (Rz I Rz^T) P), symmetric.
  const double c = X.c, s = X.s, cc = c * c, ss = s * s, cs = c * s;
  const double a = I[0][0], b = I[0][1], d = I[0][2], e = I[1][1], f = I[1][2];
  const double tb = 2.0 * cs * b;
  const double R[3][3] = {{cc * a - tb + ss * e, cs * (a - e) + (cc - ss) * b, c * d - s * f},
                          {0.0, ss * a + tb + cc * e, s * d + c * f},
                          {0.0, 0.0, I[2][2]}};
  // (P^T R P)_{p_j p_k} = s_j s_k R_jk.
  for (int j = 0; j < 3; ++j) {
    for (int k = j; k < 3; ++k) {
      const double x = P.s[j] * P.s[k] * R[j][k];
      B[P.p[j]][P.p[k]] = x;
      B[P.p[k]][P.p[j]] = x;
    }
  }
}
template <bool S>
inline void Congruence(General<S>, const Xform& X, const double (&I)[3][3], double (&B)[3][3]) {
  const auto& E = X.E;
  double A[3][3];  // I E
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) A[j][k] = I[j][0] * E[0][k] + I[j][1] * E[1][k] + I[j][2] * E[2][k];
  for (int j = 0; j < 3; ++j) {
    for (int k = j; k < 3; ++k) {
      B[j][k] = E[0][j] * A[0][k] + E[1][j] * A[1][k] + E[2][j] * A[2][k];
      B[k][j] = B[j][k];
    }
  }
}

// Calls f(Fixed<K, shift>{}) for the joint's kind K, f(General<shift>{}) for kind
// ChainKernel::kGeneral: a jump table, so that the passes below (flattened: everything inlined)
// pay one indirect jump per joint for the arithmetic of its kind.
template <class F>
inline void Dispatch(const Xform& x, F&& f) {
  static_assert(ChainKernel::kFixedRotations == 24, "one case per signed permutation");
  switch (x.kind) {
    case 0: return x.shift ? f(Fixed<0, true>{}) : f(Fixed<0, false>{});
    case 1: return x.shift ? f(Fixed<1, true>{}) : f(Fixed<1, false>{});
    case 2: return x.shift ? f(Fixed<2, true>{}) : f(Fixed<2, false>{});
    case 3: return x.shift ? f(Fixed<3, true>{}) : f(Fixed<3, false>{});
    case 4: return x.shift ? f(Fixed<4, true>{}) : f(Fixed<4, false>{});
    case 5: return x.shift ? f(Fixed<5, true>{}) : f(Fixed<5, false>{});
    case 6: return x.shift ? f(Fixed<6, true>{}) : f(Fixed<6, false>{});
    case 7: return x.shift ? f(Fixed<7, true>{}) : f(Fixed<7, false>{});
    case 8: return x.shift ? f(Fixed<8, true>{}) : f(Fixed<8, false>{});
    case 9: return x.shift ? f(Fixed<9, true>{}) : f(Fixed<9, false>{});
    case 10: return x.shift ? f(Fixed<10, true>{}) : f(Fixed<10, false>{});
    case 11: return x.shift ? f(Fixed<11, true>{}) : f(Fixed<11, false>{});
    case 12: return x.shift ? f(Fixed<12, true>{}) : f(Fixed<12, false>{});
    case 13: return x.shift ? f(Fixed<13, true>{}) : f(Fixed<13, false>{});
    case 14: return x.shift ? f(Fixed<14, true>{}) : f(Fixed<14, false>{});
    case 15: return x.shift ? f(Fixed<15, true>{}) : f(Fixed<15, false>{});
    case 16: return x.shift ? f(Fixed<16, true>{}) : f(Fixed<16, false>{});
    case 17: return x.shift ? f(Fixed<17, true>{}) : f(Fixed<17, false>{});
    case 18: return x.shift ? f(Fixed<18, true>{}) : f(Fixed<18, false>{});
    case 19: return x.shift ? f(Fixed<19, true>{}) : f(Fixed<19, false>{});
    case 20: return x.shift ? f(Fixed<20, true>{}) : f(Fixed<20, false>{});
    case 21: return x.shift ? f(Fixed<21, true>{}) : f(Fixed<21, false>{});
    case 22: return x.shift ? f(Fixed<22, true>{}) : f(Fixed<22, false>{});
    case 23: return x.shift ? f(Fixed<23, true>{}) : f(Fixed<23, false>{});
    default: return x.shift ? f(General<true>{}) : f(General<false>{});
  }
}

}  // namespace chain_kernel_ops
}  // namespace pbtune
