# Quanser 2-DoF serial flexible joint (2DSFJ), the rig of Hamada et al., IEEE L-CSS 2020.
# Units: SI. Angles rad, torques N m, inertias kg m^2, stiffness N m/rad, damping N m s/rad.
# Coordinates: unactuated first (links), then actuated (motors).
#
# parameters and damping: Table I of the paper.
# friction, actuator and encoder: MODELLED ASSUMPTIONS of pbtune (the paper gives none);
#   see README.md, "Model assumptions".
name: Quanser 2-DoF serial flexible joint
family: quanser_2dsfj
coordinates: [link1, link2, motor1, motor2]
parameters:
  a1: 0.068                       # kg m^2
  a2: 0.013                       # kg m^2
  b: 0.018                        # kg m^2
  motor_inertia: [0.042, 0.0070]  # kg m^2, I_1, I_2
  spring_stiffness: [9.4, 4.2]    # N m/rad, K_s1, K_s2
damping: [0.38, 0.30, 0.30, 0.14] # N m s/rad, diag(d_u1, d_u2, d_a1, d_a2)
friction:                         # dry friction of the motors' drive trains (assumed)
  motor1: {coulomb: 0.004, breakaway: 0.005, stribeck_velocity: 0.05}  # N m, N m, rad/s
  motor2: {coulomb: 0.002, breakaway: 0.0025, stribeck_velocity: 0.05}  # N m, N m, rad/s
actuator:
  limit: [1.0, 1.0]               # N m, |u_i| <= limit_i (assumed; Exp. 2 configs override)
encoder:
  counts_per_rev: [4096, 4096, 4096, 4096]  # counts/rev (quadrature), resolution 1.53 mrad
