// Export of the discrete-time law the sampled simulator runs: as C99, as ros2_control
// parameters and as a MATLAB script. The exported law is, sample for sample, the controller of
// `Simulate` in sampled mode (simulator.hpp): at t_k = k dt
//
//   e_k     = y_k - q_a*_k                 y_k the encoder reading (q quantised to `resolution`)
//   u_k     = clamp(u*_k + law(x_k, e_k), -limit, limit)         (the actuator clamp)
//   x_k+1   = Advance(x_k, e_k, dt)        the state over the period with e_k held
//   x_0     = InitialState(e_0)            (lag laws 0; PID integral 0, filter at e_0)
//
// with the discretisation of Controller::Advance (controller.hpp):
// * lag (22):          x_k+1 = e_k + (x_k - e_k) exp(-R_c K_I dt)                  exact
// * saturated lag (30): x_k+1 = e_k + asinh(sinh(b2 (x_k - e_k)) exp(-R_c K_I a2 b2 dt)) / b2
//                                                                                   exact
// * PID, no anti-windup: integral += e_k dt, filter = e_k + (filter - e_k) exp(-w_c dt)   exact
// * PID with anti-windup (clamping, back-calculation): `rk4_substeps` classical RK4 steps of
//   dt / rk4_substeps on the law's ODE with e_k held (the saturation it models is `law_limit`).
// The exponentials are computed here, once, with the expressions Advance uses, so an export
// and the simulator agree to the last bit on the same platform's libm.
//
// u* (the static compensation u = u* + v, control/compensation.hpp: the input that holds q*
// against gravity, a load or springs). Without Controller::gravity_compensation the simulator adds
// nothing and the export only has a hook: the C step adds u*_k from its caller (NULL: none)
// before the clamp, the MATLAB struct has u_star = zeros(m, 1), the ros2 file no u*. With it, the
// law carries u* = grad_{q_a} V(q*) of the export's target (DiscreteLaw::u_star: a coefficient
// of the C struct, which the step adds when its caller passes NULL; `u_star` in the ros2 and
// MATLAB files). u* depends on the target: a caller that moves the target passes the u* of the new
// one (for a plant whose V is linear in q_a, such as a loaded axis, it is the same for every
// target). u* is not in the controller state; a PID's anti-windup (clamping, back-calculation)
// tests u* + v, the input before the clamp, against law_limit, as Controller::Advance does.
//
// Units: SI; positions in the plant's unit (rad or m), efforts N m (N), gains as in the gain
// file (controller.hpp), times s, rates Hz.
#pragma once

#include <string>
#include <vector>

#include "pbtune/control/controller.hpp"
#include "pbtune/model/plant.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {

// Where the exported gains came from (written into every export). Labels the caller fills, as
// text: the export writes them into its files and opens no file by them.
struct ExportProvenance {
  std::string source;         // label: the gain file or simulate config, as the user named it
  std::string source_sha256;  // SHA-256 of its bytes, lowercase hex
  std::string plant;          // label: the plant file it was simulated with
  std::string plant_sha256;   // SHA-256 of the plant file's bytes (an overlay's, then its URDF's)
  std::string description;    // the file's description (may be empty)
};

