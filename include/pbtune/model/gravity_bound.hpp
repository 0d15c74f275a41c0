// A proven, configuration-independent bound on gravity's stiffness for a serial chain
// (model/serial_chain.hpp): B with |Hess V_g(q)_ij| <= B_ij for every q, and
// k_g_bar = ||B||_2 >= sup_q ||Hess V_g(q)||_2. And the sufficient condition it gives for the
// potential of a chain plant plus a stiffness on the actuated coordinates to be strictly convex
// on the whole space (verify's C3 for the lag (22), control/compensation.hpp).
//
// Notation: V_g(q) = -sum_k m_k g . c_k(q) (J), c_k body k's centre of mass in the base frame,
// g the gravity vector (m/s^2). Joint j (0-based, base to tip) moves bodies j..n-1; a_j is its
// unit axis and o_j the origin of body j's frame (the point the joint rotates about), both in
// the base frame and both moved by the joints before j only.
//
// Derivatives. For a point p or a direction d carried by the bodies behind joint i (i < j: the
// frame of joint j is one of them),
//   revolute i:  dp/dq_i = a_i x (p - o_i),  dd/dq_i = a_i x d;   prismatic i: dp/dq_i = a_i,
//   dd/dq_i = 0.
// So dc_k/dq_j = a_j x (c_k - o_j) (revolute j) or a_j (prismatic j) for k >= j, else 0, and for
// i <= j (H is symmetric: the entries with i > j are those of (j, i)):
//   i, j revolute:  d^2 c_k / dq_i dq_j = (a_i x a_j) x (c_k - o_j) + a_j x (a_i x (c_k - o_j))
//                                       = a_i x (a_j x (c_k - o_j))       (Jacobi's identity;
//                   for i = j the first term is 0 and the result the same: a_j, o_j do not move
//                   with q_j), of norm <= |c_k - o_j| (|a| = 1);
//   i revolute, j prismatic (i < j):  d(a_j)/dq_i = a_i x a_j, of norm <= 1;
//   i prismatic:  0 (a translation moves neither the directions a_j nor the differences c_k - o_j
//                 of the bodies behind it, and d(a_i)/dq_i = 0).
// Hence, with H = Hess V_g(q) and |g| the norm of gravity,
//   |H_ij| <= B_ij := |g| sum_{k >= j} m_k d_jk   (i <= j revolute),
//             B_ij := |g| sum_{k >= j} m_k        (i revolute, j prismatic),   B_ij := 0 (i
//             prismatic),
// where d_jk >= |c_k - o_j| for every q: by the triangle inequality along the chain,
//   |c_k - o_j| <= sum_{p = j+1..k} |o_p - o_{p-1}| + |com_k|,
// and |o_p - o_{p-1}| is |origin_translation_p| (a revolute joint p-1 turns the parent frame,
// which keeps that length) plus, for a prismatic joint p, its travel max |q_p| (o_p moves by
// a_p q_p along the axis), which must then be given. These lengths do not depend on q.
//
// Rows that vanish. A revolute joint j whose axis is parallel to gravity in every configuration
// gives dV_g/dq_j = -sum m_k g . (a_j x (c_k - o_j)) = 0 for every q, so row and column j of H
// are 0 and of B are set to 0. By the product-of-exponentials formula (the axis of joint j at q
// is e^{[a_0] q_0} ... e^{[a_{j-1}] q_{j-1}} a_j(0), the a_i at q = 0), a_j(q) = a_j(0) for every
// q when a_j(0) and the axes a_i(0) of every revolute joint i < j are parallel to g (|a x g| <=
// 1e-12 |g|): each factor then turns about g and leaves a vector parallel to g alone. Only that
// leading run of joints is zeroed (a horizontal rig: all of it; a PUMA: its first joint).
//
// From the entries to the norm: for unit x, y, |x^T H y| <= sum B_ij |x_i| |y_j| <= ||B||_2, so
// ||H||_2 <= ||B||_2 = lambda_max(B) (B symmetric, nonnegative). The eigenvalue is computed in
// floating point and enlarged by the relative factor 1 + 1e-12 (well above the symmetric
// eigensolver's rounding, ~n eps) so that k_g_bar stays an upper bound.
//
// Sharpness: a single pendulum (mass m at distance l) gives B = m |g| l, attained hanging
// (Hess V_g = m |g| l cos q); the planar 2-link arm in a vertical plane gives B = [[a + b, b],
// [b, b]] (a = (m_1 l_c1 + m_2 l_1) |g|, b = m_2 l_c2 |g|), equal to Hess V_g hanging straight
// down. Units: revolute rows and columns N m/rad; a revolute row with a prismatic column N
// (N m/m); prismatic-prismatic entries are 0.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pbtune/model/chain_plant.hpp"
#include "pbtune/model/serial_chain.hpp"

