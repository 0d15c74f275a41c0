plant: {file: plant.yaml}
method: output_error
free:
  axis: {coulomb: [0.0, 1.0]}
estimation:
  - {file: log.csv, time: "t[s]", positions: {axis: "q[rad]"}, inputs: {axis: "u[N m]"}}
output_error: {segment_duration: 0.5, smoothing_velocity: 0.01, substeps: 4, start_from_inverse_dynamics: false}
