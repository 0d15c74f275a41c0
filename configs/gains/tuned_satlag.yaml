# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_satlag.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  K: [0.8753732895148066, 0.6233755302843452]  # N m/rad
  T: [3.9670924760652646, 0.7369217271619397]  # s
  alpha: [1.0046758529947237, 1.0364227613338906]  # 1, > 1
  alpha_1: [0.5707968490762667, 0.5596662052372509]  # 1
  alpha_2: [0.0832998393579789, 0.05051967101980823]  # 1
  beta_1: [2.499196498685714, 29.698126719832846]  # 1/rad
  beta_2: [0.4905205914969037, 16.41398448356015]  # 1/rad
derived:
  K_P: [0.8753732895148066, 0.6233755302843452]  # N m/rad, (29)
  K_I: [0.004074067078529124, 0.021907139642236763]  # N m/rad
  R_c: [61.5848001042223, 59.76625176784208]  # rad/(N m s)
  linearised:
    K: [1.2487493108313086, 10.361148304779691]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [97.53017038281314, 0.9194363321031847]  # s
    alpha: [1.0001333251925064, 1.001756363603586]  # 1
  input_bound: [0.4999996845537533, 0.3499889589597092]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 motor1: {value: 61.5848001042223, relation: ">=", bound: 3.666666666666667, margin: 57.91813343755564}  # rad/(N m s)
  corollary1 motor2: {value: 59.76625176784208, relation: ">=", bound: 7.857142857142857, margin: 51.909108910699224}  # rad/(N m s)
  input_bound motor1: {value: 0.4999996845537533, relation: "<=", bound: 0.5, margin: 3.154462466792296e-07}  # N m
  linearised_lag motor1: {value: 1.2485828432833677, relation: ">", bound: 0, margin: 1.2485828432833677}  # N m/rad
  input_bound motor2: {value: 0.3499889589597092, relation: "<=", bound: 0.35, margin: 1.104104029076014e-05}  # N m
  linearised_lag motor2: {value: 10.342982267173094, relation: ">", bound: 0, margin: 10.342982267173094}  # N m/rad
cost:
  total: 3.50532573879895  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.7527241351450218
      steady_state_error: {value: 0.0006091903744397137, term: 0.06091903744397137}  # rad
      overshoot: {value: 0.0034001769297686835, term: 0.0006800353859537367}  # %
      settling_time: {value: 2.2560000000000002, term: 0.04512000000000001}  # s
      iae: {value: 1.6460050379574187, term: 1.6460050379574187}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 2.435767798473034e-07, term: 2.435767798473034e-08}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.7526016036539283
      steady_state_error: {value: 0.0006093395863628406, term: 0.060933958636284064}  # rad
      overshoot: {value: 0.003627251720961233, term: 0.0007254503441922466}  # %
      settling_time: {value: 2.2560000000000002, term: 0.04512000000000001}  # s
      iae: {value: 1.6458220379942787, term: 1.6458220379942787}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 1.5667917311493554e-06, term: 1.5667917311493556e-07}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_satlag.yaml
  spec_sha256: 2552ce7a0f3066271d8ce5742f29a5d4099b03c624947fc54f9b4924765d4a20
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 3988
  global_evaluations: 1999
  date: 2026-12-15  # UTC
