# Gain file that is MEANT TO FAIL: a lag whose (alpha - 1) T K = (0.8, 0.6) exceeds the motors'
# damping D_a = (0.30, 0.14) N m s/rad, so R_c < 1/D_a and the block matrix of C1 is indefinite.
# CI runs pbtune verify on it and asserts that exactly the checks below fail.
# Units: K in N m/rad, T in s, alpha dimensionless.
description: counter-example to Corollary 1
plant: ../plants/quanser_2dsfj.yaml
target: [1.0, -1.0]    # rad
expected_failures:
  corollary1: "R_c = (1.25, 1.67) rad/(N m s) < 1/D_a = (3.33, 7.14)"
  C1: "with R_c < 1/D_a the damping block [[D, G], [G^T, R_c]] is indefinite"
  energy_decrease: "and H_d does rise along closed-loop runs (Theorem 1 no longer holds)"
controller:
  type: lag
  K: [0.4, 0.6]        # N m/rad
  T: [2.0, 1.0]        # s
  alpha: [2.0, 2.0]    # 1
