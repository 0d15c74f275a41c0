# The PUMA 560 with flexible joints 1-3 (configs/robots/puma560.yaml) under the TUNED saturated
# lag with gravity compensation of configs/gains/puma560_satlag_tuned.yaml (written by pbtune tune
# configs/tune/puma560_satlag.yaml), rig-like: direction-dependent dry friction on the motors,
# 1 kHz sampled controller with zero-order hold, quantised encoders.
# Scenarios: the tune spec's, in link space (the motors' q_a* = q_l* + K^-1 g(q_l*) hold the
# links), each a step from rest at q = 0. `pbtune verify` on this file checks C2 and the input
# bound (32) at both targets.
# Units: targets in rad; times in s; rates in Hz.
description: PUMA 560, tuned saturated lag with gravity compensation, rig-like, the tune spec's steps
plant: ../robots/puma560.yaml
controller: ../gains/puma560_satlag_tuned.yaml
simulation:
  mode: sampled
  sample_rate: 1000       # Hz, controller rate with zero-order hold
  quantisation: true
metrics:
  final_window: 1.0       # s
scenarios:
  reach: {type: step, target_links: [0.5, -0.5, 0.5, 0.5, 0.5, 0.5], duration: 4.0}    # rad, s
  lift:  {type: step, target_links: [-0.8, 0.2, -0.3, -0.6, -0.9, 0.7], duration: 4.0}  # rad, s
