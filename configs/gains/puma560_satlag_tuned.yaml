# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/puma560_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/puma560_satlag.yaml
plant: {file: ../robots/puma560.yaml, actuator_limit: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # actuator limits in N m
target: [0.5, -0.4983297695575401, 0.500023704179428, 0.5, 0.5, 0.5]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [365.42001200030563, 503.0811542780516, 197.39762627084804, 63.62909783574098, 63.811488432833386, 39.98442618766305]  # N m/rad
  T: [0.07387392223647579, 0.14089804276963547, 0.09853252051864479, 0.028644065458512932, 0.02898221704352764, 0.028902464939973522]  # s
  alpha: [1.1603447623129541, 1.105193929533352, 1.0811960011874941, 1.0729289752997317, 1.0671734018317527, 1.075094039342441]  # 1, > 1
  alpha_1: [0.12618418428375985, 0.04154191845754065, 0.0687050810499362, 0.035132460977098774, 0.03506079561093764, 0.02140620282791948]  # 1
  alpha_2: [0.8929741950785499, 0.8486250232505438, 0.493287945248258, 0.4202983740199496, 0.7545124902445376, 0.5073031489719777]  # 1
  beta_1: [420.1609878204424, 279.9758231418408, 312.0276525264419, 263.07164903920795, 266.0971295991659, 122.40744650034678]  # 1/rad
  beta_2: [15.788389745986477, 16.05122275796782, 9.611011418629174, 9.292059718708575, 9.440736599073052, 9.47107475961442]  # 1/rad
derived:
  K_P: [365.42001200030563, 503.0811542780516, 197.39762627084804, 63.62909783574098, 63.811488432833386, 39.98442618766305]  # N m/rad, (29)
  K_I: [50.496358385580244, 47.88397952477687, 14.824229722911124, 4.324987964008179, 4.016624427317522, 2.7928645898341813]  # N m/rad
  R_c: [0.23102646683560918, 0.13411159030615052, 0.6332042780716785, 7.523318799197112, 8.049560669616712, 11.523085471102856]  # rad/(N m s)
  linearised:
    K: [19373.718161598143, 5851.202489690525, 4231.78764218986, 588.0826751531164, 595.334199511013, 104.77033736975082]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.005856548616018562, 0.010157578877570789, 0.022097395536438625, 0.0076432741200664666, 0.004133371274110457, 0.005638863586475512]  # s
    alpha: [1.0381490329433143, 1.1254579989548787, 1.0168885048976544, 1.0295714563782974, 1.0504850247344089, 1.1468930627288298]  # 1
  input_bound: [91.2021711189818, 61.53449952608658, 20.87483373190661, 4.0532322056506604, 5.267874852605666, 2.2727437380063016]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  C1: {value: 0.12033945666214685, relation: ">", bound: 0, margin: 0.12033945666214685}  # N m s/rad
  input_bound joint1_motor: {value: 91.2021711189818, relation: "<=", bound: 97.6, margin: 6.397828881018199}  # N m
  linearised_lag joint1_motor: {value: 18661.788959789938, relation: ">", bound: 0, margin: 18661.788959789938}  # N m/rad
  input_bound joint2_motor: {value: 98.964102671393, relation: "<=", bound: 186.4, margin: 87.43589732860701}  # N m
  linearised_lag joint2_motor: {value: 5198.9523332937, relation: ">", bound: 0, margin: 5198.9523332937}  # N m/rad
  input_bound joint3_motor: {value: 22.01538470324852, relation: "<=", bound: 89.4, margin: 67.38461529675149}  # N m
  linearised_lag joint3_motor: {value: 4161.506027266747, relation: ">", bound: 0, margin: 4161.506027266747}  # N m/rad
  input_bound joint4: {value: 4.054479744328635, relation: "<=", bound: 24.2, margin: 20.145520255671364}  # N m
  linearised_lag joint4: {value: 571.1917045775558, relation: ">", bound: 0, margin: 571.1917045775558}  # N m/rad
  input_bound joint5: {value: 5.29134252556621, relation: "<=", bound: 20.1, margin: 14.80865747443379}  # N m
  linearised_lag joint5: {value: 566.7231664359325, relation: ">", bound: 0, margin: 566.7231664359325}  # N m/rad
  input_bound joint6: {value: 2.2727437380063016, relation: "<=", bound: 21.3, margin: 19.0272562619937}  # N m
  linearised_lag joint6: {value: 91.35144397897767, relation: ">", bound: 0, margin: 91.35144397897767}  # N m/rad
  C2 reach: {value: 11.727518195923896, relation: ">", bound: 0.00041001232846663667, margin: 11.72710818359543}  # N m/rad
  C2 lift: {value: 11.727518195923896, relation: ">", bound: 0.00041898377596876217, margin: 11.727099212147927}  # N m/rad
  loop_stability reach: {value: 1.3248571906210316e-07, relation: ">", bound: 1e-10, margin: 1.3238571906210315e-07}  # 1
  loop_stability lift: {value: 2.4825939970440913e-08, relation: ">", bound: 1e-10, margin: 2.4725939970440912e-08}  # 1
  requirement overshoot in reach: {value: 33.632257753468544, relation: "<=", bound: 40, margin: 6.367742246531456}  # %
  requirement steady_state_error in reach: {value: 0.000557548007258265, relation: "<=", bound: 0.005, margin: 0.004442451992741735}  # rad
  requirement overshoot in lift: {value: 31.53040454527062, relation: "<=", bound: 40, margin: 8.46959545472938}  # %
  requirement steady_state_error in lift: {value: 0.0017877845769006663, relation: "<=", bound: 0.005, margin: 0.003212215423099334}  # rad
cost:
  total: 49.16065587611748  # 1
  parts:
    - scenario: reach
      variant: nominal
      weight: 1
      cost: 21.917513841470555
      steady_state_error: {value: 0.0005575480072582652, term: 0.2787740036291326}  # rad
      overshoot: {value: 33.632257753468544, term: 6.726451550693708}  # %
      settling_time: {value: 2.152, term: 0.21520000000000003}  # s
      iae: {value: 1.4697088287147713, term: 14.697088287147713}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: lift
      variant: nominal
      weight: 1
      cost: 27.243142034646926
      steady_state_error: {value: 0.001787784576900666, term: 0.893892288450333}  # rad
      overshoot: {value: 31.53040454527062, term: 6.306080909054124}  # %
      settling_time: {value: 2.5260000000000002, term: 0.25260000000000005}  # s
      iae: {value: 1.979056883714247, term: 19.79056883714247}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/puma560_satlag.yaml
  spec_sha256: 35e87740edbef0bd27b13fb3c6fe83a5b13724787d4f66f53bf8cb3d62524d0f
  plant_file: configs/robots/puma560.yaml
  plant_sha256: b71476d6ac6626637d07f2af75d59ea18e0e208760d30060d441301c3f15758a
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 2665
  global_evaluations: 1199
  date: 2026-12-22  # UTC
