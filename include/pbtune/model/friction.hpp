// Dry friction of one coordinate (Coulomb, breakaway, Stribeck, offset; beyond the paper's
// Table I, which has viscous damping only), on top of the viscous damping D.
//
//   sliding (v != 0):  f = offset + sgn(v) (F_c + (F_s - F_c) exp(-|v / v_s|^delta)) + d_f v
//   sticking (v = 0):  the coordinate stays at rest while -F_s^- <= f_net - offset <= F_s^+,
//                      and the friction force then equals the net force f_net on it.
//
// Every level has a value for positive motion (v > 0, the plain members) and one for negative
// motion (`negative`, used only when `asymmetric`; a symmetric friction is the plain members in
// both directions): Coulomb F_c, breakaway F_s, Stribeck velocity v_s, Stribeck exponent delta
// (2 = the Gaussian dip of today) and a direction-dependent viscous coefficient d_f (beyond D).
// A breakaway level below the Coulomb level is a valid model: the level then rises from F_s at
// rest to F_c (no dip); the coordinate breaks away at F_s.
//
// f opposes motion: it enters the momentum balance as pdot = ... - f. Units: N m for a revolute
// coordinate (N for a prismatic one), v_s in rad/s (m/s), d_f in N m s/rad (N s/m), delta
// dimensionless. Sticking itself is not a function of the state; the simulator resolves it (see
// simulator.hpp).
#pragma once

#include <cmath>
#include <limits>

namespace pbtune {

// The levels of one direction of motion.
template <typename T>
struct FrictionSide {
  T coulomb{0.0};            // F_c >= 0
  T breakaway{0.0};          // F_s >= 0 (below F_c: a rise instead of a dip)
  T stribeck_velocity{0.0};  // v_s >= 0; 0 = no Stribeck term (F_s acts at v = 0 only)
  T stribeck_exponent{2.0};  // delta > 0
  T viscous{0.0};            // d_f >= 0

  template <typename U>
  FrictionSide<U> Cast() const {
    return {U(coulomb), U(breakaway), U(stribeck_velocity), U(stribeck_exponent), U(viscous)};
  }
};

template <typename T>
struct DryFriction {
  T coulomb{0.0};    // F_c >= 0, N m (N): kinetic level (positive motion; both if symmetric)
  T breakaway{0.0};  // F_s >= 0, N m (N): static level
  T stribeck_velocity{0.0};  // v_s >= 0, rad/s (m/s); 0 = no Stribeck dip (F_s acts at v = 0 only)
  T offset{0.0};             // N m (N): constant bias acting always (position-independent)
  T stribeck_exponent{2.0};  // delta > 0 (2: exp(-(v/v_s)^2))
  T viscous{0.0};            // d_f >= 0, N m s/rad (N s/m), while sliding, beyond D
  bool asymmetric{false};    // negative motion has its own levels below
  FrictionSide<T> negative;  // levels of negative motion (when asymmetric)

  DryFriction() = default;
  // A symmetric friction with delta = 2 and no viscous term (the model before directions).
  DryFriction(T coulomb_, T breakaway_, T stribeck_velocity_, T offset_)
      : coulomb(coulomb_), breakaway(breakaway_), stribeck_velocity(stribeck_velocity_),
        offset(offset_) {}

  // The levels of direction dir (+1 or -1).
  FrictionSide<T> Side(int dir) const {
    if (asymmetric && dir < 0) return negative;
    return {coulomb, breakaway, stribeck_velocity, stribeck_exponent, viscous};
  }

  // True when the coordinate has any dry friction (a band, a bias or a sliding viscous term).
  bool active() const {
    const auto any = [](const FrictionSide<T>& s) {
      return s.breakaway > T(0.0) || s.coulomb > T(0.0) || s.viscous > T(0.0);
    };
    return any(Side(1)) || any(Side(-1)) || offset != T(0.0);
  }

  // Breakaway level of direction dir: the sticking band is [-F_s^-, F_s^+] around the offset.
  T BreakawayOf(int dir) const { return asymmetric && dir < 0 ? negative.breakaway : breakaway; }

