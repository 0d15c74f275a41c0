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
  K: [1.2194554812234717, 2.52916988957661]  # N m/rad
  T: [0.1210657518293868, 0.3070415904732665]  # s
  alpha: [1.002964109647921, 1.1111425135710118]  # 1, > 1
derived:
  K_P: [1.2194554812234717, 2.52916988957661]  # N m/rad, (29)
  K_I: [0.0036039173509144003, 0.2529813190859411]  # N m/rad
  R_c: [2285.169829475618, 11.586294834492962]  # rad/(N m s)
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 motor1: {value: 2285.169829475618, relation: ">=", bound: 3.666666666666667, margin: 2281.5031628089514}  # rad/(N m s)
  corollary1 motor2: {value: 11.586294834492962, relation: ">=", bound: 7.857142857142857, margin: 3.7291519773501056}  # rad/(N m s)
  loop_stability step: {value: 0.0023568231404570428, relation: ">", bound: 1e-10, margin: 0.0023568230404570427}  # 1
  loop_stability clamp: {value: 0.0023568231404570428, relation: ">", bound: 1e-10, margin: 0.0023568230404570427}  # 1
cost:
  total: 3.3250952635982314  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.6958815301950259
      steady_state_error: {value: 0.0006105608348889853, term: 0.06105608348889853}  # rad
      overshoot: {value: 0.040514042914407966, term: 0.008102808582881593}  # %
      settling_time: {value: 2.063, term: 0.041260000000000005}  # s
      iae: {value: 1.585462638122248, term: 1.585462638122248}  # rad s
      saturation: {value: 0.10578942105789421, term: 0}  # 1
      input_variation: {value: 9.977286629259813e-12, term: 9.977286629259813e-13}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.6292137334032055
      steady_state_error: {value: 1.885563030377733e-06, term: 0.0001885563030377733}  # rad
      overshoot: {value: 0.042337765361666335, term: 0.008467553072333267}  # %
      settling_time: {value: 2.064, term: 0.041280000000000004}  # s
      iae: {value: 1.5792776240269997, term: 1.5792776240269997}  # rad s
      saturation: {value: 0.25531205732855594, term: 0}  # 1
      input_variation: {value: 8.348184882094045e-12, term: 8.348184882094045e-13}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_lag.yaml
  spec_sha256: 6ab84d29bff2a6eeccbd692a29cfe6d61d6d776e650d0c2fafa9a286a55dbf9f
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 1902
  global_evaluations: 999
  date: 2026-12-22  # UTC
