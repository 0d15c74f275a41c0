# The Pelican vertical 2-DoF direct-drive arm (configs/robots/pelican_2dof.yaml) under the
# hand-chosen saturated lag with gravity compensation of configs/gains/pelican_satlag.yaml (the
# same gains, repeated here), ideal: no friction, continuous controller, exact
# encoders (the plant with ideal: true).
# Scenario: a set-point step from hanging at rest (q = 0) to q* = (0.8, 0.6) rad (rigid joints:
# the link positions are the actuated coordinates, so the target is in link space).
# Units: targets in rad; times in s; rates in Hz; gain units next to each gain.
description: Pelican, saturated lag with gravity compensation, ideal model
plant: {file: ../robots/pelican_2dof.yaml, ideal: true}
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
  mode: continuous
  step: 0.001           # s, RK4 step
scenarios:
  step:
    type: step
    target: [0.8, 0.6]    # rad, q* (shoulder, elbow)
    duration: 15.0        # s (the slowest mode decays at 1.55 1/s, verify's loop_stability)
