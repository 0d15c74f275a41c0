// sin, cos and exp of a double for the simulator's hot path, inlined and branch-light, within
// about 1 ulp of the correctly rounded value (the bounds below are asserted by tests/
// fast_math_test.cpp against long double over 1e7 random arguments). glibc's sincos and exp are
// calls; sincos also saves and restores the rounding mode on every call.
//
//   SinCos(x, s, c)   s = sin x, c = cos x.  Cody-Waite reduction x = k pi/2 + y, |y| <= pi/4
//                     (W. J. Cody, W. Waite, Software Manual for the Elementary Functions,
//                     1980), with pi/2 in three parts of 33, 33 and 53 bits, so that k pi/2 is
//                     subtracted exactly for |k| < 2^20 and the reduced argument y + yl keeps
//                     about 119 bits of pi/2; then sin and cos of y + yl by the minimax
//                     polynomials of fdlibm's __kernel_sin and __kernel_cos (degree 13 and 14;
//                     Sun Microsystems 1993, FreeBSD msun k_sin.c, k_cos.c: "Permission to use,
//                     copy, modify, and distribute this software is freely granted, provided
//                     that this notice is preserved."), and the quadrant k mod 4 by selects.
//                     Max error 1 ulp for |x| <= kSinCosMax; beyond it (and for inf and NaN)
//                     std::sin and std::cos.
//   Exp(x)            e^x.  x = (32 k + j) ln2 / 32 + r, |r| <= ln2 / 64 (ln2 / 32 in two parts,
//                     the first of 32 bits), e^x = 2^k 2^(j/32) e^r with 2^(j/32) from a table
//                     of 32 values, each as a double and its remainder, and e^r - 1 by its
//                     Taylor series to r^6 (truncation below 4e-18 relative). Max error 1 ulp
//                     for -708 <= x <= 709 (the result is then a normal double); beyond it, and
//                     for NaN, std::exp.
//
// Round to nearest is assumed (the IEEE default; the reductions round k by adding 1.5 2^52),
// and a compiler that does not contract a * b + c (GCC and Clang on x86-64 without -march
// flags or -ffast-math). Plain double only: templated code (ceres::Jet) keeps std::.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace pbtune::fast {

// |x| up to which SinCos reduces itself (|k| <= 2^17, well inside the exact range 2^20), rad.
inline constexpr double kSinCosMax = 1e5;
// The range of x in which Exp computes itself.
inline constexpr double kExpMin = -708.0, kExpMax = 709.0;

namespace detail {

inline std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
inline double FromBits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// sin(y + yl), |y| <= pi/4 (fdlibm __kernel_sin with its tail).
inline double KernelSin(double y, double yl) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = y * y, v = z * y;
  const double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  return y - ((z * (0.5 * yl - v * r) - yl) - v * S1);
}

// cos(y + yl), |y| <= pi/4 (FreeBSD's __kernel_cos with its tail).
inline double KernelCos(double y, double yl) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = y * y, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z, one_minus = 1.0 - hz;
  return one_minus + (((1.0 - one_minus) - hz) + (z * r - y * yl));
}

// 2^(j/32) = hi + lo, hi the nearest double (computed with 60 decimal digits).
struct Exp2Entry {
  double hi, lo;
};
inline constexpr Exp2Entry kExp2Table[32] = {
    {0x1.0000000000000p+0, 0x0.0p+0},
    {0x1.059b0d3158574p+0, 0x1.d73e2a475b465p-55},
    {0x1.0b5586cf9890fp+0, 0x1.8a62e4adc610bp-54},
    {0x1.11301d0125b51p+0, -0x1.6c51039449b3ap-54},
    {0x1.172b83c7d517bp+0, -0x1.19041b9d78a76p-55},
    {0x1.1d4873168b9aap+0, 0x1.e016e00a2643cp-54},
    {0x1.2387a6e756238p+0, 0x1.9b07eb6c70573p-54},
    {0x1.29e9df51fdee1p+0, 0x1.612e8afad1255p-55},
    {0x1.306fe0a31b715p+0, 0x1.6f46ad23182e4p-55},
    {0x1.371a7373aa9cbp+0, -0x1.63aeabf42eae2p-54},
    {0x1.3dea64c123422p+0, 0x1.ada0911f09ebcp-55},
    {0x1.44e086061892dp+0, 0x1.89b7a04ef80d0p-59},
    {0x1.4bfdad5362a27p+0, 0x1.d4397afec42e2p-56},
    {0x1.5342b569d4f82p+0, -0x1.07abe1db13cadp-55},
    {0x1.5ab07dd485429p+0, 0x1.6324c054647adp-54},
    {0x1.6247eb03a5585p+0, -0x1.383c17e40b497p-54},
    {0x1.6a09e667f3bcdp+0, -0x1.bdd3413b26456p-54},
    {0x1.71f75e8ec5f74p+0, -0x1.16e4786887a99p-55},
    {0x1.7a11473eb0187p+0, -0x1.41577ee04992fp-55},
    {0x1.82589994cce13p+0, -0x1.d4c1dd41532d8p-54},
    {0x1.8ace5422aa0dbp+0, 0x1.6e9f156864b27p-54},
    {0x1.93737b0cdc5e5p+0, -0x1.75fc781b57ebcp-57},
    {0x1.9c49182a3f090p+0, 0x1.c7c46b071f2bep-56},
    {0x1.a5503b23e255dp+0, -0x1.d2f6edb8d41e1p-54},
    {0x1.ae89f995ad3adp+0, 0x1.7a1cd345dcc81p-54},
    {0x1.b7f76f2fb5e47p+0, -0x1.5584f7e54ac3bp-56},
    {0x1.c199bdd85529cp+0, 0x1.11065895048ddp-55},
    {0x1.cb720dcef9069p+0, 0x1.503cbd1e949dbp-56},
    {0x1.d5818dcfba487p+0, 0x1.2ed02d75b3707p-55},
    {0x1.dfc97337b9b5fp+0, -0x1.1a5cd4f184b5cp-54},
    {0x1.ea4afa2a490dap+0, -0x1.e9c23179c2893p-54},
    {0x1.f50765b6e4540p+0, 0x1.9d3e12dd8a18bp-54},
};

}  // namespace detail

