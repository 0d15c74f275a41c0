# The Pelican vertical 2-DoF direct-drive arm (configs/robots/pelican_2dof.yaml) under the TUNED
# saturated lag with gravity compensation of configs/gains/pelican_satlag_tuned.yaml (written by
# pbtune tune configs/tune/pelican_satlag.yaml), rig-like: direction-dependent dry friction, 1 kHz
# sampled controller with zero-order hold, quantised 8192 counts/rev encoders.
# Scenarios: the tune spec's, in link space (rigid joints: q_a* = q_l*), each a step from hanging
# at rest (q = 0). `pbtune verify` on this file checks C2 and the input bound (32) at both targets.
# Units: targets in rad; times in s; rates in Hz.
description: Pelican, tuned saturated lag with gravity compensation, rig-like, the tune spec's steps
plant: ../robots/pelican_2dof.yaml
controller: ../gains/pelican_satlag_tuned.yaml
simulation:
  mode: sampled
  sample_rate: 1000       # Hz, controller rate with zero-order hold
  quantisation: true
metrics:
  final_window: 1.0       # s
scenarios:
  up:  {type: step, target_links: [0.8, 0.6], duration: 4.0}    # rad, s
  out: {type: step, target_links: [1.4, -0.9], duration: 4.0}   # rad, s
