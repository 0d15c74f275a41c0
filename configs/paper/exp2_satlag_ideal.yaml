# Experiment 2 (Hamada et al. 2020, Section IV-C, Figs. 5-6): saturated lag compensator (30)
# On the model the theory covers: Table I only, continuous controller, exact measurements.
# Limits |u_1| <= 0.5 N m, |u_2| <= 0.35 N m. Scenario step = Fig. 5 (no constraint);
# clamp = Fig. 6 (every angle held at 0 for t <= 2 s, then released).
# Units: targets in rad; times in s; rates in Hz; gain units next to each gain.
description: Exp. 2 saturated lag, ideal model
plant: {file: ../plants/quanser_2dsfj.yaml, ideal: true, actuator_limit: [0.5, 0.35]}  # N m
controller:
  type: saturated_lag
  K: [0.15, 1.2]       # N m/rad
  T: [2.0, 1.0]        # s
  alpha: [1.7, 1.01]   # 1
  alpha_1: [1.7, 0.29] # 1
  alpha_2: [4.0, 0.7]  # 1
  beta_1: [0.8, 2.8]   # 1/rad
  beta_2: [0.8, 2.8]   # 1/rad
# The paper's values break their own bound (32) by 0.4 % and 1.8 %: pbtune verify reports it.
expected_failures:
  input_bound: "paper's Exp. 2 gains: K_P alpha_1 + K_I alpha_2 = (0.502, 0.356) N m > limits (0.5, 0.35) N m"
simulation:
  mode: continuous
  step: 0.001          # s, RK4 step
scenarios:
  step:
    type: step
    target: [1.0, -1.0]  # rad, q_a*
    duration: 10.0       # s
  clamp:
    type: clamp
    target: [1.0, -1.0]  # rad, q_a*
    release_time: 2.0    # s, links held until then
    duration: 12.0       # s
