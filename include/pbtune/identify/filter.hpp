// Signal processing for identification: a Butterworth low-pass in second-order sections, run
// forward and backward (zero phase), and central differences.
//
// Design: the analog Butterworth prototype of order N with cut-off prewarped to
// w_a = 2 f_s tan(pi f_c / f_s), mapped by the bilinear transform; sections are normalised to
// unit DC gain. FiltFilt pads each end with the odd reflection of the signal
// (2 x(0) - x(k), length Padding()) and starts every section in its steady state for the first
// padded value: a constant passes through exactly, a ramp up to the decayed start-up transient.
#pragma once

#include <vector>

namespace pbtune {

struct Biquad {
  double b0{1.0}, b1{0.0}, b2{0.0}, a1{0.0},
      a2{0.0};  // y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x
};

class LowPass {
 public:
  // Order >= 1, 0 < cutoff < sample_rate / 2 (Hz). Throws InvalidParameter ("order", "cutoff").
  LowPass(int order, double cutoff, double sample_rate);

  // Zero-phase filtering: forward, then backward. Magnitude |H(f)|^2 (order 2N), no phase.
  std::vector<double> FiltFilt(const std::vector<double>& x) const;
  // One forward pass (causal), for tests of the design.
  std::vector<double> Filter(const std::vector<double>& x) const;
  // |H(e^{j 2 pi f / fs})| of one pass.
  double Magnitude(double frequency) const;
  // Samples of odd reflection added at each end by FiltFilt.
  int Padding() const { return padding_; }
  const std::vector<Biquad>& sections() const { return sections_; }

 private:
  std::vector<Biquad> sections_;
  double sample_rate_;
  int padding_;
};

// Central differences of a uniformly sampled signal (step dt): the first derivative
// (x[k+1] - x[k-1]) / (2 dt) and the second (x[k+1] - 2 x[k] + x[k-1]) / dt^2; one-sided at the
// ends.
std::vector<double> FirstDerivative(const std::vector<double>& x, double dt);
std::vector<double> SecondDerivative(const std::vector<double>& x, double dt);

}  // namespace pbtune
