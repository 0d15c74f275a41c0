# The rotary axis identified from logs recorded the way a lab records them (docs/identify.md,
# "Worked example: a lab's log"): closed loop under PD (rotary_axis_excitation.yaml), the
# 4096-count encoder's reading, the logged input with measurement noise (sd 5 mN m) and one
# sample (1 ms) between the logged input and the force that acts. scripts/lab_log.py makes the
# two logs from pbtune simulate's (seeds 1 and 2); the check run is held out for validation.
# Units: bounds in the parameter's unit (kg m^2, N m s/rad, N m); delay s; columns mapped to SI.
description: rotary axis from lab-like logs, output error
plant: ../plants/rotary_axis.yaml
method: output_error
free:
  axis:
    inertia: {initial: 0.03, bounds: [0.001, 1.0]}    # kg m^2
    viscous: {initial: 0.1, bounds: [0.0, 2.0]}       # N m s/rad
    coulomb: {initial: 0.01, bounds: [0.0, 1.0]}      # N m (breakaway keeps its ratio 4/3)
    offset: {initial: 0.0, bounds: [-0.5, 0.5]}       # N m
estimation:
  - file: ../../out/rotary_axis_lab_excite.csv       # relative to this file
    time: t[s]
    positions: {axis: "y_axis[rad]"}                 # the encoder reading
    inputs: {axis: "u_axis[N m]"}                    # the logged (noisy, early) input
validation:
  - file: ../../out/rotary_axis_lab_check.csv
    time: t[s]
    positions: {axis: "y_axis[rad]"}
    inputs: {axis: "u_axis[N m]"}
input_delay: 0.001    # s: the controller's one-sample computation and transport delay
inverse_dynamics:
  cutoff: 10          # Hz, zero-phase Butterworth (forward and backward)
  order: 4
