# The Pelican (configs/robots/pelican_2dof.yaml: the same URDF, gravity and joints, copied below)
# carrying a payload at the tip, the plant of the identify example (docs/identify.md): its
# excitation logs are made with this file (pelican_excitation.yaml), and pelican_friction.yaml
# identifies the friction of both joints per direction and the payload's mass from them.
# ASSUMED: a 1.5 kg point mass at the tip (the tool frame of the URDF, 0.26 m along the elbow
# link's -z); everything else as in configs/robots/pelican_2dof.yaml (sources and assumptions
# stated there).
# Units: SI. Angles rad, torques N m, viscous N m s/rad, Stribeck velocity rad/s, mass kg,
# lengths m.
name: Pelican vertical 2-DoF direct-drive arm (CICESE) with a 1.5 kg payload
urdf: ../robots/pelican_2dof.urdf
gravity: [0.0, 0.0, -9.81]  # m/s^2, URDF base frame (z up; the arm hangs down at q = 0)
payload: {mass: 1.5, com: [0.0, 0.0, -0.26]}  # kg, m in the elbow link's frame (the tip)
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
