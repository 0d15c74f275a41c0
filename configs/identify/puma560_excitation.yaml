# An excitation run of the PUMA 560 (configs/robots/puma560.yaml) for the identify example
# (docs/identify.md): the hand-chosen saturated lag with gravity compensation of
# configs/gains/puma560_satlag.yaml (the same gains) holding the motors of joints 1-3 at
# (0, -0.5, 0.5) rad while the wrist joints 4-6 move between 12 random set points in +-1 rad,
# 12 s, rig-like (direction-dependent dry friction, 1 kHz sampled controller, quantised
# encoders). pbtune simulate writes out/puma560.csv.
# Units: gains as noted; targets rad (q_a*: motors 1-3, joints 4-6); times s; rates Hz.
description: PUMA 560, wrist excitation under the saturated lag with gravity compensation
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
  excite:
    type: set_points
    duration: 12.0        # s
    set_points:           # s, rad (q_a*)
      - {time: 0.00, target: [0.0, -0.5, 0.5, 0.25, 0.48, 0.59]}
      - {time: 1.00, target: [0.0, -0.5, 0.5, 0.88, 0.48, 0.84]}
      - {time: 2.00, target: [0.0, -0.5, 0.5, -0.94, -0.07, 0.89]}
      - {time: 3.00, target: [0.0, -0.5, 0.5, 0.30, 0.80, -0.77]}
      - {time: 4.00, target: [0.0, -0.5, 0.5, -0.06, -0.51, 0.09]}
      - {time: 5.00, target: [0.0, -0.5, 0.5, 0.15, -0.97, -0.57]}
      - {time: 6.00, target: [0.0, -0.5, 0.5, -0.44, 0.83, 0.53]}
      - {time: 7.00, target: [0.0, -0.5, 0.5, -0.68, 0.59, -0.72]}
      - {time: 8.00, target: [0.0, -0.5, 0.5, 0.23, -0.75, -1.00]}
      - {time: 9.00, target: [0.0, -0.5, 0.5, 0.74, -0.58, -0.57]}
      - {time: 10.00, target: [0.0, -0.5, 0.5, 0.96, 0.74, -0.42]}
      - {time: 11.00, target: [0.0, -0.5, 0.5, 0.92, 0.08, 0.36]}
