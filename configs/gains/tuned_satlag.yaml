# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_satlag.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  K: [0.20774969293296722, 0.5060284804206743]  # N m/rad
  T: [2.8930754602735993, 0.13037368534734925]  # s
  alpha: [1.4497898465367116, 1.0056305049352803]  # 1, > 1
  alpha_1: [2.3344971457656722, 0.6903993776488746]  # 1
  alpha_2: [0.23285655691207247, 0.22483464838899408]  # 1
  beta_1: [2.5739607963705673, 29.19093093546677]  # 1/rad
  beta_2: [0.2036385719800204, 0.294615094514943]  # 1/rad
derived:
  K_P: [0.20774969293296722, 0.5060284804206743]  # N m/rad, (29)
  K_I: [0.06445327419390373, 0.002833243266207754]  # N m/rad
  R_c: [3.6990499888276647, 2692.0787118293388]  # rad/(N m s)
  linearised:
    K: [1.2483479883780118, 10.1981946560495]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [88.23720251975327, 1.9792568436104563]  # s
    alpha: [1.002454270363507, 1.0000184029223542]  # 1
  input_bound: [0.499999432696209, 0.3499987592085976]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 motor1: {value: 3.6990499888276647, relation: ">=", bound: 3.666666666666667, margin: 0.03238332216099771}  # rad/(N m s)
  corollary1 motor2: {value: 2692.0787118293388, relation: ">=", bound: 7.857142857142857, margin: 2684.221568972196}  # rad/(N m s)
  input_bound motor1: {value: 0.499999432696209, relation: "<=", bound: 0.5, margin: 5.673037909992296e-07}  # N m
  linearised_lag motor1: {value: 1.2452917058504218, relation: ">", bound: 0, margin: 1.2452917058504218}  # N m/rad
  input_bound motor2: {value: 0.3499987592085976, relation: "<=", bound: 0.35, margin: 1.2407914024015199e-06}  # N m
  linearised_lag motor2: {value: 10.198006982918827, relation: ">", bound: 0, margin: 10.198006982918827}  # N m/rad
  loop_stability step: {value: 1.1333196564322634e-05, relation: ">", bound: 1e-10, margin: 1.1333096564322634e-05}  # 1
  loop_stability clamp: {value: 1.1333196564322634e-05, relation: ">", bound: 1e-10, margin: 1.1333096564322634e-05}  # 1
cost:
  total: 3.546525793168008  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.7731157924924583
      steady_state_error: {value: 0.0006092724599805135, term: 0.060927245998051355}  # rad
      overshoot: {value: 0.0001738717185784111, term: 3.477434371568222e-05}  # %
      settling_time: {value: 2.295, term: 0.0459}  # s
      iae: {value: 1.6662537089365461, term: 1.6662537089365461}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 6.321414528089422e-07, term: 6.321414528089421e-08}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.7734100006755498
      steady_state_error: {value: 0.0006091947800543659, term: 0.06091947800543659}  # rad
      overshoot: {value: 0.004745757256507943, term: 0.0009491514513015886}  # %
      settling_time: {value: 2.2940000000000005, term: 0.04588000000000001}  # s
      iae: {value: 1.66566118910694, term: 1.66566118910694}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 1.821118715498188e-06, term: 1.8211187154981882e-07}  # N m/s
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
  date: 2026-12-22  # UTC
