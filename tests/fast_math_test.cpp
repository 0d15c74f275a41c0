// fast::SinCos and fast::Exp against the exact functions (long double: x87's 64-bit significand,
// glibc's sinl / cosl / expl, 11 more bits than a double) and against glibc's double functions,
// over 1e7 random arguments each, and at special values. Errors are in ulp of the exact value
// rounded to double.
#include "pbtune/model/fast_math.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace pbtune {
namespace {

constexpr int kSamples = 10'000'000;

// |got - exact| in units of the spacing of doubles at exact.
double UlpError(double got, long double exact) {
  const double e = static_cast<double>(exact);
  const double a = std::abs(e);
  const double ulp = std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
  return static_cast<double>(std::abs(static_cast<long double>(got) - exact) /
                             static_cast<long double>(ulp));
}
double UlpApart(double a, double b) {
  const double m = std::max(std::abs(a), std::abs(b));
  return std::abs(a - b) / (std::nextafter(m, std::numeric_limits<double>::infinity()) - m);
}

TEST(FastMath, SinCosWithinOneUlpOverTenMillionArguments) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> arg(-1e3, 1e3);
  double worst_s = 0.0, worst_c = 0.0, apart = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double x = arg(rng);
    double s, c;
    fast::SinCos(x, s, c);
    const long double xl = x;
    worst_s = std::max(worst_s, UlpError(s, std::sin(xl)));
    worst_c = std::max(worst_c, UlpError(c, std::cos(xl)));
    apart = std::max({apart, UlpApart(s, std::sin(x)), UlpApart(c, std::cos(x))});
  }
  std::printf(
      "fast::SinCos on [-1e3, 1e3] rad: sin %.3f ulp, cos %.3f ulp (max); at most %.0f "
      "ulp from glibc\n",
      worst_s, worst_c, apart);
  EXPECT_LE(worst_s, 1.0);
  EXPECT_LE(worst_c, 1.0);
  EXPECT_LE(apart, 2.0);
}

// The link angle's own range, where the simulator calls it, and small arguments (no reduction).
TEST(FastMath, SinCosWithinOneUlpNearZeroAndNearMultiplesOfHalfPi) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 1'000'000; ++k) {
    // |x| from 1e-300 to 1; then k pi/2 + a small offset for k up to 600 (cancellation).
    const double small = unit(rng) * std::pow(10.0, -300.0 * std::abs(unit(rng)));
    const double near = std::round(600.0 * unit(rng)) * 1.5707963267948966 + 1e-6 * unit(rng);
    for (const double x : {small, near}) {
      double s, c;
      fast::SinCos(x, s, c);
      const long double xl = x;
      worst = std::max({worst, UlpError(s, std::sin(xl)), UlpError(c, std::cos(xl))});
    }
  }
  std::printf("fast::SinCos near 0 and near k pi/2: %.3f ulp (max)\n", worst);
  EXPECT_LE(worst, 1.0);
}

TEST(FastMath, SinCosSpecialValues) {
  double s, c;
  fast::SinCos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_FALSE(std::signbit(s));
  EXPECT_EQ(c, 1.0);
  fast::SinCos(-0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_TRUE(std::signbit(s));  // sin(-0) = -0
  EXPECT_EQ(c, 1.0);
  // Beyond the reduction's range: std:: exactly.
  for (const double x : {1e5 + 0.5, -2e5, 1e6, 1e22, -1e300, std::numeric_limits<double>::max()}) {
    fast::SinCos(x, s, c);
    EXPECT_EQ(s, std::sin(x)) << x;
    EXPECT_EQ(c, std::cos(x)) << x;
  }
  for (const double x :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()}) {
    fast::SinCos(x, s, c);
    EXPECT_TRUE(std::isnan(s)) << x;
    EXPECT_TRUE(std::isnan(c)) << x;
  }
  // At the edge of the range the reduction is its own and still within 1 ulp.
  fast::SinCos(fast::kSinCosMax, s, c);
  EXPECT_LE(UlpError(s, std::sin(static_cast<long double>(fast::kSinCosMax))), 1.0);
  EXPECT_LE(UlpError(c, std::cos(static_cast<long double>(fast::kSinCosMax))), 1.0);
}

TEST(FastMath, ExpWithinOneUlpOverTenMillionArguments) {
  std::mt19937_64 rng(20261216);
  // The Stribeck term's range (-40 .. 0) and the whole range the function computes itself.
  std::uniform_real_distribution<double> stribeck(-40.0, 0.0), whole(fast::kExpMin, fast::kExpMax);
  double worst = 0.0, apart = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double x = k % 2 == 0 ? stribeck(rng) : whole(rng);
    const double y = fast::Exp(x);
    worst = std::max(worst, UlpError(y, std::exp(static_cast<long double>(x))));
    apart = std::max(apart, UlpApart(y, std::exp(x)));
  }
  std::printf("fast::Exp on [-708, 709]: %.3f ulp (max); at most %.0f ulp from glibc\n", worst,
              apart);
  EXPECT_LE(worst, 1.0);
  EXPECT_LE(apart, 2.0);
}

TEST(FastMath, ExpSpecialValues) {
  EXPECT_EQ(fast::Exp(0.0), 1.0);
  EXPECT_EQ(fast::Exp(-0.0), 1.0);
  EXPECT_LE(UlpError(fast::Exp(1.0), std::exp(1.0L)), 1.0);
  EXPECT_LE(UlpError(fast::Exp(fast::kExpMin), std::exp(static_cast<long double>(fast::kExpMin))),
            1.0);
  EXPECT_LE(UlpError(fast::Exp(fast::kExpMax), std::exp(static_cast<long double>(fast::kExpMax))),
            1.0);
  EXPECT_GE(fast::Exp(fast::kExpMin), std::numeric_limits<double>::min());  // a normal double
  // Beyond the range: std::exp exactly (subnormal, zero, overflow).
  for (const double x : {-708.5, -745.0, -800.0, 709.5, 710.0, 1e300}) {
    EXPECT_EQ(fast::Exp(x), std::exp(x)) << x;
  }
  EXPECT_EQ(fast::Exp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(fast::Exp(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(fast::Exp(std::numeric_limits<double>::quiet_NaN())));
  // Exact powers of two: e^(k ln 2) to 1 ulp for k from -1000 to 1000 (the table's j = 0).
  for (int k = -1000; k <= 1000; k += 7) {
    const long double x = static_cast<long double>(k) * 0.693147180559945309417232121458176568L;
    const double xd = static_cast<double>(x);
    EXPECT_LE(UlpError(fast::Exp(xd), std::exp(static_cast<long double>(xd))), 1.0) << k;
  }
}

}  // namespace
}  // namespace pbtune