// s = sin x, c = cos x (x in rad).
inline void SinCos(double x, double& s, double& c) {
  if (!(std::abs(x) <= kSinCosMax)) {
    s = std::sin(x), c = std::cos(x);
    return;
  }
  constexpr double kInvPio2 = 6.36619772367581382433e-01;  // 2/pi
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double kPio2_2t = 2.02226624879595063154e-21;  // pi/2 - kPio2_1 - kPio2_2
  constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer, kept in the low bits
  const double ks = x * kInvPio2 + kShift;
  const double k = ks - kShift;
  // x - k pi/2 as y + yl (fdlibm's __ieee754_rem_pio2, medium size, both rounds always).
  const double r1 = x - k * kPio2_1;  // exact: k kPio2_1 is exact and cancels with x
  const double w1 = k * kPio2_2;      // exact
  const double r2 = r1 - w1;
  const double w2 = k * kPio2_2t - ((r1 - r2) - w1);
  const double y = r2 - w2;
  const double yl = (r2 - y) - w2;
  const double ks_sin = detail::KernelSin(y, yl), kc_cos = detail::KernelCos(y, yl);
  // Quadrant q = k mod 4: sin x = (sin y, cos y, -sin y, -cos y)[q], cos x = (cos y, -sin y,
  // -cos y, sin y)[q].
  const std::uint64_t q = detail::Bits(ks);
  const bool odd = (q & 1u) != 0;
  const double sv = odd ? kc_cos : ks_sin, cv = odd ? ks_sin : kc_cos;
  const std::uint64_t sign_s = (q & 2u) << 62, sign_c = ((q + 1u) & 2u) << 62;
  s = detail::FromBits(detail::Bits(sv) ^ sign_s);
  c = detail::FromBits(detail::Bits(cv) ^ sign_c);
}

// e^x.
inline double Exp(double x) {
  if (!(x >= kExpMin && x <= kExpMax)) return std::exp(x);
  constexpr double kInvLn2_32 = 0x1.71547652b82fep+5;            // 32 / ln 2
  constexpr double kLn2_32Hi = 6.93147180369123816490e-01 / 32;  // first 32 bits of ln2 / 32
  constexpr double kLn2_32Lo = 1.90821492927058770002e-10 / 32;  // ln2 / 32 - kLn2_32Hi
  constexpr double kShift = 0x1.8p52;
  const double ks = x * kInvLn2_32 + kShift;
  const double n = ks - kShift;                          // nearest integer to 32 x / ln 2
  const double r = (x - n * kLn2_32Hi) - n * kLn2_32Lo;  // the first subtraction is exact
  const std::int64_t ni =
      static_cast<std::int64_t>(detail::Bits(ks)) - static_cast<std::int64_t>(detail::Bits(kShift));
  const std::int64_t j = ni & 31, k = (ni - j) / 32;  // exact division: ni - j = 32 k
  const detail::Exp2Entry& t = detail::kExp2Table[j];
  double p = 1.0 / 720.0;
  p = 1.0 / 120.0 + r * p;
  p = 1.0 / 24.0 + r * p;
  p = 1.0 / 6.0 + r * p;
  p = 0.5 + r * p;
  p = r + (r * r) * p;  // e^r - 1
  const double m = t.hi + (t.lo + t.hi * p);
  const double two_k = detail::FromBits(static_cast<std::uint64_t>(k + 1023) << 52);
  return m * two_k;  // exact: the result is a normal double
}

}  // namespace pbtune::fast
