# Identify the example rotary axis' inertia, viscous damping, Coulomb level and bias from the
# logs of rotary_axis_excitation.yaml (pbtune simulate, see docs/identify.md): scenario
# excite for the estimate, scenario check to validate it.
# The nominal values below are deliberately off; the bounds are physical.
# Units: bounds in the parameter's unit (kg m^2, N m s/rad, N m); columns mapped to SI.
description: rotary axis, inverse dynamic model
plant: ../plants/rotary_axis.yaml
method: inverse_dynamics
free:
  axis:
    inertia: {initial: 0.03, bounds: [0.001, 1.0]}    # kg m^2
    viscous: {initial: 0.1, bounds: [0.0, 2.0]}       # N m s/rad
    coulomb: {initial: 0.01, bounds: [0.0, 1.0]}      # N m (breakaway keeps its ratio 4/3)
    offset: {initial: 0.0, bounds: [-0.5, 0.5]}       # N m
estimation:
  - file: ../../out/rotary_axis_excite.csv           # relative to this file
    time: t[s]
    positions: {axis: "y_axis[rad]"}                 # the encoder reading, not the true angle
    inputs: {axis: "u_axis[N m]"}
validation:
  - file: ../../out/rotary_axis_check.csv
    time: t[s]
    positions: {axis: "y_axis[rad]"}                 # the encoder reading, not the true angle
    inputs: {axis: "u_axis[N m]"}
inverse_dynamics:
  cutoff: 10          # Hz, zero-phase Butterworth (forward and backward)
  order: 4
