# The Pelican vertical 2-DoF direct-drive arm (CICESE) as URDF + overlay (docs/robots.md): rigid
# joints, gravity, direction-dependent dry friction. Kinematics and inertias: pelican_2dof.urdf
# (Kelly, Santibanez, Loria 2005, Table 5.1; the sources are stated there).
# Units: SI. Angles rad, torques N m, viscous N m s/rad, Stribeck velocity rad/s.
# Coordinates: shoulder, elbow (both actuated; no unactuated coordinate).
#
# Everything below is ASSUMED unless a source is named:
# - rigid: {}: direct drive (gear ratio 1); the rotors are inside the URDF's m_i, I_i.
# - friction: Kelly et al. identify viscous and Coulomb friction of the Pelican (one value per
#   joint, symmetric); the book could not be checked here, so the levels below are ASSUMED, of
#   the order such direct-drive joints show (a few N m and about 2 N m s/rad on the shoulder,
#   about 1.5 N m and 0.2 N m s/rad on the elbow), made direction-dependent by 10-40 % as
#   measured direct-drive joints are: the shoulder's negative Coulomb level is 22 % below its
#   positive one and its viscous 15 % below, with a Stribeck dip (breakaway above Coulomb); the
#   elbow's negative Coulomb level is 35 % above its positive one, and its breakaway lies BELOW
#   the Coulomb level in both directions (the level rises from breakaway at rest to Coulomb,
#   friction.hpp; exponent 1).
# - viscous: the smaller direction's value (1.95, 0.175 N m s/rad) is the joint's symmetric
#   viscous term, in the damping matrix D that Corollary 1 needs (R_c > 1/D_a); the excess of the
#   other direction (0.35 positive on the shoulder, 0.035 negative on the elbow) is friction's
#   direction-dependent viscous part, acting while sliding. Total viscous per direction: shoulder
#   2.3 / 1.95, elbow 0.175 / 0.21 N m s/rad.
# - actuator limits: 150 N m (shoulder) and 15 N m (elbow), the peak torques usually quoted for
#   the Pelican's direct-drive motors (not verified against the book: ASSUMED); also the URDF's
#   effort.
# - encoders: 2048-line optical encoders read in quadrature, 8192 counts per revolution.
name: Pelican vertical 2-DoF direct-drive arm (CICESE)
urdf: pelican_2dof.urdf
gravity: [0.0, 0.0, -9.81]  # m/s^2, URDF base frame (z up; the arm hangs down at q = 0)
joints:
  shoulder:
    rigid: {}
    link:
      friction:
        coulomb: {positive: 7.2, negative: 5.6}            # N m
        breakaway: {positive: 8.3, negative: 6.4}          # N m (above Coulomb: a dip)
        stribeck_velocity: 0.05                            # rad/s
        viscous: {positive: 0.35, negative: 0.0}           # N m s/rad, the excess over D's, while sliding
      viscous: 1.95                                        # N m s/rad, symmetric: in D (Corollary 1)
      counts_per_rev: 8192                                 # counts/rev
    actuator: {limit: 150.0, unit: N m}                    # N m
  elbow:
    rigid: {}
    link:
      friction:
        coulomb: {positive: 1.3, negative: 1.75}           # N m
        breakaway: {positive: 1.0, negative: 1.4}          # N m (below Coulomb: a rise)
        stribeck_velocity: 0.08                            # rad/s
        stribeck_exponent: 1.0                             # -
        viscous: {positive: 0.0, negative: 0.035}          # N m s/rad, the excess over D's, while sliding
      viscous: 0.175                                       # N m s/rad, symmetric: in D (Corollary 1)
      counts_per_rev: 8192                                 # counts/rev
    actuator: {limit: 15.0, unit: N m}                     # N m
