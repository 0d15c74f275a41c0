# pbtune gain file: lag tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_lag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_lag.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "tuned with the clamp in the loop: a 1 rad step starts far above the sublevel set of H_d where u stays inside (0.5, 0.35) N m, so Theorem 2 does not cover the step; the simulated rig loop is what the tune measured"
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: lag
  K: [1.1493338901694594, 2.151344349889591]  # N m/rad
  T: [0.22429380786158026, 0.6133611803915423]  # s
  alpha: [1.0534490166706292, 1.0439555274576535]  # 1, > 1
derived:
  K_P: [1.1493338901694594, 2.151344349889591]  # N m/rad, (29)
  K_I: [0.05831394332678316, 0.09058190043088354]  # N m/rad
  R_c: [72.57662748876123, 17.240914090444555]  # rad/(N m s)
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 motor1: {value: 72.57662748876123, relation: ">=", bound: 3.666666666666667, margin: 68.90996082209456}  # rad/(N m s)
  corollary1 motor2: {value: 17.240914090444555, relation: ">=", bound: 7.857142857142857, margin: 9.383771233301697}  # rad/(N m s)
cost:
  total: 3.3485536307452755  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.7080437049482482
      steady_state_error: {value: 0.0005879483535717331, term: 0.05879483535717331}  # rad
      overshoot: {value: 0.03961189955568045, term: 0.00792237991113609}  # %
      settling_time: {value: 2.09, term: 0.0418}  # s
      iae: {value: 1.5995264773651867, term: 1.5995264773651867}  # rad s
      saturation: {value: 0.10108989101089891, term: 0}  # 1
      input_variation: {value: 1.2314752001409308e-07, term: 1.2314752001409309e-08}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.640509925797027
      steady_state_error: {value: 3.75644377924922e-06, term: 0.000375644377924922}  # rad
      overshoot: {value: 0.0393258283581277, term: 0.00786516567162554}  # %
      settling_time: {value: 2.0920000000000005, term: 0.04184000000000001}  # s
      iae: {value: 1.5904290987518288, term: 1.5904290987518288}  # rad s
      saturation: {value: 0.2518123489709191, term: 0}  # 1
      input_variation: {value: 1.6995647819577722e-07, term: 1.6995647819577723e-08}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_lag.yaml
  spec_sha256: 6ab84d29bff2a6eeccbd692a29cfe6d61d6d776e650d0c2fafa9a286a55dbf9f
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 1826
  global_evaluations: 999
  date: 2026-12-12  # UTC
