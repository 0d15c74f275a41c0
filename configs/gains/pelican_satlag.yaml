# pbtune gain file: saturated lag (30) with gravity compensation for the Pelican vertical 2-DoF
# direct-drive arm (configs/robots/pelican_2dof.yaml). HAND-CHOSEN from the plant as reasoned
# below, not tuned (no tune spec was run for it).
# Units: SI. K, K_P in N m/rad; T in s; alpha, alpha_1, alpha_2 dimensionless; beta in 1/rad;
# torques N m; angles rad (measured from the downward vertical, as in the URDF).
#
# The plant (pelican_2dof.urdf, Kelly, Santibanez, Loria 2005, Table 5.1): V = -a cos q1 -
# b cos(q1 + q2), a = (m1 lc1 + m2 l1) g = 11.51 N m, b = m2 lc2 g = 0.460 N m. So
#   |u*_1| = |g_1(q*)| <= a + b = 11.97 N m, |u*_2| <= b = 0.46 N m anywhere, and
#   Hess V = [[a c1 + b c12, b c12], [b c12, b c12]]: its largest norm anywhere (q = 0, hanging)
#   is sup ||Hess V||_2 = 12.0 N m/rad, which pbtune's proven bound k_g_bar (model/gravity_bound.hpp)
#   attains: `pbtune verify configs/gains/pelican_satlag.yaml` prints it in the C2 lambda_min line
#   (k_g_bar = 11.9857 N m/rad, and the largest of 10 000 sampled poses).
# How each gain was chosen (control/compensation.hpp, verify.md):
# - C2 at EVERY target (the local minimum of H_d at xi*, h11b's sufficient rigid-joint condition
#   K~_P,i > k_g_bar): the linearised gains (34) K~_P = K_P alpha_1 beta_1 = (100, 30) N m/rad are
#   8x and 2.5x above k_g_bar = 12.0 N m/rad. (For the saturated law (30) no global statement is made:
#   phi_1'' -> 0 for large errors, compensation.hpp.) The shoulder's K~_P is also high enough that
#   its Coulomb level (5.6-7.2 N m) leaves a stuck error of at most F_s/K~_P ~ 0.08 rad.
# - Input bound (32) with the room u* takes: K_P a1 + K_I a2 + |u*| <= U_max for every target:
#   shoulder 250*0.4 + 22.7*1.0 + 11.97 = 134.7 <= 150 N m; elbow 60*0.2 + 5.45*0.3 + 0.46 = 14.1
#   <= 15 N m (K_I = (alpha - 1)/alpha K, (29)).
# - Corollary 1, R_c = 1/((alpha - 1) T K) > 1/D_a with D_a the overlay's symmetric link viscous
#   terms in D (1.95 and 0.175 N m s/rad; the direction-dependent excess is friction's): shoulder R_c = 1/(0.1*0.05*250) = 0.80
#   > 0.51 rad/(N m s); elbow 1/(0.1*0.02*60) = 8.3 > 5.7 rad/(N m s). alpha = 1.1 keeps K_I
#   small (room in the input bound) and T is the largest value the margin allows with ~1.5x.
# - beta_2 = beta_1 / 2.5 (shoulder) and = beta_1 (elbow): the lag's saturation sets in at the
#   same errors as the proportional part's.
description: hand-chosen saturated lag with gravity compensation for the Pelican (not tuned)
plant: ../robots/pelican_2dof.yaml
target: [0.8, 0.6]  # rad, q_a* = q* (rigid joints) for verify
sample_rate: 1000   # Hz, the controller rate of the design
controller:
  type: saturated_lag
  K: [250.0, 60.0]        # N m/rad
  T: [0.05, 0.02]         # s
  alpha: [1.1, 1.1]       # 1, > 1
  alpha_1: [0.4, 0.2]     # 1
  alpha_2: [1.0, 0.3]     # 1
  beta_1: [1.0, 2.5]      # 1/rad
  beta_2: [1.0, 2.5]      # 1/rad
  gravity_compensation: true
