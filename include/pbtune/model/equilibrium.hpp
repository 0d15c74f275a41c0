// Equilibria from link targets and the static input that holds them (the paper's assignable
// equilibria (5), for any potential V: gravity plus springs).
//
// At rest with a constant input u*, the plant's Lagrangian form (plant.hpp) reduces to
//   grad V(q*) = G u*,   i.e.   grad_{q_u} V(q*) = 0   and   u* = grad_{q_a} V(q*),
// with the sign of NetForce: NetForce(q*, 0, G u*) = -grad V(q*) + G u* = 0.
//
// From desired link positions q_l* (one per joint, joint order) the configuration is explicit:
// * a chain's flexible joint j (Spong's spring K_j between link and motor, chain_plant.hpp): the
//   link row reads g_j(q_l*) + K_j (q_lj* - theta_j*) = 0, so theta_j* = q_lj* + g_j(q_l*) / K_j,
//   and u*_j = K_j (theta_j* - q_lj*) = g_j(q_l*);
// * a chain's rigid joint: its link is the actuated coordinate, q_aj* = q_lj*, u*_j = g_j(q_l*);
// * the 2DSFJ (horizontal, no gravity): theta* = q_l*, u* = 0; the single axis: q* = q_l*,
//   u* = -load_force.
// g(q_l) is the chain's gravity torque (serial_chain.hpp, RNEA(q_l, 0, 0)), N m (N).
#pragma once

#include "pbtune/model/plant.hpp"

namespace pbtune {

// q* (n entries, unactuated first) whose links sit at q_link (m entries, rad or m) at rest.
// Throws InvalidParameter("target") when q_link does not have m entries.
Vec EquilibriumFromLinks(const Plant& plant, const Vec& q_link);

// u* = grad_{q_a} V(q*) (m entries, N m or N): the constant input that holds q* when
// grad_{q_u} V(q*) = 0 (for any q*, the actuated rows of the static balance).
Vec StaticInput(const Plant& plant, const Vec& q_star);

}  // namespace pbtune