// The discrete law of one controller at one rate, per-joint arrays in `joints` order. Plain
// vectors, not Vec: an export may have more joints than any plant pbtune simulates today.
struct DiscreteLaw {
  ControllerType family{ControllerType::kLag};
  AntiWindup anti_windup{AntiWindup::kNone};  // PID only
  std::vector<std::string> joints;            // actuated coordinates, in the plant's order
  std::string position_unit{"rad"};
  std::string force_unit{"N m"};
  double sample_rate{0.0};  // Hz, the rate the law was derived for
  double dt{0.0};           // s, the period the state advances over (the simulator's, to the bit)
  int rk4_substeps{Controller::kAdvanceSubsteps};  // PID with anti-windup only
  // Lag laws: K_P, K_I [force/position], R_c [position/(force s)]; saturated lag adds
  // alpha_1, alpha_2 [1], beta_1, beta_2 [1/position].
  std::vector<double> K_P, K_I, R_c, alpha_1, alpha_2, beta_1, beta_2;
  // PID: G_P [force/position], G_D [force s/position], G_I [force/(position s)],
  // derivative_cutoff [rad/s], tracking_time [s], law_limit [force] (the saturation its
  // anti-windup knows about).
  std::vector<double> G_P, G_D, G_I, derivative_cutoff, tracking_time, law_limit;
  // PID with back-calculation: G_I T_t per joint [force/position], the divisor of sat(v) - v in
  // Controller::Derivative; +inf where G_I = 0 (where Derivative adds no term).
  std::vector<double> back_divisor;
  // Per-period factor of the exact update: lag exp(-R_c K_I dt); saturated lag
  // exp(-R_c K_I a2 b2 dt); PID without anti-windup exp(-w_c dt) (unused with anti-windup).
  std::vector<double> decay;
  // Static compensation (controller's gravity_compensation): u* [force] at `target` [position],
  // m entries each; both empty without compensation.
  bool gravity_compensation{false};
  std::vector<double> target, u_star;
  std::vector<double> limit;       // force, actuator clamp |u_i| <= limit_i (+inf: none)
  std::vector<double> resolution;  // position/count of each reading (0: exact)
  ExportProvenance provenance;

  int m() const { return static_cast<int>(joints.size()); }
  int StateSize() const { return family == ControllerType::kPid ? 2 * m() : m(); }
  // Recomputes `decay` (and `back_divisor`) from the gains and dt, with the expressions of
  // Controller::Advance (and Controller::Derivative).
  void ComputeDecay();
  // Throws InvalidParameter: sizes, a positive finite rate and period, positive limits.
  void Validate() const;
};

// The law `Simulate(plant, controller, ., options)` runs toward the target q_a* `qa_star` (m
// entries; only a compensated controller needs one: u* = CompensationAt(controller, plant,
// qa_star)). Throws InputError when the options are continuous (no sample rate: nothing discrete
// to export) or a compensated controller has no target, InvalidParameter when the controller is
// invalid or the target off the assignable set.
DiscreteLaw MakeDiscreteLaw(const Controller& controller, const Plant& plant,
                            const SimOptions& options, const ExportProvenance& provenance,
                            const Vec& qa_star = Vec());

// ---- formats (src/export/export_c.cpp, export_ros2.cpp, export_matlab.cpp) ----
// All throw InputError for a name they cannot use.

// C99: a header (struct of coefficients, init / reset / step) and a source. `identifier` is
// the prefix of every symbol (a C identifier); `header_name` is what the source #includes.
struct CExport {
  std::string header;
  std::string source;
};
CExport ExportC(const DiscreteLaw& law, const std::string& identifier,
                const std::string& header_name);

// ros2_control parameters YAML: controller_manager (update_rate, the controller's type) and the
// controller's ros__parameters (joints, rate, per-joint gains and discrete coefficients, units,
// provenance). Throws InputError when the rate is not a whole number of Hz (update_rate is an
// integer in ros2_control).
std::string ExportRos2Control(const DiscreteLaw& law, const std::string& controller_name);

// MATLAB / Octave script: a struct `name` with every parameter and, for the linear laws, the
// discrete-time matrices x_k+1 = Ad x_k + Bd e_k, u_k = Cd x_k + Dd e_k (before the clamp).
std::string ExportMatlab(const DiscreteLaw& law, const std::string& name);

// A C / MATLAB identifier made from a file name's stem: characters outside [A-Za-z0-9_] become
// '_', and a leading digit gets the prefix "pbtune_".
std::string IdentifierFromStem(const std::string& stem);

}  // namespace pbtune
