// Inline sin/cos and exp for the simulator's hot path (internal header).
//
// Why not libm: one RK4 stage of the 2DSFJ needs cos and sin of the link angle and up to two
// Stribeck exponentials; glibc's sincos (about 125 instructions, half of its time spent saving
// and restoring the rounding mode) and exp were about a third of a rig-like run. These are the
// fdlibm/musl kernels (Sun Microsystems' fdlibm, public domain terms; the polynomials and the
// Cody-Waite splits of pi/2 and ln 2 are theirs), inlined and without the libm call, the
// rounding-mode switch or the errno handling. Accuracy: within 2 ulp of libm's (nearly always
// correctly rounded) values on the ranges they are used for (tested against libm in tests/plant_test.cpp); outside
// those ranges they fall back to libm.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace pbtune::detail {

// Nearest integer of x (|x| < 2^51) in the default rounding mode, as a double.
inline double RoundToInt(double x) {
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  // Not folded away: without -ffast-math the compiler keeps (x + c) - c.
  return (x + kShift) - kShift;
}

// sin(r), cos(r) for |r| <= pi/4 (musl's __sin and __cos with y = 0).
inline double KernelSin(double x) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x, w = z * z;
  const double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const double v = z * x;
  return x + v * (S1 + z * r);
}
inline double KernelCos(double x) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z, one_minus = 1.0 - hz;
  return one_minus + (((1.0 - one_minus) - hz) + z * r);
}

// s = sin(x), c = cos(x).
inline void SinCos(double x, double& s, double& c) {
  // |x| <= 2^19 pi/2: n fits the 33-bit splits exactly; beyond that (never in a bounded run)
  // and for NaN/inf, libm.
  if (!(std::abs(x) < 8.0e5)) {
    s = std::sin(x), c = std::cos(x);
    return;
  }
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double kPio2_2t = 2.02226624879595063154e-21;  // pi/2 - kPio2_1 - kPio2_2
  const double n = RoundToInt(x * kTwoOverPi);
  const double r = ((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_2t;
  const double sr = KernelSin(r), cr = KernelCos(r);
  switch (static_cast<int>(static_cast<std::int64_t>(n) & 3)) {
    case 0: s = sr, c = cr; return;
    case 1: s = cr, c = -sr; return;
    case 2: s = -sr, c = -cr; return;
    default: s = -cr, c = sr; return;
  }
}

// exp(x) (fdlibm's __ieee754_exp) for -708 <= x <= 709; libm outside.
inline double Exp(double x) {
  if (!(x >= -708.0 && x <= 709.0)) return std::exp(x);
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10,
                   kInvLn2 = 1.44269504088896338700e+00;
  constexpr double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
                   P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
                   P5 = 4.13813679705723846039e-08;
  const double k = RoundToInt(x * kInvLn2);
  const double hi = x - k * kLn2Hi, lo = k * kLn2Lo;
  const double r = hi - lo;
  const double t = r * r;
  const double c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  const double y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  // y * 2^k, in two factors so that 2^k never underflows or overflows on its own.
  const std::int64_t ki = static_cast<std::int64_t>(k);
  const std::int64_t k1 = ki / 2, k2 = ki - k1;
  auto pow2 = [](std::int64_t e) {
    const std::uint64_t bits = static_cast<std::uint64_t>(e + 1023) << 52;
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  };
  return y * pow2(k1) * pow2(k2);
}

}  // namespace pbtune::detail
