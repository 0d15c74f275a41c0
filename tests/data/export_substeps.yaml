# Export test config (tests/export_test.cpp): a saturated lag on the single rotary axis at
# 500 Hz with 3 plant steps per sample and exact (unquantised) readings, so that the export's
# period is the simulator's h * substeps and its resolution is 0.
# Units: K in N m/rad, T in s, alpha and alpha_l dimensionless, beta_l in 1/rad; targets rad;
# times s; rates Hz; forces N m.
description: saturated lag on the rotary axis, 500 Hz, 3 substeps, exact readings
plant: ../../configs/plants/rotary_axis.yaml
controller:
  type: saturated_lag
  K: [0.5]             # N m/rad
  T: [1.0]             # s
  alpha: [1.5]         # 1
  alpha_1: [1.2]       # 1
  alpha_2: [0.8]       # 1
  beta_1: [2.0]        # 1/rad
  beta_2: [3.0]        # 1/rad
simulation:
  mode: sampled
  sample_rate: 500     # Hz
  substeps: 3
  quantisation: false
scenarios:
  step:
    type: step
    target: [1.0]      # rad
    duration: 6.0      # s
  push:
    type: force_step
    target: [0.5]      # rad
    coordinate: axis
    force: 0.2         # N m
    time: 3.0          # s
    duration: 6.0      # s
