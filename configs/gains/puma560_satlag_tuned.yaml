# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/puma560_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/puma560_satlag.yaml
plant: {file: ../robots/puma560.yaml, actuator_limit: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # actuator limits in N m
target: [0.5, -0.4983297695575401, 0.500023704179428, 0.5, 0.5, 0.5]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [364.0955608258614, 491.82348314323855, 186.04875456768667, 63.05952607481342, 65.17788598679604, 40.136103072639365]  # N m/rad
  T: [0.07247947468089033, 0.15165097623071286, 0.08866510042528081, 0.028114265772715183, 0.029169068743930975, 0.027701060795787835]  # s
  alpha: [1.1716683676958513, 1.1035674903695973, 1.0902606401813881, 1.071844310006402, 1.068741287856902, 1.0815991311356088]  # 1, > 1
  alpha_1: [0.1254363695133393, 0.03978238006574246, 0.07441739964273895, 0.031869492673840705, 0.03398115424841761, 0.02219760095799612]  # 1
  alpha_2: [0.8820113681674276, 0.90915289532628, 0.4707393563148031, 0.4639766691760192, 0.7931389211707057, 0.5265777778015022]  # 1
  beta_1: [408.1403939765869, 287.1671283350588, 318.1292237266174, 271.77371008020634, 258.8599850416369, 122.64713944282937]  # 1/rad
  beta_2: [15.637220183052852, 15.783116614008275, 9.681293904907465, 9.423441303684342, 10.124127527836604, 9.526366618290911]  # 1/rad
derived:
  K_P: [364.0955608258614, 491.82348314323855, 186.04875456768667, 63.05952607481342, 65.17788598679604, 40.136103072639365]  # N m/rad, (29)
  K_I: [53.345888935448535, 46.15660056905067, 15.402628576443432, 4.2267968378249074, 4.1922323703868996, 3.0279898010439403]  # N m/rad
  R_c: [0.220739117239505, 0.12945596780384483, 0.6716176689904841, 7.8510939311005545, 7.6517276111921175, 11.022569905455502]  # rad/(N m s)
  linearised:
    K: [18640.10863359376, 5618.685823737113, 4404.583254577268, 546.1768591397866, 573.3282195997999, 109.26942723942562]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.005914202026097548, 0.010288299660374433, 0.020873346187444755, 0.006658914915492051, 0.0036543440295515044, 0.005142462068821028]  # s
    alpha: [1.041093781156863, 1.133628646761921, 1.0161950013131875, 1.035021364683528, 1.0623774690515375, 1.1614534667067704]  # 1
  input_bound: [92.72250579198186, 61.52931577743263, 21.095887983328367, 3.9708102223548645, 5.539842456848669, 2.4853973406547816]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  C1: {value: 0.11600476082845552, relation: ">", bound: 0, margin: 0.11600476082845552}  # N m s/rad
  input_bound joint1_motor: {value: 92.72250579198186, relation: "<=", bound: 97.6, margin: 4.877494208018135}  # N m
  linearised_lag joint1_motor: {value: 17904.35114585055, relation: ">", bound: 0, margin: 17904.35114585055}  # N m/rad
  input_bound joint2_motor: {value: 98.95891892273903, relation: "<=", bound: 186.4, margin: 87.44108107726098}  # N m
  linearised_lag joint2_motor: {value: 4956.372476812613, relation: ">", bound: 0, margin: 4956.372476812613}  # N m/rad
  input_bound joint3_motor: {value: 22.23643895467028, relation: "<=", bound: 89.4, margin: 67.16356104532973}  # N m
  linearised_lag joint3_motor: {value: 4334.387837851401, relation: ">", bound: 0, margin: 4334.387837851401}  # N m/rad
  input_bound joint4: {value: 3.972057761032839, relation: "<=", bound: 24.2, margin: 20.22794223896716}  # N m
  linearised_lag joint4: {value: 527.6962174657986, relation: ">", bound: 0, margin: 527.6962174657986}  # N m/rad
  input_bound joint5: {value: 5.563310129809214, relation: "<=", bound: 20.1, margin: 14.536689870190788}  # N m
  linearised_lag joint5: {value: 539.6652661616141, relation: ">", bound: 0, margin: 539.6652661616141}  # N m/rad
  input_bound joint6: {value: 2.4853973406547816, relation: "<=", bound: 21.3, margin: 18.81460265934522}  # N m
  linearised_lag joint6: {value: 94.07990106504425, relation: ">", bound: 0, margin: 94.07990106504425}  # N m/rad
  C2 reach: {value: 13.117329829696986, relation: ">", bound: 0.00040291451604594294, margin: 13.11692691518094}  # N m/rad
  C2 lift: {value: 13.117329829696988, relation: ">", bound: 0.0004118859635480684, margin: 13.11691794373344}  # N m/rad
  loop_stability reach: {value: 8.481587656650191e-07, relation: ">", bound: 1e-10, margin: 8.480587656650191e-07}  # 1
  loop_stability lift: {value: 1.1889149856836312e-06, relation: ">", bound: 1e-10, margin: 1.1888149856836312e-06}  # 1
  requirement overshoot in reach: {value: 35.450679346233, relation: "<=", bound: 40, margin: 4.549320653766998}  # %
  requirement steady_state_error in reach: {value: 0.0008216236239134717, relation: "<=", bound: 0.005, margin: 0.004178376376086528}  # rad
  requirement overshoot in lift: {value: 33.35446288716866, relation: "<=", bound: 40, margin: 6.645537112831342}  # %
  requirement steady_state_error in lift: {value: 0.0006617142064612186, relation: "<=", bound: 0.005, margin: 0.0043382857935387814}  # rad
cost:
  total: 49.16939152866641  # 1
  parts:
    - scenario: reach
      variant: nominal
      weight: 1
      cost: 22.230824953994386
      steady_state_error: {value: 0.0008216236239134716, term: 0.4108118119567358}  # rad
      overshoot: {value: 35.450679346233, term: 7.0901358692466}  # %
      settling_time: {value: 1.839, term: 0.1839}  # s
      iae: {value: 1.454597727279105, term: 14.54597727279105}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: lift
      variant: nominal
      weight: 1
      cost: 26.93856657467202
      steady_state_error: {value: 0.0006617142064612187, term: 0.33085710323060935}  # rad
      overshoot: {value: 33.35446288716866, term: 6.670892577433731}  # %
      settling_time: {value: 2.158, term: 0.2158}  # s
      iae: {value: 1.972101689400768, term: 19.72101689400768}  # rad s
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
  evaluations: 2311
  global_evaluations: 1199
  date: 2026-12-22  # UTC
