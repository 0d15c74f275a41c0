# The PUMA 560 with flexible joints 1-3 (configs/robots/puma560.yaml) under the hand-chosen
# saturated lag with gravity compensation of configs/gains/puma560_satlag.yaml (the same gains,
# repeated here), rig-like: direction-dependent dry friction on the motors, 1 kHz sampled
# controller with zero-order hold, quantised encoders (1000 counts per motor revolution).
# Scenario: from rest at q = 0 (springs unloaded) to the links at q_l* = (0.5, -0.5, 0.5, 0.5,
# 0.5, 0.5) rad, given in link space (target_links): pbtune solves for the motors' q_a* = q_l* +
# K^-1 g(q_l*) that hold them (model/equilibrium.hpp; the gain file states the same q_a*).
# Units: targets in rad; times in s; rates in Hz; gain units next to each gain.
description: PUMA 560, saturated lag with gravity compensation, rig-like
plant: ../robots/puma560.yaml
controller:
  type: saturated_lag
  K: [300.0, 500.0, 200.0, 40.0, 40.0, 40.0]   # N m/rad
  T: [0.1, 0.1, 0.1, 0.03, 0.03, 0.03]          # s
  alpha: [1.1, 1.1, 1.1, 1.1, 1.1, 1.1]         # 1
  alpha_1: [0.25, 0.2, 0.25, 0.3, 0.3, 0.3]     # 1
  alpha_2: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]       # 1
  beta_1: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]  # 1/rad
  beta_2: [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]  # 1/rad
  gravity_compensation: true
simulation:
  mode: sampled
  sample_rate: 1000       # Hz, controller rate with zero-order hold
  quantisation: true
scenarios:
  step:
    type: step
    target_links: [0.5, -0.5, 0.5, 0.5, 0.5, 0.5]  # rad, q_l* (the links of joints 1-6)
    duration: 10.0        # s
