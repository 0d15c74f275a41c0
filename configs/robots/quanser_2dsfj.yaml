# Quanser 2DSFJ as URDF + overlay (docs/robots.md): the same plant as configs/plants/quanser_2dsfj.yaml
# (tests/urdf_plant_test.cpp checks that M and every force agree to 1e-12).
# Units: SI. Angles rad, torques N m, inertias kg m^2, stiffness N m/rad, damping N m s/rad.
# Coordinates: joint1, joint2 (links, unactuated), joint1_motor, joint2_motor (actuated).
#
# motor_inertia (I_1, I_2), stiffness (K_s1, K_s2), viscous (d_u1, d_u2, d_a1, d_a2): Table I of the paper.
# gear_ratio 1: Table I's motor inertias and springs are already on the link side.
# friction, actuator and encoder: MODELLED ASSUMPTIONS of pbtune, the values of
#   configs/plants/quanser_2dsfj.yaml (see docs/simulate.md, "Model assumptions").
name: Quanser 2-DoF serial flexible joint (URDF)
urdf: quanser_2dsfj.urdf
gravity: [0.0, 0.0, -9.81]  # m/s^2, URDF base frame (z up; the arm moves in the horizontal plane)
joints:
  joint1:
    flexible: {motor_inertia: 0.042, gear_ratio: 1.0, stiffness: 9.4}  # kg m^2, -, N m/rad
    link: {viscous: 0.38, counts_per_rev: 4096}                         # N m s/rad, counts/rev
    motor:
      viscous: 0.30                                                     # N m s/rad
      friction: {coulomb: 0.004, breakaway: 0.005, stribeck_velocity: 0.05}  # N m, N m, rad/s
      counts_per_rev: 4096                                              # counts/rev
    actuator: {limit: 1.0}                                              # N m
  joint2:
    flexible: {motor_inertia: 0.0070, gear_ratio: 1.0, stiffness: 4.2}  # kg m^2, -, N m/rad
    link: {viscous: 0.30, counts_per_rev: 4096}                         # N m s/rad, counts/rev
    motor:
      viscous: 0.14                                                     # N m s/rad
      friction: {coulomb: 0.002, breakaway: 0.0025, stribeck_velocity: 0.05}  # N m, N m, rad/s
      counts_per_rev: 4096                                              # counts/rev
    actuator: {limit: 1.0}                                              # N m
