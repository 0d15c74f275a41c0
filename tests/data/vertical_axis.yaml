# Test plant (tests/export_test.cpp): a vertical rotary axis, its load a constant gravity torque
# (values assumed, not measured). Units: SI. Angle rad, torque N m, inertia kg m^2, damping
# N m s/rad.
name: vertical axis (test)
family: single_axis
joint: revolute
coordinates: [axis]
parameters:
  inertia: 0.02                   # kg m^2
  load_force: -0.3                # N m, gravity pulling toward -q
damping: [0.05]                   # N m s/rad
actuator:
  limit: [2.0]                    # N m
encoder:
  counts_per_rev: [4096]          # counts/rev, resolution 1.53 mrad
