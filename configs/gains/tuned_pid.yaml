# pbtune gain file: pid tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_pid.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_pid.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "tuned with the clamp in the loop: the PID commands up to 41x the limits at the step and saturates"
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: pid
  G_P: [7.828111523581349, 14.442846771723515]  # N m/rad
  G_D: [1.3499280041649953, 0.021426631315722484]  # N m s/rad
  G_I: [0.0015027795137997077, 0.001747569792164929]  # N m/(rad s)
  derivative_cutoff: [187.71788766811247, 180.17973787588403]  # rad/s
  anti_windup: none
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  loop_stability step: {value: 1.2099945412291646e-07, relation: ">", bound: 1e-10, margin: 1.2089945412291645e-07}  # 1
  loop_stability clamp: {value: 1.2099945412291646e-07, relation: ">", bound: 1e-10, margin: 1.2089945412291645e-07}  # 1
cost:
  total: 3.213958947843987  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.6392526832925927
      steady_state_error: {value: 0.0005994023159687769, term: 0.05994023159687769}  # rad
      overshoot: {value: 0, term: 0}  # %
      settling_time: {value: 1.689, term: 0.033780000000000004}  # s
      iae: {value: 1.5455324011613312, term: 1.5455324011613312}  # rad s
      saturation: {value: 0.1264873512648735, term: 0}  # 1
      input_variation: {value: 5.053438376641066e-07, term: 5.0534383766410665e-08}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.5747062645513947
      steady_state_error: {value: 2.620671413684515e-05, term: 0.0026206714136845152}  # rad
      overshoot: {value: 0.008581068129953628, term: 0.0017162136259907257}  # %
      settling_time: {value: 1.6870000000000003, term: 0.033740000000000006}  # s
      iae: {value: 1.5366293289773356, term: 1.5366293289773356}  # rad s
      saturation: {value: 0.27197733522206485, term: 0}  # 1
      input_variation: {value: 5.053438376645403e-07, term: 5.053438376645403e-08}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_pid.yaml
  spec_sha256: a17a8bea84db0511298bc7870aaafd7de9fb1d920cbec1c305f15fcb92b18741
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 2000
  global_evaluations: 999
  date: 2026-12-22  # UTC
