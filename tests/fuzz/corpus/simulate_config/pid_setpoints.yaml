plant: {file: plant.yaml, ideal: true, actuator_limit: [0.4]}
controller: {type: pid, units: A, G_P: [2.0], G_D: [0.1], G_I: [0.5], anti_windup: clamping}
simulation: {mode: continuous, step: 0.001}
expected_failures: {corollary1: "a PID has no R_c"}
scenarios:
  walk:
    type: set_points
    set_points:
      - {time: 0.0, target: [0.1]}
      - {time: 1.0, target: [-0.2]}
    duration: 2.0
  push: {type: force_step, target: [0.0], coordinate: axis, force: 0.1, time: 0.5, duration: 1.0}
