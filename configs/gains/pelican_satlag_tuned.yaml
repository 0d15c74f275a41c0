# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/pelican_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/pelican_satlag.yaml
plant: {file: ../robots/pelican_2dof.yaml, actuator_limit: [150, 15]}  # actuator limits in N m
target: [0.8, 0.6]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [85.91680796217173, 15.200760647143602]  # N m/rad
  T: [0.09455527483397189, 0.03359222756993097]  # s
  alpha: [1.0500304532532552, 1.0063793372990524]  # 1, > 1
  alpha_1: [0.21337160261813184, 0.3416147729291995]  # 1
  alpha_2: [0.3373365818857396, 0.25535778076894183]  # 1
  beta_1: [42.29365585653519, 15.650791267400624]  # 1/rad
  beta_2: [17.033291824828137, 2.2817572600858362]  # 1/rad
derived:
  K_P: [85.91680796217173, 15.200760647143602]  # N m/rad, (29)
  K_I: [4.093649694732802, 0.09635609136266997]  # N m/rad
  R_c: [2.4603770528229933, 306.98722997903883]  # rad/(N m s)
  linearised:
    K: [775.3360542330994, 81.27149770714942]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.01675506579029863, 0.05798048708867542]  # s
    alpha: [1.0312868770088826, 1.000691288874044]  # 1
  input_bound: [19.713144802181617, 5.217409674479014]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 shoulder: {value: 2.4603770528229933, relation: ">=", bound: 0.5641025641025642, margin: 1.896274488720429}  # rad/(N m s)
  corollary1 elbow: {value: 306.98722997903883, relation: ">=", bound: 6.2857142857142865, margin: 300.70151569332455}  # rad/(N m s)
  input_bound shoulder: {value: 31.273854953807877, relation: "<=", bound: 150, margin: 118.72614504619213}  # N m
  linearised_lag shoulder: {value: 751.8141377711154, relation: ">", bound: 0, margin: 751.8141377711154}  # N m/rad
  input_bound elbow: {value: 5.670309484838131, relation: "<=", bound: 15, margin: 9.329690515161868}  # N m
  linearised_lag elbow: {value: 81.21535443622612, relation: ">", bound: 0, margin: 81.21535443622612}  # N m/rad
  C2 up: {value: 0.05610452377285251, relation: ">", bound: 1.7165222640256792e-05, margin: 0.05608735855021225}  # N m/rad
  C2 out: {value: 0.056104677959997074, relation: ">", bound: 1.1371448243771395e-05, margin: 0.0560933065117533}  # N m/rad
cost:
  total: 20.331087546857603  # 1
  parts:
    - scenario: up
      variant: nominal
      weight: 1
      cost: 6.290838917311076
      steady_state_error: {value: 0.0010108806930047042, term: 0.5054403465023521}  # rad
      overshoot: {value: 19.422796199149126, term: 3.884559239829825}  # %
      settling_time: {value: 0.489, term: 0.0489}  # s
      iae: {value: 0.18519393309788995, term: 1.8519393309788994}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: up
      variant: sticky
      weight: 0.5
      cost: 3.7538167329497205
      steady_state_error: {value: 0.004234381776681308, term: 2.1171908883406543}  # rad
      overshoot: {value: 16.811011928283417, term: 3.3622023856566834}  # %
      settling_time: {value: 0.482, term: 0.0482}  # s
      iae: {value: 0.1980040191902104, term: 1.980040191902104}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: out
      variant: nominal
      weight: 1
      cost: 6.981153458510041
      steady_state_error: {value: 0.000616305735294253, term: 0.3081528676471265}  # rad
      overshoot: {value: 15.944573994010934, term: 3.1889147988021866}  # %
      settling_time: {value: 0.582, term: 0.0582}  # s
      iae: {value: 0.34258857920607294, term: 3.425885792060729}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: out
      variant: sticky
      weight: 0.5
      cost: 3.3052784380867672
      steady_state_error: {value: 0.0011773866425297474, term: 0.5886933212648737}  # rad
      overshoot: {value: 11.47371534233922, term: 2.2947430684678443}  # %
      settling_time: {value: 0.5690000000000001, term: 0.056900000000000006}  # s
      iae: {value: 0.3670220486440816, term: 3.670220486440816}  # rad s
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
