# Experiment 1, "red" gains (Hamada et al. 2020, Section IV-B, Figs. 3-4): lag compensator (22)
# on the rig-like model: dry friction, 1 kHz sampled controller, quantised encoders.
# Units: K in N m/rad, T in s, alpha dimensionless; targets in rad; times in s; rates in Hz.
description: Exp. 1 red, lag compensator, rig-like model
plant: ../plants/quanser_2dsfj.yaml
controller:
  type: lag
  K: [0.4, 0.6]        # N m/rad
  T: [0.4, 0.2]        # s
  alpha: [1.7, 1.01]   # 1
simulation:
  mode: sampled
  sample_rate: 1000    # Hz, controller rate with zero-order hold
scenarios:
  step:
    type: step
    target: [1.0, -1.0]  # rad, q_a* (links and motors)
    duration: 10.0       # s
