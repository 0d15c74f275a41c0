// Frequency analysis of a design: the compensator's Bode data, the closed loop's modes and the
// margins of the loop broken at each actuator input. Eigen only; never prints.
//
// Compensator (the paper's (24)): per joint U_i(s) = -G_i(s) E_i(s),
//   G(s) = K (T s + 1) / (alpha T s + 1),  zero at -1/T, pole at -1/(alpha T).
// With alpha > 1 the pole lies a factor alpha below the zero (a lag):
//   |G(j w)|   = K sqrt(1 + w^2 T^2) / sqrt(1 + w^2 alpha^2 T^2),  arg G(j w) = atan(w T) -
//   atan(alpha w T) G(0) = K (DC gain),  G(inf) = K / alpha (high-frequency gain).
// The phase has one extremum, where d/dw [atan(w T) - atan(alpha w T)] = 0, i.e. at
//   w_m = 1 / (T sqrt(alpha))        (geometric mean of 1/T and 1/(alpha T)),
// with tan(arg G(j w_m)) = (1/sqrt(alpha) - sqrt(alpha)) / 2 = -(alpha - 1) / (2 sqrt(alpha)), so
//   phi_m = -asin((alpha - 1) / (alpha + 1))   (rad; a lag for alpha > 1, a lead for alpha < 1)
//   |G(j w_m)| = K / sqrt(alpha).
// (The form is the lead compensator's with alpha and 1/alpha exchanged: (24) has its zero above
// its pole.) The saturated law (33) is analysed through its linearisation (34): K~_P = K_P a1 b1,
// K~_I = K_I a2 b2, the same R_c, and (K~, T~, alpha~) from (24); from the gains directly,
//   G(s) = (K_P R_c K_I + (K_P - K_I) s) / (R_c K_I + s),
// which holds whether or not K~_P > K~_I. The PID (control/controller.hpp) as linearised at e = 0:
//   C(s) = G_P + G_I / s + G_D w_c s / (s + w_c),  U = -C(s) E.
//
// Closed loop: linearise.hpp, at xi* for the target q_a*. Continuous modes are the eigenvalues s
// of the continuous closed-loop matrix; sampled modes the eigenvalues z of the zero-order-hold
// loop at the gain file's rate f_s (h = 1/f_s), each mapped to its equivalent s = ln(z) / h
// (principal logarithm: |Im s| <= pi / h). Natural frequency w_n = |s| (rad/s), damping ratio
// zeta = -Re(s) / |s| (1 for a real stable mode, < 0 for an unstable one).
//
// Broken loop (continuous, and sampled at f_s): the input of actuator j is cut, the other actuators
// stay closed through the controller; w is injected at u_j and y = the controller's output for
// joint j is measured. L_j(s) = -Y(s)/W(s), so the loop closed again is 1 / (1 + L_j). On L_j(j w):
//   gain crossover w_c: |L_j| = 1; phase margin PM = arg L_j(j w_c) + pi, wrapped to (-pi, pi]
//     (its angle from -1 on the unit circle; negative: -1 is reached by adding lead);
//   phase crossover w_p: arg L_j = -pi (mod 2 pi); gain margin GM = 1 / |L_j(j w_p)|;
//   delay margin DM = min over w_c of ((arg L_j(j w_c) + pi) mod 2 pi) / w_c (s): a delay tau
//     multiplies L_j by e^{-j w tau}, turning it clockwise, and the smallest tau that puts a
//     crossover on -1 destabilises a loop that was stable; 0 when the closed loop is not stable.
// With several crossings (a resonant loop crosses |L| = 1 several times): PM is the one of
// smallest |PM|, DM the smallest, GM the one nearest 1 (smallest |log GM|). No crossing: the
// margin is infinite (has_* false). The modes, not the margins, say whether the loop is stable.
// Crossings are bracketed on a log grid (50 points per decade, two decades beyond the slowest
// and the fastest mode and corner) and refined by bisection to machine precision; two crossings
// closer than one grid step (a factor 1.047 in omega) are seen as none.
// Sampled loop: the plant discretised exactly with the zero-order hold (DiscretiseZoh), the
// controller by its exact one-period update (the discrete law of SampledController and `pbtune
// export`; u[k] reads e[k] with no computational delay, as the simulator runs it), the loop
// broken at u_j as above, L_j(z) on the unit circle z = e^{j w h} for 0 < w <= pi/h (Nyquist).
// The same definitions; a delay tau multiplies L_j by e^{-j w tau} (z^-d for d = tau f_s whole
// samples), so the delay margin is also given in samples, DM f_s. At Nyquist L_j is real: a
// negative L_j(-1) is a phase crossover there. Stable: every |z| < 1.
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "pbtune/control/controller.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/sim/linearise.hpp"

