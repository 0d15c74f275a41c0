# A rotary single axis with dry friction (an example plant of pbtune; the values are assumed,
# not measured): a geared drive with a noticeable Coulomb level, a Stribeck dip and a small
# constant bias (for example a cable's pull).
# Units: SI. Angle rad, torque N m, inertia kg m^2, damping N m s/rad, velocity rad/s.
name: rotary axis (example)
family: single_axis
joint: revolute
coordinates: [axis]
parameters:
  inertia: 0.02                   # kg m^2
  load_force: 0.0                 # N m
damping: [0.05]                   # N m s/rad
friction:
  axis: {coulomb: 0.03, breakaway: 0.04, stribeck_velocity: 0.1, offset: 0.005}  # N m, N m, rad/s, N m
actuator:
  limit: [2.0]                    # N m
encoder:
  counts_per_rev: [4096]          # counts/rev, resolution 1.53 mrad
