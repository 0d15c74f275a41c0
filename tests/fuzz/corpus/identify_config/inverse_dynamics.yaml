plant: plant.yaml
method: inverse_dynamics
free:
  axis:
    inertia: {initial: 0.01, bounds: [0.001, 1.0]}
    viscous: [0.0, 2.0]
    offset: {initial: 0.0, bounds: [-0.5, 0.5]}
estimation:
  - {file: log.csv, time: "t[s]", positions: {axis: "q[rad]"}, inputs: {axis: {column: "u[A]", scale: 0.1}}}
validation:
  - {file: log2.csv, time: "t[s]", positions: {axis: "q[rad]"}, inputs: {axis: "u[N m]"}}
inverse_dynamics: {cutoff: 10, order: 4, decimation: 2, loss: huber, loss_scale: 2.0}
identifiability: {max_condition: 1000, max_relative_std: 0.5}
max_iterations: 50
