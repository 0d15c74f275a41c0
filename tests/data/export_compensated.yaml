# Export test config (tests/export_test.cpp): a saturated lag with gravity compensation on a
# vertical axis (load -0.3 N m, so u* = 0.3 N m), with a set-point change: the exported law
# carries u* and is, sample for sample, the simulator's.
# Units: K in N m/rad, T in s, alpha and alpha_l dimensionless, beta_l in 1/rad; targets rad;
# times s; rates Hz; forces N m.
description: compensated saturated lag on a vertical axis, 1 kHz
plant: vertical_axis.yaml
controller:
  type: saturated_lag
  K: [0.5]             # N m/rad
  T: [1.0]             # s
  alpha: [1.5]         # 1
  alpha_1: [1.2]       # 1
  alpha_2: [0.8]       # 1
  beta_1: [2.0]        # 1/rad
  beta_2: [3.0]        # 1/rad
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) = 0.3 N m
simulation:
  mode: sampled
  sample_rate: 1000    # Hz
scenarios:
  moves:
    type: set_points
    set_points:
      - {time: 0.0, target: [1.0]}    # s, rad
      - {time: 4.0, target: [-0.5]}   # s, rad
    duration: 8.0      # s
