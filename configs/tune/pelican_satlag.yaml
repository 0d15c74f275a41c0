# Tune spec: saturated lag compensator (30) with gravity compensation u* for the Pelican vertical
# 2-DoF direct-drive arm (configs/robots/pelican_2dof.yaml: rigid joints, gravity,
# direction-dependent dry friction, limits 150 and 15 N m) on the rig-like model (1 kHz sampled
# controller with zero-order hold, quantised 8192 counts/rev encoders, dry friction).
# Scenarios in link space (target_links: the links' q_l*; for rigid joints q_a* = q_l*), each a
# step from hanging at rest (q = 0): "up" to the simulate config's (0.8, 0.6) rad, "out" to
# (1.4, -0.9) rad, where the shoulder holds nearly its largest gravity torque (u*_1 = 11.6 N m).
# A plant variant with 30 % more dry friction (weight 0.5) keeps the design from relying on the
# assumed levels.
# Constraints (docs/tune.md): Corollary 1 with margin 0.1 (D is diagonal for rigid joints), the
# input bound (32) with the room u* takes at every target, the linearisation's lag, and C2's
# Hessian at every target.
# Units: bounds in the unit beside each variable; targets in rad; times in s; rates in Hz.
description: saturated lag with gravity compensation for the Pelican, link-space steps, rig-like
plant: ../robots/pelican_2dof.yaml
controller:
  type: saturated_lag
  gravity_compensation: true   # u = u* + law, u* = grad_{q_a} V(q*) of each target
design:  # initial: the hand-chosen design of configs/gains/pelican_satlag.yaml
  K:       {min: [10.0, 1.0], max: [1000.0, 100.0], initial: [250.0, 60.0]}   # N m/rad
  T:       {min: [0.005, 0.005], max: [1.0, 1.0], initial: [0.05, 0.02]}     # s
  alpha:   {min: [1.001, 1.001], max: [3.0, 3.0], initial: [1.1, 1.1]}       # 1
  alpha_1: {min: [0.01, 0.01], max: [2.0, 2.0], initial: [0.4, 0.2]}         # 1
  alpha_2: {min: [0.01, 0.01], max: [2.0, 2.0], initial: [1.0, 0.3]}         # 1
  beta_1:  {min: [0.1, 0.1], max: [50.0, 50.0], initial: [1.0, 2.5]}         # 1/rad
  beta_2:  {min: [0.1, 0.1], max: [50.0, 50.0], initial: [1.0, 2.5]}         # 1/rad
simulation:
  mode: sampled
  sample_rate: 1000      # Hz
  quantisation: true
metrics:
  final_window: 1.0      # s
scenarios:
  up:  {type: step, target_links: [0.8, 0.6], duration: 4.0, weight: 1.0}    # rad, s
  out: {type: step, target_links: [1.4, -0.9], duration: 4.0, weight: 1.0}   # rad, s
variants:
  nominal: {weight: 1.0}
  sticky:  {weight: 0.5, friction_scale: 1.3}   # dry friction levels x 1.3
cost:
  coordinates: [shoulder, elbow]
  steady_state_error: {weight: 1.0, scale: 0.002}  # rad (about 2.6 encoder counts)
  overshoot:          {weight: 1.0, scale: 5.0}    # %
  settling_time:      {weight: 0.1, scale: 1.0}    # s
  iae:                {weight: 1.0, scale: 0.1}    # rad s
  input_variation:    {weight: 0.1, scale: 1.0}    # N m/s, penalises chatter at rest
constraints:
  corollary1_margin: 0.1   # R_c >= 1.1 / D_a
search:
  max_evaluations: 3000
  seed: 1
  threads: 2
  global_fraction: 0.5
