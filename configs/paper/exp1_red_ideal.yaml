# Experiment 1, "red" gains (Hamada et al. 2020, Section IV-B, Figs. 3-4): lag compensator (22)
# on the model the theory covers: Table I only, continuous controller, exact measurements.
# Units: K in N m/rad, T in s, alpha dimensionless; targets in rad; times in s; rates in Hz.
description: Exp. 1 red, lag compensator, ideal model
plant: {file: ../plants/quanser_2dsfj.yaml, ideal: true}
controller:
  type: lag
  K: [0.4, 0.6]        # N m/rad
  T: [0.4, 0.2]        # s
  alpha: [1.7, 1.01]   # 1
simulation:
  mode: continuous
  step: 0.001          # s, RK4 step
scenarios:
  step:
    type: step
    target: [1.0, -1.0]  # rad, q_a* (links and motors)
    duration: 10.0       # s
