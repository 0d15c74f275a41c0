// The saturated lag compensator's hyperbolic functions (30)-(33), as Controller,
// SampledController (controller.hpp) and the exported C (export.hpp) all compute them, operation
// for operation, so that the three agree to the bit: from expm1 and log1p, two exponentials and
// one logarithm per joint and sample instead of four glibc hyperbolic calls (tanh twice, sinh,
// asinh), within a few ulp of std::tanh, std::sinh and std::asinh (tests/controller_test.cpp).
//
//   Tanh(a)      = t / (t + 2),  t = expm1(2|a|), with the sign of a          |a| < 22, else +-1
//   SinhTanh(s)  : sinh(s) = (t + t/p) / 2,  tanh(s) = q / (q + 2),
//                  t = expm1(|s|), p = t + 1, q = t (t + 2), one division 1 / (p (q + 2)),
//                  with the sign of s                                   |s| < 22, else (e^(|s|/2) / 2) e^(|s|/2), +-1
//   Asinh(y)     = log1p(|y| + y^2 / (1 + sqrt(1 + y^2))), sign of y  |y| < 1e150, else log(2|y|)
//
// Past |a|, |s| = 22 tanh rounds to 1 and e^-|s| is below half an ulp of e^|s|. NaN stays NaN;
// +-inf gives +-1 (tanh) and +-inf (sinh, asinh), as the std functions do.
#pragma once

namespace pbtune::satlag {

double Tanh(double a);
void SinhTanh(double s, double* sinh_s, double* tanh_s);
double Asinh(double y);

}  // namespace pbtune::satlag
