# Identify the Quanser 2DSFJ's motor friction (Coulomb level, viscous damping, bias per motor)
# from the logs of quanser_2dsfj_excitation.yaml (pbtune simulate, see docs/identify.md):
# scenario excite for the estimate, scenario check to validate it.
# The nominal plant is the shipped one; its friction is what the log was made with, so the
# estimates can be checked against it.
# Units: bounds in N m and N m s/rad; columns mapped to SI (rad, N m, s).
description: 2DSFJ motor friction, output error with multiple shooting
plant: ../plants/quanser_2dsfj.yaml
method: output_error
free:
  motor1: {coulomb: [0.0, 0.1], viscous: [0.0, 2.0], offset: [-0.05, 0.05]}
  motor2: {coulomb: [0.0, 0.1], viscous: [0.0, 2.0], offset: [-0.05, 0.05]}
estimation:
  - file: ../../out/quanser_2dsfj_excite.csv
    time: t[s]
    positions: {link1: "y_link1[rad]", link2: "y_link2[rad]", motor1: "y_motor1[rad]", motor2: "y_motor2[rad]"}
    inputs: {motor1: "u_motor1[N m]", motor2: "u_motor2[N m]"}
validation:
  - file: ../../out/quanser_2dsfj_check.csv
    time: t[s]
    positions: {link1: "y_link1[rad]", link2: "y_link2[rad]", motor1: "y_motor1[rad]", motor2: "y_motor2[rad]"}
    inputs: {motor1: "u_motor1[N m]", motor2: "u_motor2[N m]"}
output_error:
  segment_duration: 1.0      # s
  smoothing_velocity: 0.001  # rad/s, tanh(qdot / eps) for sign(qdot)
