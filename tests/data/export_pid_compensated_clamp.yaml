# Export test config (tests/export_test.cpp): a PID with gravity compensation and clamping
# anti-windup on a vertical axis (load -0.3 N m, so u* = 0.3 N m), its limit lowered to 0.6 N m so
# that the steps saturate u* + v: the exported law's anti-windup tests u* + v, sample for sample
# as the simulator's.
# Units: G_P in N m/rad, G_D in N m s/rad, G_I in N m/(rad s), cut-off in rad/s; targets rad;
# times s; rates Hz; forces N m.
description: compensated PID with clamping anti-windup on a vertical axis, 1 kHz
plant: {file: vertical_axis.yaml, actuator_limit: [0.6]}  # N m
controller:
  type: pid
  G_P: [2.0]                 # N m/rad
  G_D: [0.1]                 # N m s/rad
  G_I: [2.0]                 # N m/(rad s)
  derivative_cutoff: [200.0] # rad/s
  anti_windup: clamping
  gravity_compensation: true  # u = sat(u* + v), u* = grad_{q_a} V(q*) = 0.3 N m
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
