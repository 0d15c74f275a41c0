# pbtune gain file: saturated lag (30) with gravity compensation for the PUMA 560 with flexible
# joints 1-3 (configs/robots/puma560.yaml; its stiffness, damping and encoders are ASSUMED, see
# there). HAND-CHOSEN from the plant as reasoned below, not tuned (no tune spec was run for it).
# Units: SI. K, K_P in N m/rad; T in s; alpha, alpha_1, alpha_2 dimensionless; beta in 1/rad;
# torques N m; angles rad, on the link side (the motor coordinates are the link-side angles of
# the motors, theta = motor angle / gear ratio).
# Actuated coordinates (the order of every list): joint1_motor, joint2_motor, joint3_motor,
# joint4, joint5, joint6.
#
# The plant's gravity (puma560.urdf, V_g = -sum m_i g . p_ci): pbtune's proven bound on its
# stiffness, k_g_bar = 86.0 N m/rad >= sup_q ||Hess V_g(q)||_2 (model/gravity_bound.hpp; joint 1
# turns about gravity, so its row is 0), and the largest ||Hess V_g|| of 10 000 sampled poses,
# 47.9 N m/rad: both printed by `pbtune verify configs/gains/puma560_satlag.yaml` (the C2
# lambda_min line). |u*| at the target is in verify's input_bound lines: (0, 33.4, 0.24, 0, 0.01,
# 0) N m.
# How each gain was chosen (control/compensation.hpp, verify.md):
# - C2 at every target (h11b's sufficient condition): the flexible joints' spring and K~_P in
#   series, K_i K~_P,i / (K_i + K~_P,i) = (723, 952, 476) N m/rad, and the wrist's K~_P = 120
#   N m/rad all exceed k_g_bar = 86.0 N m/rad; K~_P = K_P alpha_1 beta_1 (34) = (750, 1000, 500,
#   120, 120, 120) N m/rad. They are also high enough that the motors' Coulomb levels (24.7-27.2,
#   7.7-13.6, 5.6-7.1 N m, wrist 0.3-1.3 N m on the link side) leave stuck errors of at most
#   about F_c/(K~_P - k_g_bar) = (0.041, 0.015, 0.017, 0.038, 0.030, 0.023) rad ((0.039, 0.014,
#   0.016, 0.018, 0.014, 0.011) rad with the sampled 47.9 N m/rad in place of k_g_bar).
#   (For the saturated law no global statement is made: phi_1'' -> 0 for large errors.)
# - Input bound (32) with the room u* takes, K_P a1 + K_I a2 + max|u*| <= U_max (K_I =
#   (alpha - 1)/alpha K, (29)): 75 + 13.6 + 0 = 88.6 <= 97.6; 100 + 22.7 + 45.7 = 168.4 <= 186.4;
#   50 + 9.1 + 8.8 = 67.9 <= 89.4; wrist 12 + 1.8 + 0.03 = 13.9 <= 24.2, 20.1, 21.3 N m.
# - C1 (Theorem 1) rather than Corollary 1: the spring's damping couples each flexible joint's
#   link and motor, so D is not diagonal and verify tests lambda_min([[D, G], [G^T, R_c]]) > 0
#   itself (0.093 for these gains). The R_c were chosen by Corollary 1's rule as a proxy, R_c >
#   1/d with d the motor's own viscous term (5.80, 9.50, 3.98 N m s/rad) and the wrist's link
#   viscous terms (0.41, 0.43, 0.22): R_c = (0.33, 0.20, 0.50, 8.3, 8.3, 8.3) > (0.17, 0.11,
#   0.25, 2.4, 2.3, 4.6) rad/(N m s). alpha = 1.1 keeps K_I small (room in the input bound); T
#   is chosen with ~2x margin.
# - beta_2 = beta_1: the lag's saturation sets in at the same errors as the proportional part's.
description: hand-chosen saturated lag with gravity compensation for the PUMA 560 (not tuned)
plant: ../robots/puma560.yaml
# rad, q_a*: the motors that hold the links at q_l* = (0.5, -0.5, 0.5, 0.5, 0.5, 0.5) rad,
# theta* = q_l* + K^-1 g(q_l*) with g(q_l*) = (0, 33.4046, 0.2370) N m on joints 1-3 (the wrist
# is rigid: q_a = q_l there)
target: [0.5, -0.49832977, 0.50002370, 0.5, 0.5, 0.5]
sample_rate: 1000   # Hz, the controller rate of the design
controller:
  type: saturated_lag
  K: [300.0, 500.0, 200.0, 40.0, 40.0, 40.0]   # N m/rad
  T: [0.1, 0.1, 0.1, 0.03, 0.03, 0.03]          # s
  alpha: [1.1, 1.1, 1.1, 1.1, 1.1, 1.1]         # 1, > 1
  alpha_1: [0.25, 0.2, 0.25, 0.3, 0.3, 0.3]     # 1
  alpha_2: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]       # 1
  beta_1: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]  # 1/rad
  beta_2: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]  # 1/rad
  gravity_compensation: true
