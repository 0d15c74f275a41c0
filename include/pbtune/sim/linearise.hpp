// The closed loop linearised at the target xi* = (q*, qdot = 0, x_c = 0), as the simulator runs
// it: the plant without dry friction and quantisation (neither is differentiable), the
// controller through the same calls the simulator makes. Shared by verify (loop_stability) and
// analyze (modes, margins).
//
// Plant, state x = (q, qdot) (2n), input u (m), output e = q_a - q_a* (m):
//   x' = A x + B u,  e = C x,  A = [[0, I], [d qddot/d q, d qddot/d qdot]],  B = [0; d qddot/d u],
// with the Jacobians of the templated ForwardDynamics by forward-mode automatic differentiation
// (Eigen's AutoDiffScalar): exact to rounding.
// Controller at (x_c = 0, e = 0): x_c' = A_k x_c + B_k e (continuous: the law's Derivative) or
// x_c[k+1] = A_k x_c[k] + B_k e[k] (sampled: the law's Advance over one period, the exact update
// Controller::Advance, SampledController and `pbtune export` run), u = C_k x_c + D_k e (Output),
// by forward-mode automatic differentiation of the same templated laws
// (control/controller_law.hpp): exact to rounding, for the plant and the controller alike.
#pragma once

#include <Eigen/Core>

#include "pbtune/control/controller.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune {

// x' = A x + B w, y = C x + D w (continuous), or x[k+1] = A x[k] + B w[k] (sampled).
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
};

// The plant at (q*, 0) with the input held at u0 (m entries; empty: 0), see above: the operating
// point is an equilibrium when u0 = u*, the static input of q* (control/compensation.hpp), which
// matters where M depends on q (d qddot/d q then holds dM^{-1}/dq (G u0 - grad V)). Units: A in
// 1/s and 1/s^2 blocks, B in rad/(N m s^2) (m/(N s^2)), C dimensionless.
StateSpace LinearisePlant(const Plant& plant, const Vec& q_star, const Vec& u0 = Vec());

// The controller at (0, 0), sampled with `period` seconds or continuous (period ignored).
// A state that reaches neither u nor another state (a PID's integral with G_I = 0) is dropped:
// its mode (1, or 0) is not the loop's.
StateSpace LineariseController(const Controller& c, bool sampled, double period);

// The exact zero-order-hold discretisation of a continuous plant over `period` s:
// [[A_d, B_d], [0, I]] = exp([[A, B], [0, 0]] period); C and D unchanged.
StateSpace DiscretiseZoh(const StateSpace& plant, double period);

// The closed loop u = controller(e), e = plant output: state (plant, controller),
//   [[A + B D_k C, B C_k], [B_k C, A_k]].
// Continuous or sampled as its parts (both of the same kind).
Eigen::MatrixXd ClosedLoopMatrix(const StateSpace& plant, const StateSpace& controller);

}  // namespace pbtune