namespace pbtune {

struct GravityBound {
  Eigen::MatrixXd B;    // n x n, symmetric, |Hess V_g(q)_ij| <= B_ij for every q (units above)
  double k_g_bar{0.0};  // ||B||_2 (1 + 1e-12) >= sup_q ||Hess V_g(q)||_2; +inf when a needed
                        // prismatic travel is not given
  std::vector<bool> aligned;  // per joint: a revolute joint of the leading run parallel to g
};

// B and k_g_bar of `chain`. `travel`: per joint, max |q_j| over its range (m) for prismatic
// joints; empty or +inf where unknown, which makes B_ij and k_g_bar +inf only where a prismatic
// joint's travel enters a distance d_jk (a prismatic joint behind a revolute one). Throws
// InvalidParameter (key "travel") when travel has entries but not one per joint, or a negative
// or NaN entry.
GravityBound BoundGravityStiffness(const SerialChain<double>& chain,
                                   const std::vector<double>& travel = {});

// The sufficient condition for global strict convexity of
//   W(q) = V(q) + 1/2 sum_j k_j (q_a,j - c_j)^2 + (terms linear in q),
// V = V_g(q_l) + 1/2 sum_flexible K_j (q_l,j - theta_j)^2 the chain plant's potential
// (model/chain_plant.hpp) and k_j >= 0 a stiffness on joint j's actuated coordinate (its motor
// when flexible, else its link). Returns lambda_min(diag(s) - B), s_j = k_j (rigid joint) or
// K_j k_j / (K_j + k_j) (flexible: the spring and k_j in series); W is strictly convex on all of
// R^n when it is > 0. Proof: Hess W = Hess V + G diag(k) G^T is constant but for Hess V_g. Its
// block of the motors of the flexible joints is diag(K_j + k_j) > 0 and couples motor j to link
// j alone (by -K_j), so Hess W > 0 iff its Schur complement on the link coordinates,
// Hess V_g(q_l) + diag(s), is > 0 (K_j - K_j^2/(K_j + k_j) = s_j). For every x, with |x| the
// entrywise absolute value, x^T Hess V_g x >= -|x|^T B |x| and x^T diag(s) x = |x|^T diag(s) |x|,
// so x^T (Hess V_g + diag(s)) x >= |x|^T (diag(s) - B) |x| >= lambda_min(diag(s) - B) |x|^2.
// Implied by (and sharper than) min_j s_j > k_g_bar, since diag(s) - B >= (min s - ||B||_2) 1.
// `least_series` receives min_j s_j and `joint` the index of that joint. k has one entry per
// joint (p.joints()); throws InvalidParameter (key "stiffness") otherwise or for a negative
// entry.
double ConvexityMargin(const ChainPlantParams<double>& p, const GravityBound& bound,
                       const Eigen::VectorXd& k, double& least_series, int& joint);

// A lower bound on sup_q ||Hess V_g(q)||_2 by sampling, to show how far k_g_bar lies above what
// the chain reaches: the largest ||Hess V_g(q)||_2 over `poses` poses, each joint uniform in
// [-pi, pi] rad (revolute; V_g is 2 pi periodic there) or [-1, 1] m (prismatic), from a
// std::mt19937 seeded with `seed`; the Hessian by central differences (step 1e-5) of g(q) =
// grad V_g (GravityInto), symmetrised. N m/rad (N/m).
double SampledGravityStiffness(const SerialChain<double>& chain, int poses, unsigned seed);

}  // namespace pbtune
