# An excitation run of the example rotary axis for identification: a PD loop (the PID
# baseline without integral action) between 20 random set points in +-1.5 rad, 25 s at 1 kHz:
# 25 001 samples, the size of the identify benchmark's log; a second run validates.
# Units: gains N m/rad, N m s/rad, N m/(rad s); cut-off rad/s; targets rad; times s; rates Hz.
description: rotary axis excitation under PD
plant: ../plants/rotary_axis.yaml
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "the PD's derivative kicks at set-point changes exceed the 2 N m limit: the clamp acts, on purpose"
  equilibrium: "a PD (G_I = 0) holds the axis' friction bias 0.005 N m as an offset 0.005/G_P = 2.5 mrad"
controller:
  type: pid
  G_P: [2.0]              # N m/rad
  G_D: [0.08]             # N m s/rad
  G_I: [0.0]              # N m/(rad s): PD
  derivative_cutoff: [300.0]  # rad/s
simulation:
  mode: sampled
  sample_rate: 1000       # Hz
scenarios:
  excite:
    type: set_points
    duration: 25.0        # s
    set_points:           # s, rad
      - {time: 0.00, target: [-0.79]}
      - {time: 1.25, target: [0.13]}
      - {time: 2.50, target: [-0.39]}
      - {time: 3.75, target: [0.31]}
      - {time: 5.00, target: [0.38]}
      - {time: 6.25, target: [-1.30]}
      - {time: 7.50, target: [-1.46]}
      - {time: 8.75, target: [1.01]}
      - {time: 10.00, target: [-0.72]}
      - {time: 11.25, target: [-0.80]}
      - {time: 12.50, target: [1.49]}
      - {time: 13.75, target: [-0.09]}
      - {time: 15.00, target: [1.01]}
      - {time: 16.25, target: [-0.07]}
      - {time: 17.50, target: [0.42]}
      - {time: 18.75, target: [-1.05]}
      - {time: 20.00, target: [0.40]}
      - {time: 21.25, target: [1.10]}
      - {time: 22.50, target: [0.07]}
      - {time: 23.75, target: [0.72]}
  check:                  # another run, for validation: other set points, 10 s
    type: set_points
    duration: 10.0        # s
    set_points:           # s, rad
      - {time: 0.0, target: [0.7]}
      - {time: 2.0, target: [-1.2]}
      - {time: 4.0, target: [0.2]}
      - {time: 6.0, target: [1.3]}
      - {time: 8.0, target: [-0.4]}
