#pragma once

// One classical Runge-Kutta (RK4) step, written once for the controller's state
// (Controller::Advance), the simulator's state (plant, plus controller in continuous mode) and
// identify's output-error residual (templated on the scalar, so ceres::Jet too).

namespace pbtune {

// How the last stage sums the four slopes. The callers differ, and each keeps its own
// floating-point order so that its results stay bit for bit what they were:
//   kPaired:  k1 + 2 (k2 + k3) + k4    (controller, simulator)
//   kInOrder: k1 + 2 k2 + 2 k3 + k4    (identify's output error; each term a T product)
enum class Rk4Sum { kPaired, kInOrder };

// Advances the ns entries of x by h: out = x + h/6 (k1 + 2 k2 + 2 k3 + k4), given k1 = xdot(x)
// (the caller computes it, as the simulator's mode decision already has), with
// derivative(const T* y, T* ydot) evaluating the slope at y. out may be x itself. kMax bounds ns
// (the size of the scratch arrays on the stack).
template <int kMax, Rk4Sum kSum = Rk4Sum::kPaired, typename T, typename Derivative>
inline void Rk4Step(int ns, const T* x, const T* k1, double h, const Derivative& derivative,
                    T* out) {
  T k2[kMax], k3[kMax], k4[kMax], y[kMax];
  const T half = T(0.5 * h), full = T(h), sixth = T(h / 6.0);
  for (int i = 0; i < ns; ++i) y[i] = x[i] + half * k1[i];
  derivative(static_cast<const T*>(y), k2);
  for (int i = 0; i < ns; ++i) y[i] = x[i] + half * k2[i];
  derivative(static_cast<const T*>(y), k3);
  for (int i = 0; i < ns; ++i) y[i] = x[i] + full * k3[i];
  derivative(static_cast<const T*>(y), k4);
  if constexpr (kSum == Rk4Sum::kPaired) {
    for (int i = 0; i < ns; ++i) out[i] = x[i] + sixth * (k1[i] + T(2.0) * (k2[i] + k3[i]) + k4[i]);
  } else {
    for (int i = 0; i < ns; ++i) {
      out[i] = x[i] + sixth * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
    }
  }
}

}  // namespace pbtune
