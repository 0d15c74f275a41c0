# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/puma560_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/puma560_satlag.yaml
plant: {file: ../robots/puma560.yaml, actuator_limit: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # actuator limits in N m
target: [0.5, -0.4983297695575401, 0.500023704179428, 0.5, 0.5, 0.5]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [419.33249732754655, 695.3367441576902, 268.4747279693253, 35.03371529695986, 45.08350930366196, 25.65017274053009]  # N m/rad
  T: [0.11051770569177806, 0.11608608514363626, 0.19032526131555588, 0.030676732692223638, 0.028865815593783584, 0.013941279204309908]  # s
  alpha: [1.0640513658395077, 1.078498948075449, 1.048651997875525, 1.0957082874557307, 1.1017110153477223, 1.0709747552727764]  # 1, > 1
  alpha_1: [0.17347270427354314, 0.16200340774531422, 0.24031694992988573, 0.3089900726104187, 0.28090369804174126, 0.20505183338050328]  # 1
  alpha_2: [0.8066785071855185, 0.5789775052716924, 0.5561534832599823, 0.6253920837114364, 0.4406126317691354, 0.5371904542040217]  # 1
  beta_1: [18.54425089144508, 10.578892420761058, 13.34444773760668, 12.184382843357836, 9.926116768263824, 10.177916238796339]  # 1/rad
  beta_2: [8.628092511889784, 9.052161886188284, 10.552430979466022, 12.19050349919595, 8.309868014168137, 10.63565182707615]  # 1/rad
derived:
  K_P: [419.33249732754655, 695.3367441576902, 268.4747279693253, 35.03371529695986, 45.08350930366196, 25.65017274053009]  # N m/rad, (29)
  K_I: [25.24203253433181, 50.61034419364847, 12.455830839265927, 3.0601364730657235, 4.162152726835241, 1.699867082767866]  # N m/rad
  R_c: [0.3368846506040275, 0.15781955622580632, 0.40225316986190485, 9.721989693169538, 7.554930320815704, 39.400631001124914]  # rad/(N m s)
  linearised:
    K: [1348.9596637649618, 1191.679670257309, 860.9707940090889, 131.89680003023068, 125.70557839698454, 53.53192037860535]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.014695324054103646, 0.01857117636956877, 0.03112053046512255, 0.0036290486187925395, 0.007632645056273257, 0.0021391858237537445]  # s
    alpha: [1.1497409710540578, 1.2863124525863565, 1.0927822957445485, 1.2148907877686872, 1.1379557858476161, 1.2216335422820153]  # 1
  input_bound: [93.10494742431088, 141.9491729062578, 71.44638146699889, 12.738855358752303, 14.498021550893851, 6.172767317250838]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  C1: {value: 0.18788166539341478, relation: ">", bound: 0, margin: 0.18788166539341478}  # N m s/rad
  input_bound joint1_motor: {value: 93.10494742431088, relation: "<=", bound: 97.6, margin: 4.495052575689115}  # N m
  linearised_lag joint1_motor: {value: 1173.2726742165798, relation: ">", bound: 0, margin: 1173.2726742165798}  # N m/rad
  input_bound joint2_motor: {value: 179.3787760515642, relation: "<=", bound: 186.4, margin: 7.021223948435818}  # N m
  linearised_lag joint2_motor: {value: 926.4309521852394, relation: ">", bound: 0, margin: 926.4309521852394}  # N m/rad
  input_bound joint3_motor: {value: 72.5869324383408, relation: "<=", bound: 89.4, margin: 16.81306756165921}  # N m
  linearised_lag joint3_motor: {value: 787.8703721334368, relation: ">", bound: 0, margin: 787.8703721334368}  # N m/rad
  input_bound joint4: {value: 12.740102897430278, relation: "<=", bound: 24.2, margin: 11.459897102569721}  # N m
  linearised_lag joint4: {value: 108.56679576316252, relation: ">", bound: 0, margin: 108.56679576316252}  # N m/rad
  input_bound joint5: {value: 14.521489223854395, relation: "<=", bound: 20.1, margin: 5.578510776145606}  # N m
  linearised_lag joint5: {value: 110.46613582034003, relation: ">", bound: 0, margin: 110.46613582034003}  # N m/rad
  input_bound joint6: {value: 6.172767317250838, relation: "<=", bound: 21.3, margin: 15.127232682749163}  # N m
  linearised_lag joint6: {value: 43.81994970325353, relation: ">", bound: 0, margin: 43.81994970325353}  # N m/rad
  C2 reach: {value: 8.004451989493667, relation: ">", bound: 0.0002244023213657066, margin: 8.004227587172302}  # N m/rad
  C2 lift: {value: 8.004451989493678, relation: ">", bound: 0.0002333737688678321, margin: 8.00421861572481}  # N m/rad
cost:
  total: 56.91606846749316  # 1
  parts:
    - scenario: reach
      variant: nominal
      weight: 1
      cost: 27.190211008464146
      steady_state_error: {value: 0.002226964752416567, term: 1.1134823762082835}  # rad
      overshoot: {value: 71.93533245152189, term: 14.387066490304377}  # %
      settling_time: {value: 1.961, term: 0.19610000000000002}  # s
      iae: {value: 1.1493562141951488, term: 11.493562141951488}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: lift
      variant: nominal
      weight: 1
      cost: 29.725857459029015
      steady_state_error: {value: 0.001775752297087721, term: 0.8878761485438604}  # rad
      overshoot: {value: 71.58039119439255, term: 14.316078238878509}  # %
      settling_time: {value: 2.043, term: 0.20430000000000004}  # s
      iae: {value: 1.4317603071606648, term: 14.317603071606648}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/puma560_satlag.yaml
  spec_sha256: 8bfa784b9cafac706ee737c36674af9ae3e6ee86abc57c95527b63f59134035d
  plant_file: configs/robots/puma560.yaml
  plant_sha256: b71476d6ac6626637d07f2af75d59ea18e0e208760d30060d441301c3f15758a
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 4000
  global_evaluations: 1199
  date: 2026-12-15  # UTC
