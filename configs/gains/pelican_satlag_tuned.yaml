# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/pelican_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/pelican_satlag.yaml
plant: {file: ../robots/pelican_2dof.yaml, actuator_limit: [150, 15]}  # actuator limits in N m
target: [0.8, 0.6]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [85.92818863864387, 15.168680274929054]  # N m/rad
  T: [0.09216125208114319, 0.03381867668217008]  # s
  alpha: [1.0501403446964013, 1.0063528913145954]  # 1, > 1
  alpha_1: [0.21297279193720053, 0.34606468471698076]  # 1
  alpha_2: [0.3320549224854791, 0.2532124879366679]  # 1
  beta_1: [42.817310611691944, 15.387860490666887]  # 1/rad
  beta_2: [17.324325667484985, 2.2950311044734977]  # 1/rad
derived:
  K_P: [85.92818863864387, 15.168680274929054]  # N m/rad, (29)
  K_I: [4.102755426204092, 0.09575664561025879]  # N m/rad
  R_c: [2.518422909809731, 306.8486150116076]  # rad/(N m s)
  linearised:
    K: [783.5724656262857, 80.77618170926512]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.016317259152030708, 0.05852398918811377]  # s
    alpha: [1.0310559601521085, 1.0006893798591898]  # 1
  input_bound: [19.6627063755035, 5.273591335387452]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 shoulder: {value: 2.518422909809731, relation: ">=", bound: 0.5641025641025642, margin: 1.9543203457071665}  # rad/(N m s)
  corollary1 elbow: {value: 306.8486150116076, relation: ">=", bound: 6.2857142857142865, margin: 300.5629007258933}  # rad/(N m s)
  input_bound shoulder: {value: 31.223416527129764, relation: "<=", bound: 150, margin: 118.77658347287024}  # N m
  linearised_lag shoulder: {value: 759.9708414572258, relation: ">", bound: 0, margin: 759.9708414572258}  # N m/rad
  input_bound elbow: {value: 5.726491145746569, relation: "<=", bound: 15, margin: 9.273508854253432}  # N m
  linearised_lag elbow: {value: 80.72053459848988, relation: ">", bound: 0, margin: 80.72053459848988}  # N m/rad
  C2 up: {value: 0.055608812256739124, relation: ">", bound: 1.7248383831259414e-05, margin: 0.05559156387290786}  # N m/rad
  C2 out: {value: 0.05560896558950966, relation: ">", bound: 1.1454609434774018e-05, margin: 0.055597510980074885}  # N m/rad
cost:
  total: 20.41609113538336  # 1
  parts:
    - scenario: up
      variant: nominal
      weight: 1
      cost: 6.248184884021786
      steady_state_error: {value: 0.0008431478916606295, term: 0.4215739458303147}  # rad
      overshoot: {value: 19.69690803584223, term: 3.939381607168446}  # %
      settling_time: {value: 0.488, term: 0.0488}  # s
      iae: {value: 0.18384293310230243, term: 1.8384293310230242}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: up
      variant: sticky
      weight: 0.5
      cost: 3.740653397435242
      steady_state_error: {value: 0.004078405657081942, term: 2.039202828540971}  # rad
      overshoot: {value: 17.089494559537457, term: 3.4178989119074914}  # %
      settling_time: {value: 0.481, term: 0.048100000000000004}  # s
      iae: {value: 0.19761050544220224, term: 1.9761050544220222}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: out
      variant: nominal
      weight: 1
      cost: 7.077793621943526
      steady_state_error: {value: 0.0006994588112014851, term: 0.34972940560074256}  # rad
      overshoot: {value: 16.207963270706728, term: 3.2415926541413453}  # %
      settling_time: {value: 0.582, term: 0.0582}  # s
      iae: {value: 0.34282715622014387, term: 3.4282715622014384}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: out
      variant: sticky
      weight: 0.5
      cost: 3.349459231982805
      steady_state_error: {value: 0.0012548159159595322, term: 0.6274079579797661}  # rad
      overshoot: {value: 11.720409050065044, term: 2.3440818100130087}  # %
      settling_time: {value: 0.5690000000000001, term: 0.056900000000000006}  # s
      iae: {value: 0.36705286959728345, term: 3.6705286959728345}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/pelican_satlag.yaml
  spec_sha256: 58a54bc508d277410fde5d1a9e3d662d7bd62bb453abca5d8f4c4b7abeb15b8c
  plant_file: configs/robots/pelican_2dof.yaml
  plant_sha256: 712c0172bd8ef4e19c9eda1483cd79c1fb44d5fa14dbf774d1078f935d6adeb4
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 3000
  global_evaluations: 1499
  date: 2026-12-15  # UTC
