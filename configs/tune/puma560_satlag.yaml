# Tune spec: saturated lag compensator (30) with gravity compensation u* for the PUMA 560 with
# flexible joints 1-3 (configs/robots/puma560.yaml: harmonic drives ASSUMED, 6 actuated joints,
# 42 design variables) on the rig-like model (1 kHz sampled controller with zero-order hold,
# quantised encoders, direction-dependent dry friction on the motors).
# Scenarios in link space (target_links: the links' q_l*; q_a* = q_l* + K^-1 g(q_l*) for the
# flexible joints, model/equilibrium.hpp), each a step from rest at q = 0 (springs unloaded):
# "reach" to the simulate config's q_l* = (0.5, -0.5, 0.5, 0.5, 0.5, 0.5) rad and "lift" to
# (-0.8, 0.2, -0.3, -0.6, -0.9, 0.7) rad, where the upper arm (joint 2) holds a larger gravity
# torque (u*_2 = 37.4 N m against 33.4 N m at reach).
# Constraints (docs/tune.md): C1 (Theorem 1) with margin 0.1 for the non-diagonal D (the
# springs' damping couples link and motor), the input bound (32) with the room u* takes at every
# target, the linearisation's lag, C2's Hessian and the sampled loop's stability at every
# target (no C3: verify makes only C2's local statement for the saturated lag), and each
# scenario's requirements: overshoot <= 40 % and steady-state error <= 5 mrad on every link.
# Why the requirements: on cost alone the search traded overshoot for speed and ended at about
# 72 % (docs/robots.md). The law has no derivative action and C1 bounds the damping the lag adds
# by the plant's own (1/R_c < D_a), so a 0.5 rad step is damped mostly by dry friction: the
# torque that drives a joint, K_P alpha_1 (with beta_1 large the law acts as a bounded push),
# must stay near the joint's Coulomb level, and large beta_1 keeps the push near the target so
# that the error at rest stays small. Hence beta_1 up to 500 1/rad and the initial alpha_1 by
# that rule: K_P alpha_1 = 1.3 x the larger Coulomb level on joints 1-5 (joint 6: 1.04 x); the
# initial beta_1 is 300 1/rad (joint 6: 120, where 300 leaves the sampled loop linearised at the
# target unstable, a mode growing at 0.08 1/s). That start meets every constraint.
# Units: bounds in the unit beside each variable; targets in rad; times in s; rates in Hz.
# Actuated coordinates (the order of every list): joint1_motor, joint2_motor, joint3_motor,
# joint4, joint5, joint6.
description: saturated lag with gravity compensation for the PUMA 560, link-space steps, rig-like
plant: ../robots/puma560.yaml
controller:
  type: saturated_lag
  gravity_compensation: true   # u = u* + law, u* = grad_{q_a} V(q*) of each target
design:  # initial: K, T, alpha, alpha_2, beta_2 of configs/gains/puma560_satlag.yaml (hand-chosen); alpha_1, beta_1 by the rule above
  K:
    min: [20.0, 20.0, 20.0, 2.0, 2.0, 2.0]
    max: [3000.0, 3000.0, 3000.0, 400.0, 400.0, 400.0]
    initial: [300.0, 500.0, 200.0, 40.0, 40.0, 40.0]                          # N m/rad
  T:
    min: [0.005, 0.005, 0.005, 0.005, 0.005, 0.005]
    max: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
    initial: [0.1, 0.1, 0.1, 0.03, 0.03, 0.03]                                # s
  alpha:
    min: [1.001, 1.001, 1.001, 1.001, 1.001, 1.001]
    max: [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
    initial: [1.1, 1.1, 1.1, 1.1, 1.1, 1.1]                                   # 1
  alpha_1:
    min: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
    max: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
    initial: [0.118, 0.035, 0.046, 0.042, 0.034, 0.021]                       # 1
  alpha_2:
    min: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
    max: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
    initial: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]                                   # 1
  beta_1:
    min: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    max: [500.0, 500.0, 500.0, 500.0, 500.0, 500.0]
    initial: [300.0, 300.0, 300.0, 300.0, 300.0, 120.0]                       # 1/rad
  beta_2:
    min: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    max: [50.0, 50.0, 50.0, 50.0, 50.0, 50.0]
    initial: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]                             # 1/rad
simulation:
  mode: sampled
  sample_rate: 1000      # Hz
  quantisation: true
metrics:
  final_window: 1.0      # s
scenarios:
  reach: {type: step, target_links: [0.5, -0.5, 0.5, 0.5, 0.5, 0.5], duration: 4.0, weight: 1.0,
          requirements: {overshoot: 40.0, steady_state_error: 0.005}}     # rad, s; %, rad
  lift:  {type: step, target_links: [-0.8, 0.2, -0.3, -0.6, -0.9, 0.7], duration: 4.0, weight: 1.0,
          requirements: {overshoot: 40.0, steady_state_error: 0.005}}     # rad, s; %, rad
cost:
  coordinates: [joint1, joint2, joint3, joint4, joint5, joint6]   # the links: what the task needs
  steady_state_error: {weight: 1.0, scale: 0.002}  # rad
  overshoot:          {weight: 1.0, scale: 5.0}    # %
  settling_time:      {weight: 0.1, scale: 1.0}    # s
  iae:                {weight: 1.0, scale: 0.1}    # rad s
  input_variation:    {weight: 0.1, scale: 1.0}    # N m/s, penalises chatter at rest
constraints:
  corollary1_margin: 0.1   # C1 with R_c / 1.1
search:
  max_evaluations: 4000
  seed: 1
  threads: 2
  global_fraction: 0.3
