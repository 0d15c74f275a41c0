# Gain file: Experiment 1 "red" lag compensator of Hamada et al. 2020, as a team would keep it
# next to the robot's code. Units: K in N m/rad, T in s, alpha dimensionless, target in rad.
description: Exp. 1 red, lag compensator (22)
plant: ../plants/quanser_2dsfj.yaml
target: [1.0, -1.0]    # rad, q_a* at which verify evaluates C2, C3 and its runs
sample_rate: 1000      # Hz, the controller rate of the rig-like configs (1 kHz, zero-order hold)
controller:
  type: lag
  K: [0.4, 0.6]        # N m/rad
  T: [0.4, 0.2]        # s
  alpha: [1.7, 1.01]   # 1
