# Gain file: Experiment 2 PID baseline of Hamada et al. 2020 (no passivity certificate exists).
# Units: G_P in N m/rad, G_D in N m s/rad, G_I in N m/(rad s), cut-off in rad/s.
description: Exp. 2 PID baseline
plant: ../plants/quanser_2dsfj.yaml
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "the paper's PID commands G_P e = (1.5, 4) N m at the step, 3-11x the limits (0.5, 0.35) N m: it saturates, as in the paper"
sample_rate: 1000      # Hz, the controller rate of the rig-like configs (1 kHz, zero-order hold)
controller:
  type: pid
  G_P: [1.5, 4.0]      # N m/rad
  G_D: [1.0, 2.0]      # N m s/rad
  G_I: [0.4, 1.0]      # N m/(rad s)
  derivative_cutoff: [100.0, 100.0]  # rad/s
