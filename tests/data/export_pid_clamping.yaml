# Export test design (tests/export_test.cpp): the shipped anti-windup PID's gains
# (configs/gains/tuned_pid_antiwindup.yaml) with clamping (conditional integration) in place of
# back-calculation, so that every anti-windup mode of the PID is exported and compared.
# Units: G_P in N m/rad, G_D in N m s/rad, G_I in N m/(rad s), cut-off in rad/s.
description: PID with clamping anti-windup (export test)
plant: {file: ../../configs/plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # N m
target: [1, -1]      # rad
sample_rate: 1000    # Hz
controller:
  type: pid
  G_P: [4.236980888147547, 3.18947727467286]       # N m/rad
  G_D: [0.49956204543007, 0.07985539496633735]     # N m s/rad
  G_I: [4.539858084880592, 5.090808075253152]      # N m/(rad s)
  derivative_cutoff: [454.9104152402286, 25.284429732292924]  # rad/s
  anti_windup: clamping
