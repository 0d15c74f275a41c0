# Tune spec: the paper's PID baseline (integrator without anti-windup) for the Quanser 2DSFJ, tuned with the saturated lag's scenarios, model,
# limits and cost, for a fair comparison. Rig-like model, |u| <= (0.5, 0.35) N m.
# Units: bounds in the unit beside each variable; targets in rad; times in s; rates in Hz.
description: PID baseline for the 2DSFJ (none anti-windup), Exp. 2 scenarios and limits
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # N m
controller:
  type: pid
  anti_windup: none
design:
  G_P: {min: [0.05, 0.05], max: [20.0, 20.0], initial: [1.5, 4.0]}          # N m/rad (Exp. 2)
  G_D: {min: [0.01, 0.01], max: [10.0, 10.0], initial: [1.0, 2.0]}          # N m s/rad
  G_I: {min: [0.001, 0.001], max: [10.0, 10.0], initial: [0.4, 1.0]}        # N m/(rad s)
  derivative_cutoff: {min: [10.0, 10.0], max: [1000.0, 1000.0], initial: [100.0, 100.0]}  # rad/s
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
search:
  max_evaluations: 2000
  seed: 1
  threads: 2
  global_fraction: 0.5
