plant: plant.yaml
controller: {type: lag, K: [0.5], T: [0.5], alpha: [1.5]}
simulation: {mode: sampled, sample_rate: 1000, substeps: 2, quantisation: true}
metrics: {final_window: 0.5, settling_band: 0.02}
scenarios:
  step: {type: step, target: [0.5], duration: 2.0}
  clamp: {type: clamp, target: [0.5], release_time: 0.5, duration: 2.0}
