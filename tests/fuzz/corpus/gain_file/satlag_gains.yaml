controller:
  type: saturated_lag
  K_P: [0.6]
  K_I: [0.3]
  R_c: [40.0]
  alpha_1: [0.5]
  alpha_2: [0.2]
  beta_1: [2.0]
  beta_2: [1.0]
