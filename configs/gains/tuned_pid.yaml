# pbtune gain file: pid tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_pid.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_pid.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "tuned with the clamp in the loop: the PID commands up to 42x the limits at the step and saturates"
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: pid
  G_P: [3.2431284529756095, 14.674634252877105]  # N m/rad
  G_D: [0.4146209436515166, 0.18305009258264548]  # N m s/rad
  G_I: [0.0011843391707264358, 0.0010790454775910967]  # N m/(rad s)
  derivative_cutoff: [602.7565395753024, 549.79479246401]  # rad/s
  anti_windup: none
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  {}
cost:
  total: 3.304382929148865  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.6564409213349711
      steady_state_error: {value: 0.0006047814640138099, term: 0.06047814640138099}  # rad
      overshoot: {value: 0, term: 0}  # %
      settling_time: {value: 1.85, term: 0.037000000000000005}  # s
      iae: {value: 1.5589627397439112, term: 1.5589627397439112}  # rad s
      saturation: {value: 0.11648835116488351, term: 0}  # 1
      input_variation: {value: 3.5189678912104193e-07, term: 3.518967891210419e-08}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.6479420078138936
      steady_state_error: {value: 0.0005705365230814199, term: 0.057053652308141994}  # rad
      overshoot: {value: 0.0007266532611405196, term: 0.00014533065222810393}  # %
      settling_time: {value: 1.8450000000000002, term: 0.0369}  # s
      iae: {value: 1.5538429896638446, term: 1.5538429896638446}  # rad s
      saturation: {value: 0.26372802266477796, term: 0}  # 1
      input_variation: {value: 3.5189678912125877e-07, term: 3.518967891212588e-08}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_pid.yaml
  spec_sha256: a17a8bea84db0511298bc7870aaafd7de9fb1d920cbec1c305f15fcb92b18741
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 1998
  global_evaluations: 999
  date: 2026-12-12  # UTC
