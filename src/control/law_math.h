/* The saturated lag's tanh, sinh and asinh, computed from pbtune's own expm1 and log1p.
 *
 * One text, two users: the simulator (src/control/controller.cpp) compiles it as C++, and every
 * C export of a saturated lag carries it verbatim (the build embeds this file into the
 * exporter). Both run the same IEEE-754 double operations in the same order, so the exported C
 * computes the simulator's law to the bit on any platform that rounds to nearest and does not
 * fuse a * b + c (no libm is involved except sqrt, which IEEE-754 rounds correctly). glibc's
 * tanh, sinh and asinh would tie the agreement to one libm, and cost four calls per joint.
 *
 * Valid for the arguments the law produces; the error against the exact function (measured
 * against long double by the controller test, over 4e-18 .. 1e3):
 *   pbtune_expm1(a), 0 <= a <= 709    <= 2 ulp     (glibc: 0.8 ulp)
 *   pbtune_log1p(g), 0 <= g < inf     <= 1.5 ulp   (glibc: 0.8 ulp)
 *   pbtune_tanh(x)                    <= 2.5 ulp   (glibc: 2.2 ulp)
 *   pbtune_sinh_from (|z| <= 709)     <= 3 ulp
 *   pbtune_tanh_of                    <= 3.5 ulp
 *   log1p(pbtune_asinh_arg(s)) = asinh(s)   <= 3 ulp
 * |x| beyond 20 gives tanh = +-1 exactly (as the correctly rounded value), |z| beyond 709 is
 * taken as 709 for sinh (where a double's sinh overflows): the saturated lag's state update
 * then moves x - e by at most 709 / beta_2.
 *
 * Written so that a C compiler vectorises loops over joints that call one piece each (no
 * branch: the selects are of values already computed). Plain C99 and C++; no global state. */
#ifndef PBTUNE_LAW_MATH_H
#define PBTUNE_LAW_MATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* expm1(a) for 0 <= a <= 709: a = k ln2 + r, |r| <= ln2 / 2, expm1(a) = 2^k expm1(r) + (2^k - 1),
 * expm1(r) by its Taylor series to r^13 (truncation below 0.1 ulp). */
static inline double pbtune_expm1(double a) {
  const double shift = 0x1.8p52; /* adding it rounds to an integer, kept in the low bits */
  const double ks = a * 0x1.71547652b82fep0 + shift;
  const double kd = ks - shift;
  const double r = (a - kd * 0x1.62e42feep-1) - kd * 0x1.a39ef35793c76p-33; /* ln2 hi + lo */
  uint64_t bits;
  memcpy(&bits, &ks, sizeof bits);
  bits = (bits + 1023u) << 52; /* 2^k */
  double scale;
  memcpy(&scale, &bits, sizeof scale);
  double q = 1.0 / 6227020800.0;
  q = 1.0 / 479001600.0 + r * q;
  q = 1.0 / 39916800.0 + r * q;
  q = 1.0 / 3628800.0 + r * q;
  q = 1.0 / 362880.0 + r * q;
  q = 1.0 / 40320.0 + r * q;
  q = 1.0 / 5040.0 + r * q;
  q = 1.0 / 720.0 + r * q;
  q = 1.0 / 120.0 + r * q;
  q = 1.0 / 24.0 + r * q;
  q = 1.0 / 6.0 + r * q;
  q = 0.5 + r * q;
  const double p = r + (r * r) * q;
  return scale * p + (scale - 1.0);
}

/* log1p(g) for 0 <= g < inf: u = 1 + g = 2^k m, m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s),
 * s = (m - 1) / (m + 1), by its series to s^25; (g - (u - 1)) / u restores what rounding u lost
 * (below 2^-52 relative where it is inexact, for g >= 2^53). */
static inline double pbtune_log1p(double g) {
  const double u = 1.0 + g;
  const double c = (g - (u - 1.0)) / u;
  uint64_t iu;
  memcpy(&iu, &u, sizeof iu);
  const uint64_t kb = (iu - UINT64_C(0x3fe6a09e667f3bcd)) >> 52; /* k >= 0 as u >= 1 */
  const uint64_t im = iu - (kb << 52);
  const uint64_t ik = kb | UINT64_C(0x4330000000000000); /* 2^52 + k */
  double m, kf;
  memcpy(&m, &im, sizeof m);
  memcpy(&kf, &ik, sizeof kf);
  const double kd = kf - 0x1p52;
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double w = s * s;
  double q = 1.0 / 25.0;
  q = 1.0 / 23.0 + w * q;
  q = 1.0 / 21.0 + w * q;
  q = 1.0 / 19.0 + w * q;
  q = 1.0 / 17.0 + w * q;
  q = 1.0 / 15.0 + w * q;
  q = 1.0 / 13.0 + w * q;
  q = 1.0 / 11.0 + w * q;
  q = 1.0 / 9.0 + w * q;
  q = 1.0 / 7.0 + w * q;
  q = 1.0 / 5.0 + w * q;
  q = 1.0 / 3.0 + w * q;
  const double log_m = f - (s * f - 2.0 * s * w * q); /* 2 s = f - s f */
  return kd * 0x1.62e42feep-1 + (log_m + (kd * 0x1.a39ef35793c76p-33 + c));
}

/* tanh(x) = t / (t + 2), t = expm1(2 |x|), in two pieces for vectorised loops:
 * pbtune_tanh_from(x, pbtune_expm1(pbtune_tanh_arg(x))). */
static inline double pbtune_tanh_arg(double x) {
  const double a = 2.0 * fabs(x);
  return a > 40.0 ? 40.0 : a;
}
static inline double pbtune_tanh_from(double x, double t) {
  const double th = t / (t + 2.0);
  const double minus = -th;
  return x < 0.0 ? minus : th;
}
static inline double pbtune_tanh(double x) {
  return pbtune_tanh_from(x, pbtune_expm1(pbtune_tanh_arg(x)));
}

/* sinh(|z|) and tanh(z) from one t = expm1(|z|): with v = t + 1 = e^|z| and r = 1 / v,
 * sinh = (t + t r) / 2, cosh = (v + r) / 2. Pieces: t = pbtune_expm1(pbtune_sinh_arg(z)), then
 * pbtune_sinh_from(t) and pbtune_tanh_of(z, t). */
static inline double pbtune_sinh_arg(double z) {
  const double a = fabs(z);
  return a > 709.0 ? 709.0 : a;
}
static inline double pbtune_sinh_from(double t) {
  const double r = 1.0 / (t + 1.0);
  return 0.5 * (t + t * r);
}
static inline double pbtune_tanh_of(double z, double t) {
  const double v = t + 1.0;
  const double r = 1.0 / v;
  const double th = (t + t * r) / (v + r);
  const double minus = -th;
  return z < 0.0 ? minus : th;
}

/* asinh(s) = log1p(pbtune_asinh_arg(s)) for s >= 0: g = s + s^2 / (1 + sqrt(1 + s^2)), or
 * 2 s - 1 where s^2 could overflow (s >= 2^26, where asinh(s) = log(2 s) to the last bit). */
static inline double pbtune_asinh_arg(double s) {
  return s < 0x1p26 ? s + s * s / (1.0 + sqrt(1.0 + s * s)) : 2.0 * s - 1.0;
}

#endif /* PBTUNE_LAW_MATH_H */
