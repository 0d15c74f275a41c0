// Friction maps: the steady friction of a coordinate measured at constant velocities (a table of
// (velocity, friction) points, or constant-velocity runs of a log from which the points are
// derived), fitted with the plant's friction law.
//
// The steady force that holds coordinate c at the constant velocity v != 0 is
//   f(v) = offset + sgn(v) (F_c,d + (F_s,d - F_c,d) exp(-|v / v_s,d|^delta_d)) + d_f,d v + D_cc v,
// d = sgn(v) the direction (friction.hpp's sliding force, plus the viscous damping D of the
// plant). Free parameters (per coordinate, a subset of): coulomb, breakaway, stribeck_velocity,
// offset and viscous (D_cc, as in an identify config); the rest keep the plant's values, and a
// breakaway level that is not free keeps its ratio to a free Coulomb level. With per_direction,
// coulomb, breakaway and stribeck_velocity have one value per direction (the plant's friction
// becomes asymmetric); the offset is then not separable from the two Coulomb levels and must
// not be free.
//
// Each coordinate is its own least-squares problem (Ceres, bounds of the free parameters) in the
// residuals r_i = f(v_i) - f_i with equal weights. Standard deviations: the covariance
// s^2 (J^T J)^-1 at the estimate, s^2 = sum r_i^2 / (N - p) the residual variance. The
// identifiability rule of identify.hpp applies to J^T J with every column scaled by its
// parameter's scale: a condition number or a relative standard deviation of the weakest direction
// above its limit is a NumericalError naming the parameters of that direction.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pbtune/identify/identify.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune {

// One steady point of a coordinate's friction map.
struct FrictionPoint {
  double velocity{0.0};  // rad/s (m/s), non-zero
  double friction{0.0};  // N m (N): the force that keeps the coordinate at that velocity
  // For messages and the report only (the caller fills it, e.g. "map.csv row 7"); no file is
  // opened by the fit.
  std::string label;
};

// A constant-velocity run: the steady part [t0, t1] of a log in which coordinate `coordinate`
// moves at a constant velocity.
struct SteadyRun {
  int coordinate{0};
  double t0{0.0}, t1{0.0};  // s
  std::string label;        // for messages only (the caller fills it)
};

// The steady point of a run (coordinate actuated): the velocity is the least-squares slope of the
// logged position over [t0, t1]; the friction is the mean over the same samples of the logged
// input minus the plant's position forces at the logged positions (springs, load: the grad V(q)
// of plant.hpp), which at a steady velocity is what the friction and the damping take.
// Accelerations and the velocity coupling of other coordinates are neglected (a steady run has
// none). Throws InputError naming the run's label when fewer than 3 samples lie in [t0, t1] or
// the coordinate is not actuated.
FrictionPoint SteadyFriction(const LogData& log, const Plant& plant, const SteadyRun& run);

struct FrictionMapOptions {
  bool per_direction{false};  // coulomb, breakaway, stribeck_velocity per direction of motion
  IdentifiabilityOptions identifiability;
  SolverOptions solver;
  int max_iterations{100};
  // Throws InvalidParameter naming the key ("max_iterations", "solver.function_tolerance",
  // "identifiability.max_condition", ...) when a value breaks its rule.
  void Validate() const;
};

// One estimated parameter of a friction map.
struct FrictionMapParameter {
  FreeParameter free;  // id, initial value, bounds
  int direction{0};    // +1, -1: that direction's level (per_direction); 0: both directions
  double estimate{0.0}, std_dev{0.0};  // the parameter's unit
};

// The fit of one coordinate's map.
struct FrictionMapFit {
  int coordinate{0};
  std::size_t points{0}, positive{0}, negative{0};  // points, of them with v > 0 and v < 0
  std::vector<FrictionMapParameter> parameters;
  Eigen::MatrixXd correlation;  // p x p, 1
  double sigma2{0.0};           // s^2, the force unit squared
  double rms{0.0};              // of the residuals, the force unit
  double condition{0.0};        // of the scaled information matrix
  int iterations{0};
  bool converged{false};    // Ceres' CONVERGENCE
  std::string termination;  // Ceres' message
};

struct FrictionMapResult {
  Plant plant;  // the nominal plant with the estimates (asymmetric friction when per_direction)
  std::vector<FrictionMapFit> fits;   // one per coordinate with data, in coordinate order
  std::vector<std::string> warnings;  // a solve that did not converge
  std::vector<std::string> notes;     // an estimate at its bound
  // Whether the estimates can be used (every solve converged), and why not; like Ceres'
  // Summary::IsSolutionUsable() and message.
  bool usable() const { return warnings.empty(); }
  std::string message;  // "converged", or the first warning
};

// The name of a friction map parameter: the plant's name ("axis.coulomb"), with " (positive)"
// or " (negative)" for a per-direction level.
std::string FrictionMapParameterName(const Plant& plant, const FrictionMapParameter& p);

// Fits the map `points` (per coordinate of `plant`, n entries; an empty list = no data) with the
// free parameters `free` (only friction kinds and viscous; each coordinate with points needs one
// and each free parameter's coordinate needs points). `label` names the problem in messages
// (the caller fills it, e.g. the config's path). Throws InputError for data that do not fit the
// problem (a zero velocity, too few points for the free parameters, a per-direction level
// without points of that direction) and NumericalError for a rank-deficient problem or a failed
// solve.
FrictionMapResult FitFrictionMap(const Plant& plant, const std::vector<FreeParameter>& free,
                                 const std::vector<std::vector<FrictionPoint>>& points,
                                 const FrictionMapOptions& options, const std::string& label);

// The steady force of coordinate c's model at velocity v (the law above, with plant's values).
double SteadyFrictionForce(const Plant& plant, int c, double v);

}  // namespace pbtune
