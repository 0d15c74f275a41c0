# pbtune gain file: pid tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_pid_antiwindup.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_pid_antiwindup.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "tuned with the clamp in the loop: the PID commands up to 9x the limits at the step and saturates (anti-windup acts)"
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: pid
  G_P: [4.236980888147547, 3.18947727467286]  # N m/rad
  G_D: [0.49956204543007, 0.07985539496633735]  # N m s/rad
  G_I: [4.539858084880592, 5.090808075253152]  # N m/(rad s)
  derivative_cutoff: [454.9104152402286, 25.284429732292924]  # rad/s
  anti_windup: back_calculation
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  {}
cost:
  total: 3.557505338800363  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.7639157544292772
      steady_state_error: {value: 0.00045795348013175427, term: 0.045795348013175426}  # rad
      overshoot: {value: 0.1045897768145343, term: 0.02091795536290686}  # %
      settling_time: {value: 2.117, term: 0.04234}  # s
      iae: {value: 1.6539069402155095, term: 1.6539069402155095}  # rad s
      saturation: {value: 0.10258974102589741, term: 0}  # 1
      input_variation: {value: 0.009555108376853097, term: 0.0009555108376853097}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.7935895843710854
      steady_state_error: {value: 0.0004586885947912046, term: 0.045868859479120457}  # rad
      overshoot: {value: 0.09957671158804526, term: 0.019915342317609053}  # %
      settling_time: {value: 2.308, term: 0.04616}  # s
      iae: {value: 1.681495651042833, term: 1.681495651042833}  # rad s
      saturation: {value: 0.24447962669777518, term: 0}  # 1
      input_variation: {value: 0.0014973153152290466, term: 0.00014973153152290466}  # N m/s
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
  date: 2026-12-12  # UTC
