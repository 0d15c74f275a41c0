# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_satlag.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  K: [0.9216291846002065, 0.6081732059164116]  # N m/rad
  T: [3.8073341685147373, 0.7419836978122994]  # s
  alpha: [1.0048198597218962, 1.034418030068945]  # 1, > 1
  alpha_1: [0.5420743077007607, 0.5738134664355348]  # 1
  alpha_2: [0.09141877806173111, 0.0504759082697422]  # 1
  beta_1: [2.4977620583029836, 26.351268075958412]  # 1/rad
  beta_2: [0.5301980475966052, 18.061102916621344]  # 1/rad
derived:
  K_P: [0.9216291846002065, 0.6081732059164116]  # N m/rad, (29)
  K_I: [0.004420815673973702, 0.020235652395736523]  # N m/rad
  R_c: [59.12734607689509, 64.3861332740194]  # rad/(N m s)
  linearised:
    K: [1.2478606988431877, 9.196012184481578]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [78.91527762257041, 0.8402140418051482]  # s
    alpha: [1.0001717451249197, 1.0020101024018022]  # 1
  input_bound: [0.49999564776592437, 0.34999938841421396]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 motor1: {value: 59.12734607689509, relation: ">=", bound: 3.666666666666667, margin: 55.46067941022842}  # rad/(N m s)
  corollary1 motor2: {value: 64.3861332740194, relation: ">=", bound: 7.857142857142857, margin: 56.528990416876546}  # rad/(N m s)
  input_bound motor1: {value: 0.49999564776592437, relation: "<=", bound: 0.5, margin: 4.35223407563301e-06}  # N m
  linearised_lag motor1: {value: 1.2476464216526455, relation: ">", bound: 0, margin: 1.2476464216526455}  # N m/rad
  input_bound motor2: {value: 0.34999938841421396, relation: "<=", bound: 0.35, margin: 6.115857860145013e-07}  # N m
  linearised_lag motor2: {value: 9.177564340358328, relation: ">", bound: 0, margin: 9.177564340358328}  # N m/rad
cost:
  total: 3.5057025817031753  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.7528829991860788
      steady_state_error: {value: 0.0006098209757604108, term: 0.06098209757604108}  # rad
      overshoot: {value: 0.00041236906407338125, term: 8.247381281467625e-05}  # %
      settling_time: {value: 2.258, term: 0.04516}  # s
      iae: {value: 1.6466584134175157, term: 1.6466584134175157}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 1.437970751312959e-07, term: 1.4379707513129591e-08}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.7528195825170965
      steady_state_error: {value: 0.0006099058803460323, term: 0.06099058803460323}  # rad
      overshoot: {value: 0.0011375494999299463, term: 0.00022750989998598925}  # %
      settling_time: {value: 2.258, term: 0.04516}  # s
      iae: {value: 1.6464413879793216, term: 1.6464413879793216}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 9.660318573811847e-07, term: 9.660318573811848e-08}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_satlag.yaml
  spec_sha256: 2552ce7a0f3066271d8ce5742f29a5d4099b03c624947fc54f9b4924765d4a20
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 4000
  global_evaluations: 1999
  date: 2026-12-12  # UTC
