# Experiment 2 (Hamada et al. 2020, Section IV-C, Figs. 5-6): the saturated PID baseline
# On the model the theory covers: Table I only, continuous controller, exact measurements.
# Limits |u_1| <= 0.5 N m, |u_2| <= 0.35 N m. Scenario step = Fig. 5 (no constraint);
# clamp = Fig. 6 (every angle held at 0 for t <= 2 s, then released).
# Units: targets in rad; times in s; rates in Hz; gain units next to each gain.
description: Exp. 2 PID baseline, ideal model
plant: {file: ../plants/quanser_2dsfj.yaml, ideal: true, actuator_limit: [0.5, 0.35]}  # N m
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "the paper's PID commands G_P e = (1.5, 4) N m at the step, 3-11x the limits (0.5, 0.35) N m: it saturates, as in the paper"
controller:
  type: pid
  G_P: [1.5, 4.0]      # N m/rad
  G_D: [1.0, 2.0]      # N m s/rad
  G_I: [0.4, 1.0]      # N m/(rad s)
  derivative_cutoff: [100.0, 100.0]  # rad/s, first-order derivative filter (not in the paper)
  anti_windup: none    # as in the paper
simulation:
  mode: continuous
  step: 0.001          # s, RK4 step
scenarios:
  step:
    type: step
    target: [1.0, -1.0]  # rad, q_a*
    duration: 10.0       # s
  clamp:
    type: clamp
    target: [1.0, -1.0]  # rad, q_a*
    release_time: 2.0    # s, links held until then
    duration: 12.0       # s
