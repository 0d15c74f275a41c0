# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/pelican_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/pelican_satlag.yaml
plant: {file: ../robots/pelican_2dof.yaml, actuator_limit: [150, 15]}  # actuator limits in N m
target: [0.8, 0.6]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [72.11715117693512, 9.672456047316185]  # N m/rad
  T: [0.018683571620935726, 0.49925985346778123]  # s
  alpha: [1.018690535914023, 1.0086550376958692]  # 1, > 1
  alpha_1: [0.2522168244564214, 0.4639344946338465]  # 1
  alpha_2: [0.3288568441771682, 0.03126480059643399]  # 1
  beta_1: [49.19084765784071, 30.953616323854824]  # 1/rad
  beta_2: [0.5286227105694883, 0.22773837013697834]  # 1/rad
derived:
  K_P: [72.11715117693512, 9.672456047316185]  # N m/rad, (29)
  K_I: [1.323177311036977, 0.08299712842598353]  # N m/rad
  R_c: [39.70816173701956, 23.925863815365737]  # rad/(N m s)
  linearised:
    K: [894.740142442096, 138.90082479422975]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.10945555470808466, 70.7254285715183]  # s
    alpha: [1.0002571493845347, 1.0000042545336327]  # 1
  input_bound: [18.624294773484703, 4.489980896850042]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 shoulder: {value: 39.70816173701956, relation: ">=", bound: 0.5641025641025642, margin: 39.144059172917}  # rad/(N m s)
  corollary1 elbow: {value: 23.925863815365737, relation: ">=", bound: 6.2857142857142865, margin: 17.640149529651453}  # rad/(N m s)
  input_bound shoulder: {value: 30.185004925110967, relation: "<=", bound: 150, margin: 119.81499507488903}  # N m
  linearised_lag shoulder: {value: 894.5101197153513, relation: ">", bound: 0, margin: 894.5101197153513}  # N m/rad
  input_bound elbow: {value: 4.942880707209159, relation: "<=", bound: 15, margin: 10.05711929279084}  # N m
  linearised_lag elbow: {value: 138.9002338385133, relation: ">", bound: 0, margin: 138.9002338385133}  # N m/rad
  C2 up: {value: 0.0005909532036472036, relation: ">", bound: 1.8126344584994367e-05, margin: 0.0005728268590622092}  # N m/rad
  C2 out: {value: 0.0005909532095103288, relation: ">", bound: 1.2332570188508969e-05, margin: 0.0005786206393218198}  # N m/rad
  loop_stability up: {value: 1.4139086158437841e-05, relation: ">", bound: 1e-10, margin: 1.4138986158437841e-05}  # 1
  loop_stability out: {value: 1.4139086017772584e-05, relation: ">", bound: 1e-10, margin: 1.4138986017772584e-05}  # 1
cost:
  total: 16.88936598252637  # 1
  parts:
    - scenario: up
      variant: nominal
      weight: 1
      cost: 5.640272857524251
      steady_state_error: {value: 0.0006309065569961562, term: 0.3154532784980781}  # rad
      overshoot: {value: 17.58119342557909, term: 3.5162386851158183}  # %
      settling_time: {value: 0.467, term: 0.046700000000000005}  # s
      iae: {value: 0.17618808931091173, term: 1.7618808931091172}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 8.012368990506502e-09, term: 8.012368990506503e-10}  # N m/s
    - scenario: up
      variant: sticky
      weight: 0.5
      cost: 2.42276718195242
      steady_state_error: {value: 0.0007876991746924439, term: 0.39384958734622194}  # rad
      overshoot: {value: 12.993365989590083, term: 2.598673197918017}  # %
      settling_time: {value: 0.456, term: 0.0456}  # s
      iae: {value: 0.18074115782409797, term: 1.8074115782409796}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 3.996226682900783e-09, term: 3.996226682900783e-10}  # N m/s
    - scenario: out
      variant: nominal
      weight: 1
      cost: 5.972750421878337
      steady_state_error: {value: 0.00012711689560829112, term: 0.06355844780414556}  # rad
      overshoot: {value: 12.735247680378432, term: 2.5470495360756864}  # %
      settling_time: {value: 0.552, term: 0.055200000000000006}  # s
      iae: {value: 0.33069424376663004, term: 3.3069424376663004}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 3.3220491357788262e-09, term: 3.3220491357788263e-10}  # N m/s
    - scenario: out
      variant: sticky
      weight: 0.5
      cost: 2.853575521171363
      steady_state_error: {value: 0.0009205474301132588, term: 0.4602737150566294}  # rad
      overshoot: {value: 8.27026621718875, term: 1.65405324343775}  # %
      settling_time: {value: 0.532, term: 0.053200000000000004}  # s
      iae: {value: 0.3539624082764799, term: 3.539624082764799}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 1.0835486341509437e-08, term: 1.0835486341509438e-09}  # N m/s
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
  date: 2026-12-22  # UTC