namespace pbtune {

// (24) at s = j omega. Units: K in N m/rad gives G in N m/rad; T in s, omega in rad/s.
std::complex<double> LagResponse(double K, double T, double alpha, double omega);

// The closed forms above for one joint. Throws InvalidParameter (keys K, T, alpha) unless
// K > 0, T > 0, alpha > 0.
struct LagFeatures {
  double K{0.0}, T{0.0}, alpha{0.0};  // N m/rad, s, 1
  double dc_gain{0.0};                // N m/rad, K
  double hf_gain{0.0};                // N m/rad, K / alpha
  double zero_frequency{0.0};         // rad/s, 1/T
  double pole_frequency{0.0};         // rad/s, 1/(alpha T)
  double max_lag_frequency{0.0};      // rad/s, 1/(T sqrt(alpha))
  double max_lag{0.0};                // rad, -asin((alpha - 1)/(alpha + 1)) (<= 0 for a lag)
  double gain_at_max_lag{0.0};        // N m/rad, K / sqrt(alpha)
};
LagFeatures LagFeaturesOf(double K, double T, double alpha);

struct AnalyzeOptions {
  int points_per_decade{50};  // Bode grid density, points per decade of omega (2 ... 10000)
  double decades{
      1.0};  // Bode grid: decades below the lowest and above the highest corner (0 < d <= 6)
  double sample_rate{1000.0};  // Hz, the controller rate of the sampled modes (> 0)
  // Throws InvalidParameter (keys points_per_decade, decades, sample_rate).
  void Validate() const;
};

// A log grid from omega_lo to omega_hi (rad/s, 0 < lo < hi), points_per_decade per decade, both
// ends included. Throws InvalidParameter (key omega) for a bad range.
std::vector<double> LogGrid(double omega_lo, double omega_hi, int points_per_decade);

// Per-joint compensator response, U = -C(j omega) E, C = G of (24) for the lag laws.
struct CompensatorBode {
  std::string joint;  // coordinate name of the actuated joint
  std::string
      law;  // "lag (24)", "saturated lag: linearisation (34)", "saturated lag: nominal (24)", "PID"
  bool has_features{false};  // a lag-type shape (K, T, alpha > 0) exists
  LagFeatures features;
  std::vector<double> omega;         // rad/s
  std::vector<double> magnitude;     // N m/rad (N/m)
  std::vector<double> magnitude_db;  // dB re 1 N m/rad, 20 log10 |C|
  std::vector<double> phase;         // rad, unwrapped from the lowest frequency
};

struct Mode {
  std::complex<double> s;         // 1/s: the continuous eigenvalue, or ln(z)/h when sampled
  std::complex<double> z;         // 1: the sampled eigenvalue (sampled modes only; 0 otherwise)
  double natural_frequency{0.0};  // rad/s, |s|
  double damping{0.0};            // 1, -Re(s)/|s| (1 for s = 0 by convention)
};

struct LoopMargins {
  std::string joint;  // the actuator input the loop is broken at
  bool has_gain_crossover{false};
  double gain_crossover{0.0};        // rad/s
  double phase_margin{0.0};          // rad
  double delay_margin{0.0};          // s (0 when the closed loop is not stable)
  double delay_margin_samples{0.0};  // 1, DM f_s (sampled loops only; 0 otherwise)
  bool has_phase_crossover{false};
  double phase_crossover{0.0};                 // rad/s
  double gain_margin{0.0};                     // 1 (ratio)
  std::vector<double> gain_crossovers;         // rad/s, every one found
  std::vector<double> phase_crossovers;        // rad/s
  std::vector<double> omega;                   // rad/s, the grid
  std::vector<std::complex<double>> response;  // L(j omega) on the grid, 1
};

// Margins of a loop transfer L(j omega) given as a function, crossings bracketed on `grid`
// (increasing, rad/s) and refined by bisection. Used on the broken loops; public for tests.
LoopMargins MarginsOf(const std::function<std::complex<double>(double)>& loop,
                      const std::vector<double>& grid, bool closed_loop_stable);

// The SISO transfer C (x I - A)^{-1} B + D of a state-space model (one input, one output) at the
// complex point x (s for a continuous model, z for a sampled one).
std::complex<double> TransferAt(const StateSpace& siso, std::complex<double> x);
// Continuous: the transfer at s = j omega.
std::complex<double> FrequencyResponse(const StateSpace& siso, double omega);
// Sampled with period h (s): the transfer at z = e^{j omega h}, omega in rad/s.
std::complex<double> SampledFrequencyResponse(const StateSpace& siso, double omega, double period);

// Margins of a sampled loop L(e^{j omega h}) given as a function of omega: MarginsOf on `grid`
// (increasing, rad/s, its last point pi/h), plus the phase crossover at Nyquist when L there is
// negative, and the delay margin in samples. Public for tests.
LoopMargins SampledMarginsOf(const std::function<std::complex<double>(double)>& loop,
                             const std::vector<double>& grid, bool closed_loop_stable,
                             double period);

// The loop broken at actuator j (see above): a SISO state-space whose transfer is L_j(s).
StateSpace BrokenLoop(const StateSpace& plant, const StateSpace& controller, int j);

struct Analysis {
  Vec q_star;                              // the linearisation point, rad (m)
  std::vector<CompensatorBode> bode;       // per joint; two per joint for the saturated law
  std::vector<Mode> continuous;            // sorted by natural frequency
  std::vector<Mode> sampled;               // at sample_rate
  double sample_rate{0.0};                 // Hz
  std::vector<LoopMargins> loops;          // per actuator, continuous loop
  std::vector<LoopMargins> sampled_loops;  // per actuator, sampled at sample_rate, up to Nyquist
};

// The whole analysis at q_a* (m entries). Throws InvalidParameter for bad options or a target
// of the wrong size, NumericalError when the linearisation is not finite.
Analysis Analyze(const Plant& plant, const Controller& controller, const Vec& qa_star,
                 const AnalyzeOptions& options = {});

}  // namespace pbtune
