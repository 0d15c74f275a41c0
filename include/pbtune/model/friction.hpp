// Dry friction of one coordinate (Coulomb, breakaway, Stribeck, offset; beyond the paper's
// Table I, which has viscous damping only), on top of the viscous damping D.
//
//   sliding (v != 0):  f = offset + sgn(v) (F_c + (F_s - F_c) exp(-(v / v_s)^2))
//   sticking (v = 0):  the coordinate stays at rest while |f_net - offset| <= F_s, and the
//                      friction force then equals the net force f_net on it.
//
// f opposes motion: it enters the momentum balance as pdot = ... - f. Units: N m for a revolute
// coordinate (N for a prismatic one), v_s in rad/s (m/s). Sticking itself is not a function of
// the state; the simulator resolves it (see simulator.hpp).
#pragma once

#include <cmath>
#include <limits>

namespace pbtune {

template <typename T>
struct DryFriction {
  T coulomb{0.0};            // F_c >= 0, N m (N): kinetic level
  T breakaway{0.0};          // F_s >= F_c, N m (N): static level
  T stribeck_velocity{0.0};  // v_s > 0, rad/s (m/s); 0 = no Stribeck dip (F_s acts at v = 0 only)
  T offset{0.0};             // N m (N): constant bias acting always (position-independent)

  // True when the coordinate has any dry friction (a band or a bias).
  bool active() const { return breakaway > T(0.0) || coulomb > T(0.0) || offset != T(0.0); }

  // Friction magnitude while sliding at speed |v| (without the offset).
  T SlidingLevel(const T& v) const {
    using std::exp;
    if (stribeck_velocity > T(0.0)) {
      const T r2 = (v / stribeck_velocity) * (v / stribeck_velocity);
      // exp(-40) < 5e-18: beyond that the dip is below double precision of the level.
      if (r2 > T(40.0)) return coulomb;
      return coulomb + (breakaway - coulomb) * exp(-r2);
    }
    return coulomb;
  }

  // The breakaway level that keeps this friction's ratio F_s / F_c at another Coulomb level
  // (F_s = F_c when this one has no Coulomb level): how identify and tune move a Coulomb level
  // whose breakaway level has no value of its own.
  template <typename U>
  U BreakawayAt(const U& other_coulomb) const {
    return coulomb > T(0.0) ? other_coulomb * U(breakaway / coulomb) : other_coulomb;
  }

  template <typename U>
  DryFriction<U> Cast() const {
    return {U(coulomb), U(breakaway), U(stribeck_velocity), U(offset)};
  }
};

}  // namespace pbtune
