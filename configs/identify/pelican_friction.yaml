# Identify the Pelican's friction per direction on both joints and its payload's mass from the
# log of pelican_excitation.yaml (pbtune simulate, see docs/identify.md), by inverse dynamics
# through the chain's dynamics (gravity, Coriolis and centrifugal terms of the URDF).
# Per joint and direction: the Coulomb level (the breakaway keeps its ratio to it, the Stribeck
# velocity and exponent stay the plant's) and the total viscous coefficient (D's diagonal plus
# friction's sliding term of that direction; the written overlay keeps the smaller direction's in
# D and the excess in friction, as configs/robots/pelican_2dof.yaml does). The payload: its mass
# at the plant's point (the tip); its centre of mass is not free (see docs/identify.md: the part
# along the joints' axes acts on no equation).
# The initial values are deliberately off; the bounds are physical.
# Units: bounds in the parameter's unit (N m, N m s/rad, kg); columns mapped to SI.
description: Pelican with payload, friction per direction and payload mass, inverse dynamic model
plant: pelican_payload.yaml
method: inverse_dynamics
free:
  shoulder:
    coulomb: {positive: {initial: 4.0, bounds: [0.0, 50.0]}, negative: {initial: 4.0, bounds: [0.0, 50.0]}}  # N m
    viscous: {positive: {initial: 1.0, bounds: [0.0, 20.0]}, negative: {initial: 1.0, bounds: [0.0, 20.0]}}  # N m s/rad
  elbow:
    coulomb: {positive: {initial: 1.0, bounds: [0.0, 10.0]}, negative: {initial: 1.0, bounds: [0.0, 10.0]}}  # N m
    viscous: {positive: {initial: 0.5, bounds: [0.0, 5.0]}, negative: {initial: 0.5, bounds: [0.0, 5.0]}}    # N m s/rad
    payload_mass: {initial: 0.5, bounds: [0.01, 10.0]}  # kg, at the tip
estimation:
  - file: ../../out/pelican.csv             # relative to this file
    time: t[s]
    positions: {shoulder: "y_shoulder[rad]", elbow: "y_elbow[rad]"}  # the encoder readings
    inputs: {shoulder: "u_shoulder[N m]", elbow: "u_elbow[N m]"}
inverse_dynamics:
  cutoff: 20          # Hz, zero-phase Butterworth (forward and backward); at 10 Hz the payload
                      # came out 1.8 % (4 standard deviations) low: docs/identify.md
  order: 4
