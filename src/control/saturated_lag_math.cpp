#include "pbtune/control/saturated_lag_math.hpp"

#include <cmath>

namespace pbtune::satlag {

double Tanh(double a) {
  const double aa = std::fabs(a);
  const double t = std::expm1(2.0 * (aa < 22.0 ? aa : 0.0));
  const double th = aa < 22.0 ? t / (t + 2.0) : (aa >= 22.0 ? 1.0 : aa);  // aa: NaN stays NaN
  return std::copysign(th, a);
}

void SinhTanh(double s, double* sinh_s, double* tanh_s) {
  const double as = std::fabs(s);
  const double t = std::expm1(as < 22.0 ? as : 0.0);
  const double p = t + 1.0, q = t * (t + 2.0);
  const double d = 1.0 / (p * (q + 2.0));  // one division: t / p = t (q + 2) d, q / (q + 2) = q p d
  double sh = 0.5 * (t + t * (q + 2.0) * d), th = q * p * d;
  if (!(as < 22.0)) {  // e^-|s| is below half an ulp of e^|s|; tanh rounds to 1
    const double h = std::exp(0.5 * as);  // e^|s| / 2 as (h / 2) h: finite up to |s| = 710.47
    sh = 0.5 * h * h;
    th = as >= 22.0 ? 1.0 : as;
  }
  *sinh_s = std::copysign(sh, s);
  *tanh_s = std::copysign(th, s);
}

double Asinh(double y) {
  const double a = std::fabs(y);
  const double r = a < 1e150 ? std::log1p(a + a * a / (1.0 + std::sqrt(1.0 + a * a)))
                             : std::log(a) + 0.69314718055994530942;  // log 2a; NaN stays NaN
  return std::copysign(r, y);
}

}  // namespace pbtune::satlag
