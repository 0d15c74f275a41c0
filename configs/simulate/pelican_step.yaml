# The Pelican vertical 2-DoF direct-drive arm (configs/robots/pelican_2dof.yaml) under the
# hand-chosen saturated lag with gravity compensation of configs/gains/pelican_satlag.yaml (the
# same gains, repeated here), rig-like: direction-dependent dry friction, 1 kHz sampled controller
# with zero-order hold, quantised 8192 counts/rev encoders.
# Scenario: a set-point step from hanging at rest (q = 0) to q* = (0.8, 0.6) rad (rigid joints:
# the link positions are the actuated coordinates, so the target is in link space).
# Units: targets in rad; times in s; rates in Hz; gain units next to each gain.
description: Pelican, saturated lag with gravity compensation, rig-like
plant: ../robots/pelican_2dof.yaml
controller:
  type: saturated_lag
  K: [250.0, 60.0]        # N m/rad
  T: [0.05, 0.02]         # s
  alpha: [1.1, 1.1]       # 1
  alpha_1: [0.4, 0.2]     # 1
  alpha_2: [1.0, 0.3]     # 1
  beta_1: [1.0, 2.5]      # 1/rad
  beta_2: [1.0, 2.5]      # 1/rad
  gravity_compensation: true
simulation:
  mode: sampled
  sample_rate: 1000       # Hz, controller rate with zero-order hold
  quantisation: true
scenarios:
  step:
    type: step
    target: [0.8, 0.6]    # rad, q* (shoulder, elbow)
    duration: 5.0         # s
