plant: plant.yaml
controller: {type: lag}
design:
  K: {min: [0.05], max: [5.0]}
  T: {min: [0.05], max: [5.0], initial: [0.5]}
  alpha: {fixed: [1.5]}
scenarios:
  step: {type: step, target: [0.5], duration: 2.0}
  back: {type: step, target: [-0.2], duration: 2.0, weight: 0.5}
cost:
  steady_state_error: {weight: 1.0, scale: 0.01}
  iae: {weight: 1.0, scale: 0.1}
constraints: {corollary1_margin: 0.1}
search: {max_evaluations: 300, seed: 7, threads: 2}
