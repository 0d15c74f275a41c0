# An excitation run of the Pelican with a 1.5 kg payload (pelican_payload.yaml) for the identify
# example (docs/identify.md): the hand-chosen saturated lag with gravity compensation of
# configs/gains/pelican_satlag.yaml (the same gains) between 12 random set points of both joints
# in +-1.2 rad, 15 s, rig-like (direction-dependent dry friction, 1 kHz sampled controller,
# quantised 8192 counts/rev encoders). pbtune simulate writes out/pelican.csv.
# Units: gains as noted; targets rad; times s; rates Hz.
description: Pelican with payload, excitation under the saturated lag with gravity compensation
plant: pelican_payload.yaml
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_bound: "the payload's u* at the far set points (4.25 N m at the elbow) leaves less room than (32) needs with the hand-chosen gains; the elbow reaches its 15 N m limit in 2.4 % of the run, which the identification does not need to avoid"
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
  excite:
    type: set_points
    duration: 15.0        # s
    set_points:           # s, rad (shoulder, elbow)
      - {time: 0.00, target: [-0.11, 0.14]}
      - {time: 1.25, target: [1.02, -0.08]}
      - {time: 2.50, target: [0.02, 0.21]}
      - {time: 3.75, target: [-0.76, 0.03]}
      - {time: 5.00, target: [0.31, 0.70]}
      - {time: 6.25, target: [-0.97, -0.47]}
      - {time: 7.50, target: [-0.98, 0.74]}
      - {time: 8.75, target: [0.46, -1.10]}
      - {time: 10.00, target: [1.16, 1.12]}
      - {time: 11.25, target: [0.37, 0.28]}
      - {time: 12.50, target: [-0.82, -1.16]}
      - {time: 13.75, target: [0.07, -1.06]}
