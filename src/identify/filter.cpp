#include "pbtune/identify/filter.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include "pbtune/error.hpp"

namespace pbtune {

LowPass::LowPass(int order, double cutoff, double sample_rate) : sample_rate_(sample_rate) {
  if (order < 1 || order > 16) throw InvalidParameter("order", -1, "filter order must be in 1..16");
  if (!(cutoff > 0.0 && cutoff < 0.5 * sample_rate)) {
    throw InvalidParameter("cutoff", -1,
                           "cut-off " + std::to_string(cutoff) +
                               " Hz must lie inside (0, sample rate / 2 = " +
                               std::to_string(0.5 * sample_rate) + ") Hz");
  }
  using C = std::complex<double>;
  const double fs2 = 2.0 * sample_rate;
  const double wa = fs2 * std::tan(M_PI * cutoff / sample_rate);
  // Poles in the upper half plane: k = 0 .. N/2 - 1 pair with their conjugates; odd N adds -wa.
  for (int k = 0; k < order / 2; ++k) {
    const double theta = M_PI * (2.0 * k + order + 1) / (2.0 * order);
    const C s = wa * std::polar(1.0, theta);
    const C z = (1.0 + s / fs2) / (1.0 - s / fs2);
    Biquad q;
    q.a1 = -2.0 * z.real();
    q.a2 = std::norm(z);
    const double g = (1.0 + q.a1 + q.a2) / 4.0;  // zeros at z = -1 (double), unit DC gain
    q.b0 = g, q.b1 = 2.0 * g, q.b2 = g;
    sections_.push_back(q);
  }
  if (order % 2 == 1) {
    const double z = (1.0 - wa / fs2) / (1.0 + wa / fs2);
    Biquad q;
    q.a1 = -z;
    const double g = (1.0 - z) / 2.0;
    q.b0 = g, q.b1 = g;
    sections_.push_back(q);
  }
  // Long enough for the transient of the start-up to decay: six periods of the cut-off.
  padding_ = static_cast<int>(std::ceil(6.0 * sample_rate / cutoff));
}

double LowPass::Magnitude(double frequency) const {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * M_PI * frequency / sample_rate_);
  double mag = 1.0;
  for (const Biquad& q : sections_) {
    mag *= std::abs((q.b0 + q.b1 * z1 + q.b2 * z1 * z1) / (1.0 + q.a1 * z1 + q.a2 * z1 * z1));
  }
  return mag;
}

namespace {

// In-place transposed direct form II, every section started at steady state for x[0].
void Run(const std::vector<Biquad>& sections, std::vector<double>& x) {
  if (x.empty()) return;
  for (const Biquad& q : sections) {
    const double c = x.front();  // unit DC gain: the steady output equals the input
    double s1 = (1.0 - q.b0) * c, s2 = (q.b2 - q.a2) * c;
    for (double& v : x) {
      const double in = v;
      const double y = q.b0 * in + s1;
      s1 = q.b1 * in - q.a1 * y + s2;
      s2 = q.b2 * in - q.a2 * y;
      v = y;
    }
  }
}

}  // namespace

std::vector<double> LowPass::Filter(const std::vector<double>& x) const {
  std::vector<double> y = x;
  Run(sections_, y);
  return y;
}

std::vector<double> LowPass::FiltFilt(const std::vector<double>& x) const {
  const int n = static_cast<int>(x.size());
  if (n < 2) return x;
  const int pad = std::min(padding_, n - 1);
  std::vector<double> ext;
  ext.reserve(static_cast<std::size_t>(n) + 2 * static_cast<std::size_t>(pad));
  for (int k = pad; k >= 1; --k) ext.push_back(2.0 * x.front() - x[static_cast<std::size_t>(k)]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (int k = 1; k <= pad; ++k)
    ext.push_back(2.0 * x.back() - x[static_cast<std::size_t>(n - 1 - k)]);
  Run(sections_, ext);
  std::reverse(ext.begin(), ext.end());
  Run(sections_, ext);
  std::reverse(ext.begin(), ext.end());
  return std::vector<double>(ext.begin() + pad, ext.begin() + pad + n);
}

std::vector<double> FirstDerivative(const std::vector<double>& x, double dt) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = (x[k + 1] - x[k - 1]) / (2.0 * dt);
  d[0] = (x[1] - x[0]) / dt;
  d[n - 1] = (x[n - 1] - x[n - 2]) / dt;
  return d;
}

std::vector<double> SecondDerivative(const std::vector<double>& x, double dt) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 3) return d;
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (dt * dt);
  d[0] = d[1];
  d[n - 1] = d[n - 2];
  return d;
}

}  // namespace pbtune