  // Friction magnitude of positive motion at speed |v| (without offset and viscous term).
  T SlidingLevel(const T& v) const {
    return Level(coulomb, breakaway, stribeck_velocity, stribeck_exponent, v);
  }
  // Friction magnitude of motion in direction dir at speed |v| (without offset and viscous term).
  T SlidingLevel(int dir, const T& v) const {
    if (asymmetric && dir < 0) {
      return Level(negative.coulomb, negative.breakaway, negative.stribeck_velocity,
                   negative.stribeck_exponent, v);
    }
    return SlidingLevel(v);
  }
  // The force of sliding in direction dir (+1 or -1) at velocity v:
  // offset + dir (level) + d_f v. For a symmetric friction with d_f = 0 and delta = 2 this is
  // the same floating-point operations as before the direction-dependent model.
  T SlidingForce(int dir, const T& v) const {
    T f = offset + T(dir) * SlidingLevel(dir, v);
    const T d = asymmetric && dir < 0 ? negative.viscous : viscous;
    if (d != T(0.0)) f += d * v;
    return f;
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
    DryFriction<U> o{U(coulomb), U(breakaway), U(stribeck_velocity), U(offset)};
    o.stribeck_exponent = U(stribeck_exponent);
    o.viscous = U(viscous);
    o.asymmetric = asymmetric;
    o.negative = negative.template Cast<U>();
    return o;
  }

 private:
  static T Level(const T& fc, const T& fs, const T& vs, const T& delta, const T& v) {
    using std::abs;
    using std::exp;
    using std::pow;
    if (vs > T(0.0)) {
      // delta = 2 keeps the product form (bit-identical trajectories with the earlier model).
      const T r = delta == T(2.0) ? (v / vs) * (v / vs) : pow(abs(v / vs), delta);
      // exp(-40) < 5e-18: beyond that the dip is below double precision of the level.
      if (r > T(40.0)) return fc;
      return fc + (fs - fc) * exp(-r);
    }
    return fc;
  }
};

// DryFriction<double>::SlidingForce with the choices that depend on the parameters alone
// (asymmetric, delta = 2, a Stribeck term, a viscous term) made once, for the simulator's hot
// loop: Force(dir, v) performs the same floating-point operations in the same order as
// SlidingForce(dir, v), so it returns the same value bit for bit (tested).
template <typename T>
class SlidingForceTable {
 public:
  SlidingForceTable() = default;
  explicit SlidingForceTable(const DryFriction<T>& f) {
    for (int s = 0; s < 2; ++s) {
      const int dir = s == 0 ? 1 : -1;
      const FrictionSide<T> side = f.Side(dir);
      Side& o = side_[s];
      o.offset = f.offset;
      o.sign = T(dir);
      o.fc = side.coulomb;
      o.fs_minus_fc = side.breakaway - side.coulomb;
      o.vs = side.stribeck_velocity;
      o.delta = side.stribeck_exponent;
      o.viscous = side.viscous;
      o.stribeck = side.stribeck_velocity > T(0.0);
      o.square = side.stribeck_exponent == T(2.0);
      o.has_viscous = side.viscous != T(0.0);
    }
  }

  // offset + dir (level at |v|) + d_f v, as DryFriction::SlidingForce(dir, v).
  T Force(int dir, const T& v) const {
    using std::abs;
    using std::exp;
    using std::pow;
    const Side& o = side_[dir < 0 ? 1 : 0];
    T level = o.fc;
    if (o.stribeck) {
      const T r = o.square ? (v / o.vs) * (v / o.vs) : pow(abs(v / o.vs), o.delta);
      if (!(r > T(40.0))) level = o.fc + o.fs_minus_fc * exp(-r);
    }
    T f = o.offset + o.sign * level;
    if (o.has_viscous) f += o.viscous * v;
    return f;
  }

 private:
  struct Side {
    T offset{0.0}, sign{1.0}, fc{0.0}, fs_minus_fc{0.0}, vs{0.0}, delta{2.0}, viscous{0.0};
    bool stribeck{false}, square{true}, has_viscous{false};
  };
  Side side_[2];
};

}  // namespace pbtune
