# pbtune gain file: pid tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_pid_antiwindup.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_pid_antiwindup.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "tuned with the clamp in the loop: the PID commands up to 8x the limits at the step and saturates (anti-windup acts)"
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: pid
  G_P: [3.279935847028569, 2.8474936137223574]  # N m/rad
  G_D: [0.43163220987293055, 0.2641115578032731]  # N m s/rad
  G_I: [2.927627298936697, 2.9197977148334338]  # N m/(rad s)
  derivative_cutoff: [28.033507883181205, 16.645570137321926]  # rad/s
  anti_windup: back_calculation
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  loop_stability step: {value: 0.001602397980449366, relation: ">", bound: 1e-10, margin: 0.001602397880449366}  # 1
  loop_stability clamp: {value: 0.001602397980449366, relation: ">", bound: 1e-10, margin: 0.001602397880449366}  # 1
cost:
  total: 3.6901533502013777  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.805810942342287
      steady_state_error: {value: 0.0004420062958167646, term: 0.044200629581676455}  # rad
      overshoot: {value: 0.2510350125817462, term: 0.05020700251634924}  # %
      settling_time: {value: 2.1390000000000002, term: 0.042780000000000006}  # s
      iae: {value: 1.668532398163184, term: 1.668532398163184}  # rad s
      saturation: {value: 0.1004899510048995, term: 0}  # 1
      input_variation: {value: 0.0009091208107720656, term: 9.091208107720657e-05}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.8843424078590905
      steady_state_error: {value: 0.0005676273345978742, term: 0.05676273345978741}  # rad
      overshoot: {value: 0.01762478195506123, term: 0.003524956391012246}  # %
      settling_time: {value: 2.564, term: 0.051280000000000006}  # s
      iae: {value: 1.7726838059272136, term: 1.7726838059272136}  # rad s
      saturation: {value: 0.23898008499291726, term: 0}  # 1
      input_variation: {value: 0.0009091208107719932, term: 9.091208107719933e-05}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_pid_antiwindup.yaml
  spec_sha256: 862787b4284dac714d1897a38b30eb13ef6f74c37546177c9ad4e666314b4d70
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 2000
  global_evaluations: 999
  date: 2026-12-22  # UTC
