# Unimation PUMA 560 as URDF + overlay (docs/robots.md): a 6-DoF industrial arm, joints 1-3
# flexible (Spong's model), the wrist joints 4-6 rigid and geared. Kinematics and link inertias:
# puma560.urdf (its sources are stated there).
# Units: SI. Angles rad, torques N m, inertias kg m^2 (motor_inertia at the motor shaft),
# stiffness N m/rad, damping and viscous N m s/rad, all on the link side but motor_inertia.
# Coordinates: joint1, joint2, joint3 (links, unactuated), then joint1_motor, joint2_motor,
# joint3_motor, joint4, joint5, joint6 (actuated).
#
# Published (the same toolbox model as the URDF, mdl_puma560.m, from Corke and
# Armstrong-Helouvry, ICRA 1994): per joint the motor inertia Jm (200e-6 kg m^2 on joints 1-3,
# 33e-6 on 4-6), the gear ratio |G| (62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686; the
# toolbox's signs of G only say which way the motor turns), and the friction referred to the
# motor: viscous B (1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6 N m s/rad) and Coulomb
# Tc per direction (positive / negative motion: 0.395 / 0.435, 0.126 / 0.071, 0.132 / 0.105,
# 11.2e-3 / 16.9e-3, 9.26e-3 / 14.5e-3, 3.96e-3 / 10.5e-3 N m). On the link side (the overlay's
# units): viscous B G^2, Coulomb |G| Tc (the toolbox's own conversion), rounded to 4 digits.
# They act on the motor coordinate (the motor side of the spring) of a flexible joint.
#
# ASSUMED (stated as assumptions; the PUMA's drives are gear trains, modelled here as harmonic
# drives with a torsional spring):
# - stiffness 2.0e4, 2.0e4, 1.0e4 N m/rad on joints 1-3: the order of harmonic drives of these
#   joints' sizes, scaled by size. With the link inertias at the toolbox's nominal pose qn =
#   (0, pi/4, pi, 0, pi/4, 0) (M_ii = 2.88, 2.09, 0.361 kg m^2) and the rotors' N^2 Jm = 0.784,
#   2.325, 0.577 kg m^2, the two-mass modes sqrt(K (1/M_ii + 1/(N^2 Jm))) / (2 pi) are 29, 21
#   and 34 Hz, the range of industrial arms' first joint modes.
# - damping of the springs 11, 15, 4.7 N m s/rad: 5 % of critical for those modes at qn.
# - joints 4-6 rigid: with harmonic-drive stiffness (~1e3 N m/rad) and the wrist's link
#   inertias (1.7e-3, 6.4e-4, 4e-5 kg m^2) their modes would lie at 0.2-0.8 kHz, above what the
#   1 kHz loop and the simulator's 0.5 ms step resolve; they carry their rotors' N^2 Jm.
# - breakaway = Coulomb (no Stribeck term): the source gives Coulomb levels only.
# - no link-side friction (the published friction is the motor's and the gear train's).
# - encoders: 1000 counts per motor revolution on every motor (the order of the PUMA's
#   incremental motor encoders; on the link side 2 pi / (1000 |G|) rad), and a 2^17 counts per
#   revolution absolute encoder on each flexible joint's link (the sensing a flexible-joint law
#   needs; the PUMA has none).
# - actuator limits: the URDF's effort (the maximum joint torques quoted for the PUMA 560).
name: PUMA 560 with flexible joints 1-3 (harmonic drives assumed)
urdf: puma560.urdf
gravity: [0.0, 0.0, -9.81]  # m/s^2, URDF base frame (z up, along joint 1's axis)
joints:
  joint1:
    flexible: {motor_inertia: 200.0e-6, gear_ratio: 62.6111, stiffness: 2.0e4, damping: 11.0}
    link: {counts_per_rev: 131072}                                      # counts/rev
    motor:
      viscous: 5.802                                                    # N m s/rad
      friction: {coulomb: {positive: 24.73, negative: 27.24}}           # N m
      counts_per_rev: 1000                                              # motor counts/rev
  joint2:
    flexible: {motor_inertia: 200.0e-6, gear_ratio: 107.815, stiffness: 2.0e4, damping: 15.0}
    link: {counts_per_rev: 131072}
    motor:
      viscous: 9.497
      friction: {coulomb: {positive: 13.58, negative: 7.655}}
      counts_per_rev: 1000
  joint3:
    flexible: {motor_inertia: 200.0e-6, gear_ratio: 53.7063, stiffness: 1.0e4, damping: 4.7}
    link: {counts_per_rev: 131072}
    motor:
      viscous: 3.980
      friction: {coulomb: {positive: 7.089, negative: 5.639}}
      counts_per_rev: 1000
  joint4:
    rigid: {motor_inertia: 33.0e-6, gear_ratio: 76.0364}                # kg m^2, -
    link:
      viscous: 0.4116                                                   # N m s/rad
      friction: {coulomb: {positive: 0.8516, negative: 1.285}}          # N m
      resolution: 8.263391e-05                                          # rad/count, 2 pi / (1000 |G|)
  joint5:
    rigid: {motor_inertia: 33.0e-6, gear_ratio: 71.923}
    link:
      viscous: 0.4273
      friction: {coulomb: {positive: 0.6660, negative: 1.043}}
      resolution: 8.735989e-05
  joint6:
    rigid: {motor_inertia: 33.0e-6, gear_ratio: 76.686}
    link:
      viscous: 0.2158
      friction: {coulomb: {positive: 0.3037, negative: 0.8052}}
      resolution: 8.193393e-05
