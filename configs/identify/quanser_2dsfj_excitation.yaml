# An excitation run for identification: the Quanser 2DSFJ under the tuned lag compensator,
# driven back and forth between set points of several sizes (both directions, several speeds),
# on the rig-like model (dry friction, 1 kHz sampled controller, quantised encoders).
# `pbtune simulate` writes its log; `pbtune identify quanser_2dsfj_motor_friction.yaml` fits it.
# Units: targets rad, times s, rates Hz.
description: 2DSFJ excitation for motor friction identification
plant: ../plants/quanser_2dsfj.yaml
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "the excitation drives the tuned lag into its limits on purpose (steps up to 1.9 rad)"
controller: ../gains/tuned_lag.yaml
simulation:
  mode: sampled
  sample_rate: 1000     # Hz
metrics:
  final_window: 1.0     # s
scenarios:
  excite:
    type: set_points
    duration: 24.0      # s
    set_points:         # s, rad (motor1, motor2)
      - {time: 0.0, target: [0.8, -0.6]}
      - {time: 3.0, target: [-0.4, 0.5]}
      - {time: 6.0, target: [0.3, -0.2]}
      - {time: 9.0, target: [-1.0, 0.9]}
      - {time: 12.0, target: [0.1, -0.8]}
      - {time: 15.0, target: [0.6, 0.3]}
      - {time: 18.0, target: [-0.6, -0.4]}
      - {time: 21.0, target: [0.0, 0.0]}
  check:                # another run, for validation: other set points, 10 s
    type: set_points
    duration: 10.0      # s
    set_points:         # s, rad (motor1, motor2)
      - {time: 0.0, target: [-0.5, 0.7]}
      - {time: 3.0, target: [0.9, -0.3]}
      - {time: 6.0, target: [-0.2, -0.9]}
