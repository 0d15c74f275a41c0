description: a lag compensator
plant: plant.yaml
controller: {type: lag, K: [0.5], T: [0.5], alpha: [1.5]}
target: [0.3]
expected_failures: {corollary1: "a seed: the reason is text"}
