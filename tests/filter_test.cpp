// The Butterworth design against its closed form, zero-phase filtering, central differences.
#include "pbtune/identify/filter.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pbtune/error.hpp"
#include "test_util.hpp"

namespace pbtune {
namespace {

TEST(Butterworth, MagnitudeIsTheClosedFormOfTheBilinearDesign) {
  // |H| = 1 / sqrt(1 + (tan(pi f / fs) / tan(pi fc / fs))^(2N)): unit DC gain, 1/sqrt(2) at fc.
  const double fs = 1000.0, fc = 20.0;
  for (int order : {1, 2, 3, 4, 5, 8}) {
    const LowPass lp(order, fc, fs);
    for (double f : {0.0, 1.0, 10.0, 20.0, 40.0, 100.0, 300.0}) {
      const double ratio = std::tan(M_PI * f / fs) / std::tan(M_PI * fc / fs);
      const double expected = 1.0 / std::sqrt(1.0 + std::pow(ratio, 2 * order));
      EXPECT_NEAR(lp.Magnitude(f), expected, 1e-12 * (1.0 + expected))
          << "order " << order << " f " << f;
    }
  }
}

TEST(Butterworth, RejectsCutoffsOutsideNyquist) {
  EXPECT_NE(test::ErrorOf<InvalidParameter>([] { LowPass(4, 600.0, 1000.0); }).find("cut-off 600"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf<InvalidParameter>([] { LowPass(0, 10.0, 1000.0); }).find("filter order"),
            std::string::npos);
}

TEST(FiltFilt, HasNoPhaseLagAndTheSquaredMagnitude) {
  // A 2 Hz sine through a 10 Hz order-4 filter, forward and backward: amplitude |H|^2, no lag.
  const double fs = 1000.0, fc = 10.0, f = 2.0;
  const LowPass lp(4, fc, fs);
  std::vector<double> x(8000);
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = std::sin(2.0 * M_PI * f * static_cast<double>(k) / fs);
  const std::vector<double> y = lp.FiltFilt(x);
  const double gain = lp.Magnitude(f) * lp.Magnitude(f);
  for (std::size_t k = 2000; k < 6000; ++k) EXPECT_NEAR(y[k], gain * x[k], 1e-6);
  // The causal pass lags: its peak is not where the input's is.
  const std::vector<double> z = lp.Filter(x);
  double worst = 0.0;
  for (std::size_t k = 2000; k < 6000; ++k)
    worst = std::max(worst, std::abs(z[k] - lp.Magnitude(f) * x[k]));
  EXPECT_GT(worst, 0.1);
}

TEST(FiltFilt, ConstantsPassExactlyAndRampsAwayFromTheEnds) {
  const LowPass lp(4, 10.0, 1000.0);
  const std::vector<double> c(500, 3.25);
  for (double v : lp.FiltFilt(c)) EXPECT_NEAR(v, 3.25, 1e-12);
  std::vector<double> ramp(3000);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 0.5 + 2e-3 * static_cast<double>(k);
  const std::vector<double> y = lp.FiltFilt(ramp);
  // Odd reflection continues a ramp; what is left of the start-up transient after the padding
  // (six cut-off periods) is below 1e-5 at the ends and 1e-7 two periods in (identify's trim).
  for (std::size_t k = 0; k < ramp.size(); ++k) {
    const bool inner = k >= 200 && k + 200 < ramp.size();
    EXPECT_NEAR(y[k], ramp[k], inner ? 1e-7 : 1e-5) << k;
  }
}

TEST(CentralDifferences, ExactForQuadratics) {
  const double dt = 1e-3;
  std::vector<double> x(100);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    x[k] = 1.0 + 2.0 * t + 3.0 * t * t;
  }
  const std::vector<double> v = FirstDerivative(x, dt), a = SecondDerivative(x, dt);
  for (std::size_t k = 1; k + 1 < x.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    EXPECT_NEAR(v[k], 2.0 + 6.0 * t, 1e-9);
    EXPECT_NEAR(a[k], 6.0, 1e-5);
  }
}

}  // namespace
}  // namespace pbtune
