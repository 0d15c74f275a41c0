// The static compensation u* of the lag laws (and the PID's feedforward) on a plant whose
// potential does not vanish at the target: gravity, a constant load, springs.
//
// Notation (paper eqs. (1)-(16)): q = (q_u, q_a), e = q_a - q_a*, xi* = (q*, 0, 0),
// H = 1/2 p^T M^{-1} p + V(q), H_d = H + Hbar. Units: u* in the plant's force unit (N m or N).
//
// Why it is needed. At xi* the gradient of (22) and (30) vanishes (e = 0, x_c = 0), so
// grad_q H_d(xi*) = grad V(q*). The assignable set (5) only makes grad_{q_u} V(q*) = 0; the
// actuated part u* := grad_{q_a} V(q*) is in general not zero (a vertical axis: u* = -load_force;
// a link under gravity g(q_u) behind a spring: u* = g(q_u*)), and then xi* is not an equilibrium
// of the loop: the lag's integral state cannot remove the offset, because at rest x_c = e and
// (25) reduces to u = -K_P e, so the loop rests where grad_{q_a} V(q) = -K_P e (e = -u*/K_P when
// V is linear in q_a): the critical point of H_d that verify's C2 line prints.
//
// The extended energy-shaping function. With Hbar of (22) or (30),
//
//   Hbar'(q_a, x_c) = Hbar(q_a, x_c) - u*^T (q_a - q_a*),
//
// the general law (10)-(11) gives xdot_c = -R_c grad_{x_c} Hbar' (unchanged: the new term has no
// x_c) and u = -grad_{q_a} Hbar' - 2 grad_{x_c} Hbar' = u* + (the output of (25) or (33)). So the
// compensated law is the plain law's output plus the constant u*, added before the actuator clamp
// (the export's "u = clamp(u* + v)"). The closed loop is (12)-(14) with H_d = H + Hbar', so
// Theorem 1's dissipation Hdot_d = -zeta^T [[D, G], [G^T, R_c]] zeta holds unchanged (the linear
// term changes neither the interconnection nor the damping): C1 is the same condition.
//
// C2 with u*. grad_p H_d = M^{-1} p = 0 and grad_{x_c} H_d = 0 at xi*, and
//   grad_q H_d(xi*) = grad V(q*) - G u*,
// which vanishes iff grad_{q_u} V(q*) = 0 (q* assignable, (5)) and grad_{q_a} V(q*) = u*. The
// linear term has no curvature, so Hess H_d(xi*) = blkdiag(Hess_{(q, x_c)}(V + Hbar), M^{-1}(q*)).
// Minimising Hbar over x_c (its Hessian in (e, x_c) is [[K_P + K_I, -K_I], [-K_I, K_I]] for (22),
// the same with K~_P = K_P a1 b1, K~_I = K_I a2 b2 for (30)) leaves the Schur complement K~_P on
// e, so with K~_I > 0 the Hessian is positive definite iff
//   Hess V(q*) + G diag(K~_P) G^T > 0.
// Rigid joints (q = q_a): K~_P,i > k_g(q*) := ||Hess V_gravity(q*)||_2 for every i suffices; a
// K~_P below the largest eigenvalue of -Hess V(q*) (an inverted pendulum's m g r) makes xi* a
// saddle. Flexible joints (V = V_g(q_u) + 1/2 ||q_u - q_a||^2_K): the Schur complement in q_a
// reduces it to Hess V_g(q_u*) + diag(K_i K~_P,i / (K_i + K~_P,i)) > 0 (the spring and K~_P in
// series must be stiffer than gravity is soft).
//
// Global minimum and C3. With x_c = e (where grad_{x_c} H_d = 0), H_d >= W(q) := V(q) -
// u*^T e + phi_1(e) (phi_1 = 1/2 ||e||^2_{K_P} for (22), sum K_P a1/b1 log cosh(b1 e) for (30)),
// and the argument of Corollary 1 leaves grad W(q) = 0 on the invariant set. If W is strictly
// convex, q* (where grad W = 0 by C2) is its only critical point: xi* is the global minimum of
// H_d and C3 (16) holds. Sufficient: Hess V(q) + G diag(phi_1''(e)) G^T > 0 for every q, e.g. for
// the lag (22) on rigid joints min_i K_P,i > sup_q ||Hess V_gravity(q)||_2 (the largest gravity
// stiffness anywhere; flexible joints: the series form above with the sup). What verify checks
// for the lag on a chain is model/gravity_bound.hpp's ConvexityMargin with k = K_P (proved
// there): lambda_min(diag(s) - B) > 0, s_i = K_P,i (rigid) or K_i K_P,i / (K_i + K_P,i)
// (flexible), B the entrywise bound |Hess V_g(q)| <= B for all q; it is implied by min_i s_i >
// k_g_bar = ||B||_2 >= sup_q ||Hess V_g(q)||_2. Then H_d >= W(q) >= W(q*) = H_d(xi*), with
// equality only at xi*: the minimum is global (strict). For (30) phi_1'' =
// K_P a1 b1 sech^2(b1 e) -> 0 as |e| -> inf, so with a non-zero gravity Hessian W is never
// convex everywhere: only the local statement (C2) is made. For pbtune's families without
// gravity, V is the quadratic spring energy (2DSFJ, Hess V >= 0) or linear in q (single axis,
// V = -load_force q): the linear term keeps W as convex as before, and W is strictly convex
// whenever K~_P > 0.
//
// The input bound. The compensated saturated law gives |u_i| <= K_P,i a1,i + K_I,i a2,i + |u*_i|,
// so (32) with an actuator limit becomes K_P,i a1,i + K_I,i a2,i + |u*_i| <= U_max,i; the lag's
// sublevel set argument (verify's input_regime) keeps |u_i - u*_i| <= U_max,i - |u*_i|.
//
// Set-point changes. u* depends on the target: a run with a set-point schedule uses u* of the
// target in force (the simulator recomputes it at each change, as it re-reads q_a*).
#pragma once

#include "pbtune/control/controller.hpp"
#include "pbtune/model/plant.hpp"

namespace pbtune {

// Throws InvalidParameter (key "target") naming every unactuated coordinate that is not at rest at
// q* when q* is off the assignable set (5), |grad_{q_u} V(q*)| > 1e-9 (force unit), or when q*
// has not n entries. u* = StaticInput(plant, q*) (model/equilibrium.hpp) holds q* only then.
void RequireAssignable(const Plant& plant, const Vec& q_star);

// The u* that `controller` adds at the target q_a* (m entries): StaticInput(plant, q*) with q* =
// plant.Equilibrium(qa_star), after RequireAssignable, when Controller::gravity_compensation is on;
// else zeros. Constant forces of dry friction (its offsets) are friction's, not V's: not in u*.
Vec CompensationAt(const Controller& controller, const Plant& plant, const Vec& qa_star);

}  // namespace pbtune
