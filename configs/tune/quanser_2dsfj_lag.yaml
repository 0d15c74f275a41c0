# Tune spec: lag compensator (22) for the Quanser 2DSFJ on the rig-like model (dry friction,
# 1 kHz sampled controller, quantised encoders), limits |u| <= (0.5, 0.35) N m, the scenarios of
# the saturated spec: a step to (1, -1) rad and the same step clamped for 2 s.
# Units: bounds in the unit beside each variable; targets in rad; times in s; rates in Hz.
description: lag compensator for the 2DSFJ, Exp. 2 scenarios and limits
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # N m
controller:
  type: lag
design:
  K:     {min: [0.05, 0.05], max: [3.0, 3.0], initial: [0.4, 0.6]}      # N m/rad (Exp. 1 red)
  T:     {min: [0.05, 0.05], max: [5.0, 5.0], initial: [0.4, 0.2]}      # s
  alpha: {min: [1.001, 1.001], max: [5.0, 5.0], initial: [1.7, 1.01]}   # 1
simulation:
  mode: sampled
  sample_rate: 1000      # Hz
metrics:
  final_window: 1.0      # s
scenarios:
  step:  {type: step, target: [1.0, -1.0], duration: 10.0, weight: 1.0}                     # rad, s
  clamp: {type: clamp, target: [1.0, -1.0], release_time: 2.0, duration: 12.0, weight: 1.0} # rad, s
cost:
  coordinates: [link1, link2]                      # the links' angles are what the task needs
  steady_state_error: {weight: 1.0, scale: 0.01}   # rad
  overshoot:          {weight: 1.0, scale: 5.0}    # %
  settling_time:      {weight: 0.1, scale: 5.0}    # s
  iae:                {weight: 1.0, scale: 1.0}    # rad s
  input_variation:    {weight: 0.1, scale: 1.0}    # N m/s, penalises chatter at rest
constraints:
  corollary1_margin: 0.1   # R_c >= 1.1 / D_a
search:
  max_evaluations: 2000
  seed: 1
  threads: 2
  global_fraction: 0.5
