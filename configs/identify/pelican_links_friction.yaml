# Identify the Pelican's links beside its payload: the log of pelican_excitation.yaml (the
# Pelican with a 1.5 kg point mass at its tip, pelican_payload.yaml, the plant here too) with the
# elbow link's mass, centre of mass along the link (z, the link's frame) and rotational inertia
# about the joint axis (iyy, about the centre of mass) free, the shoulder link's iyy free, and
# both joints' Coulomb levels and total viscous coefficients per direction (the breakaway keeps
# its ratio to Coulomb, the Stribeck velocity and exponent stay the plant's), by inverse dynamics.
# A link parameter is the link's own (the URDF's link2 for the elbow), not the payload's: the tip
# body holds both (docs/identify.md).
# Not free, and why (docs/identify.md): the links' x and y centres, ixx, izz and products of
# inertia act on no equation of this arm (both axes along y, the motion in the x-z plane);
# the shoulder link's mass and centre act only through m1 lc1 and I1 + m1 lc1^2 (with its iyy,
# three parameters of two combinations). identify refuses each, naming them.
# The initial values are deliberately off; the bounds are physical: each link's iyy at most
# ixx + izz of the URDF's tensor (the triangle inequality; ixx and izz are not free).
# Units: bounds in the parameter's unit (N m, N m s/rad, kg, m, kg m^2); columns mapped to SI.
description: Pelican links beside the payload (elbow mass, centre, inertia; shoulder inertia) and friction, inverse dynamic model
plant: pelican_payload.yaml
method: inverse_dynamics
free:
  shoulder:
    coulomb: {positive: {initial: 4.0, bounds: [0.0, 50.0]}, negative: {initial: 4.0, bounds: [0.0, 50.0]}}  # N m
    viscous: {positive: {initial: 1.0, bounds: [0.0, 20.0]}, negative: {initial: 1.0, bounds: [0.0, 20.0]}}  # N m s/rad
    link_iyy: {initial: 0.09, bounds: [0.01, 0.1313]}      # kg m^2, about the centre of mass (<= ixx + izz)
  elbow:
    coulomb: {positive: {initial: 1.0, bounds: [0.0, 10.0]}, negative: {initial: 1.0, bounds: [0.0, 10.0]}}  # N m
    viscous: {positive: {initial: 0.5, bounds: [0.0, 5.0]}, negative: {initial: 0.5, bounds: [0.0, 5.0]}}    # N m s/rad
    link_mass: {initial: 3.0, bounds: [0.5, 10.0]}         # kg, the link without the payload
    link_com_z: {initial: -0.05, bounds: [-0.26, 0.0]}     # m, along the link (the link's frame)
    link_iyy: {initial: 0.008, bounds: [0.0005, 0.0126]}   # kg m^2, about the centre of mass (<= ixx + izz)
estimation:
  - file: ../../out/pelican.csv             # relative to this file
    time: t[s]
    positions: {shoulder: "y_shoulder[rad]", elbow: "y_elbow[rad]"}  # the encoder readings
    inputs: {shoulder: "u_shoulder[N m]", elbow: "u_elbow[N m]"}
inverse_dynamics:
  cutoff: 20          # Hz, as pelican_friction.yaml (the arm moves fast)
  order: 4
