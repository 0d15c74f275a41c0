# Identify the PUMA 560's friction from the log of puma560_excitation.yaml (pbtune simulate, see
# docs/identify.md) by inverse dynamics through the whole chain's dynamics (each joint's equation
# holds every joint's acceleration, Coriolis, centrifugal and gravity terms, and a motor's the
# spring torque K (q_l - theta) from the link and motor encoders).
# Fitted: the wrist joints 4-6 (Coulomb level per direction and viscous coefficient, link side)
# and joint 2's motor (Coulomb per direction, and its viscous coefficient, D's diagonal: the
# motor's d_m plus the spring's d_s). Not fitted, and why: the motors of joints 1 and 3 do not
# slide in both directions in this log (held by the controller, they move only as the wrist's
# reactions push them); freed, identify refuses them naming joint1_motor.coulomb.positive (and
# joint3_motor.coulomb.positive). The breakaway levels (= Coulomb in the plant) keep their ratio.
# The initial values are deliberately off; the bounds are physical.
# Units: bounds in the parameter's unit (N m, N m s/rad); columns mapped to SI.
description: PUMA 560, wrist and joint 2 motor friction per direction, inverse dynamic model
plant: ../robots/puma560.yaml
method: inverse_dynamics
free:
  joint2_motor:
    coulomb: {positive: {initial: 5.0, bounds: [0.0, 100.0]}, negative: {initial: 5.0, bounds: [0.0, 100.0]}}  # N m
    viscous: {initial: 15.0, bounds: [0.0, 100.0]}  # N m s/rad (D's diagonal: d_m + d_s)
  joint4:
    coulomb: {positive: {initial: 0.5, bounds: [0.0, 10.0]}, negative: {initial: 0.5, bounds: [0.0, 10.0]}}  # N m
    viscous: {initial: 0.2, bounds: [0.0, 5.0]}   # N m s/rad (D's diagonal)
  joint5:
    coulomb: {positive: {initial: 0.5, bounds: [0.0, 10.0]}, negative: {initial: 0.5, bounds: [0.0, 10.0]}}  # N m
    viscous: {initial: 0.2, bounds: [0.0, 5.0]}   # N m s/rad (D's diagonal)
  joint6:
    coulomb: {positive: {initial: 0.5, bounds: [0.0, 10.0]}, negative: {initial: 0.5, bounds: [0.0, 10.0]}}  # N m
    viscous: {initial: 0.2, bounds: [0.0, 5.0]}   # N m s/rad (D's diagonal)
estimation:
  - file: ../../out/puma560.csv            # relative to this file
    time: t[s]
    positions: {joint1: "y_joint1[rad]", joint2: "y_joint2[rad]", joint3: "y_joint3[rad]", joint1_motor: "y_joint1_motor[rad]", joint2_motor: "y_joint2_motor[rad]", joint3_motor: "y_joint3_motor[rad]", joint4: "y_joint4[rad]", joint5: "y_joint5[rad]", joint6: "y_joint6[rad]"}
    inputs: {joint1_motor: "u_joint1_motor[N m]", joint2_motor: "u_joint2_motor[N m]", joint3_motor: "u_joint3_motor[N m]", joint4: "u_joint4[N m]", joint5: "u_joint5[N m]", joint6: "u_joint6[N m]"}
inverse_dynamics:
  cutoff: 10          # Hz, zero-phase Butterworth (forward and backward)
  order: 4
