# Fit the example rotary axis' friction law to its friction map (rotary_axis_friction_map.csv:
# steady speed and torque of constant-velocity runs in both directions; synthetic, see the
# CSV's header) with pbtune identify; see docs/identify.md, "Friction maps".
# The nominal values below are deliberately off; the bounds are physical.
# Units: bounds in the parameter's unit (N m, rad/s, N m s/rad); columns mapped to SI.
description: rotary axis, friction map
plant: ../plants/rotary_axis.yaml
method: friction_map
free:
  axis:
    coulomb: {initial: 0.02, bounds: [0.0, 1.0]}            # N m
    breakaway: {initial: 0.03, bounds: [0.0, 1.0]}          # N m
    stribeck_velocity: {initial: 0.2, bounds: [0.001, 2.0]} # rad/s
    offset: {initial: 0.0, bounds: [-0.5, 0.5]}             # N m
    viscous: {initial: 0.1, bounds: [0.0, 2.0]}             # N m s/rad (the damping D)
friction_map:
  per_direction: false          # true: coulomb, breakaway, stribeck_velocity per direction
  tables:                       # CSV tables of steady points (relative to this file)
    - file: rotary_axis_friction_map.csv
      coordinate: axis
      velocity: "speed[rad/s]"  # a column name, or {column: name, scale: factor to rad/s}
      friction: "torque[N m]"   # to N m
  # runs: constant-velocity logs, a point per steady part (the position's slope, the mean input):
  #   - {file: log.csv, time: t[s], positions: {axis: ...}, inputs: {axis: ...}, coordinate: axis,
  #      steady: [[4.0, 6.0], [10.0, 12.0]]}   # s
max_iterations: 100
