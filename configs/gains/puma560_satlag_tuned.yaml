# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/puma560_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/puma560_satlag.yaml
plant: {file: ../robots/puma560.yaml, actuator_limit: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # actuator limits in N m
target: [0.5, -0.4983297695575401, 0.500023704179428, 0.5, 0.5, 0.5]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [453.52565357500754, 685.9777340326119, 233.97000681034473, 40.550717093453756, 38.39990886746084, 24.4051751257837]  # N m/rad
  T: [0.07655425889709466, 0.11054791101070342, 0.20652908816213528, 0.030009001347576492, 0.029187292280022294, 0.015390202289676556]  # s
  alpha: [1.0652317760730603, 1.0745912251502894, 1.0442772774229236, 1.0764455792875989, 1.0908173601535092, 1.0697893397908347]  # 1, > 1
  alpha_1: [0.1735092916224183, 0.15106301375538614, 0.255585602508703, 0.2602997717850074, 0.3761049035653033, 0.2143283060203257]  # 1
  alpha_2: [0.6808533336628327, 0.6925089143241059, 0.5156008111650949, 0.8266128109719911, 0.4294272190808012, 0.5394346883833895]  # 1
  beta_1: [15.533075280394348, 10.841090219128587, 12.733289068706718, 12.89615543003121, 10.632197478767031, 10.171484664684927]  # 1/rad
  beta_2: [8.736636705504285, 10.30493735849426, 10.911863068339672, 11.275836863523336, 8.95332901178708, 10.752651862100548]  # 1/rad
derived:
  K_P: [453.52565357500754, 685.9777340326119, 233.97000681034473, 40.550717093453756, 38.39990886746084, 24.4051751257837]  # N m/rad, (29)
  K_I: [27.772626147573856, 47.61617107021851, 9.920310557508602, 2.8797768492747826, 3.1970323180292506, 1.592108835035839]  # N m/rad
  R_c: [0.44153952115419204, 0.1767875592811414, 0.46738812725704715, 10.749729656066219, 9.824424632930551, 38.14913133693772]  # rad/(N m s)
  linearised:
    K: [1222.3119047823934, 1123.4173392721082, 761.4426027021742, 136.1233362739418, 153.55438530288836, 53.204186666696074]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.011856426250310713, 0.011611417243408868, 0.03552417385055022, 0.0027823219091767616, 0.007617915833193987, 0.002345809810724818]  # s
    alpha: [1.1562768223124822, 1.4336326215408481, 1.079097210057167, 1.245619304512218, 1.0870150713839797, 1.2100277789798881]  # 1
  input_bound: [97.59999998154105, 136.60048680416497, 64.91428533004839, 12.935802841495503, 15.815286719155543, 6.089558576138609]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  C1: {value: 0.18696579168514568, relation: ">", bound: 0, margin: 0.18696579168514568}  # N m s/rad
  input_bound joint1_motor: {value: 97.59999998154105, relation: "<=", bound: 97.6, margin: 1.8458948147781484e-08}  # N m
  linearised_lag joint1_motor: {value: 1057.110097855153, relation: ">", bound: 0, margin: 1057.110097855153}  # N m/rad
  input_bound joint2_motor: {value: 174.03008994947137, relation: "<=", bound: 186.4, margin: 12.369910050528631}  # N m
  linearised_lag joint2_motor: {value: 783.6159155367677, relation: ">", bound: 0, margin: 783.6159155367677}  # N m/rad
  input_bound joint3_motor: {value: 66.0548363013903, relation: "<=", bound: 89.4, margin: 23.34516369860971}  # N m
  linearised_lag joint3_motor: {value: 705.6292941966142, relation: ">", bound: 0, margin: 705.6292941966142}  # N m/rad
  input_bound joint4: {value: 12.937050380173478, relation: "<=", bound: 24.2, margin: 11.262949619826522}  # N m
  linearised_lag joint4: {value: 109.2816527335753, relation: ">", bound: 0, margin: 109.2816527335753}  # N m/rad
  input_bound joint5: {value: 15.838754392116087, relation: "<=", bound: 20.1, margin: 4.2612456078839145}  # N m
  linearised_lag joint5: {value: 141.2624252830129, relation: ">", bound: 0, margin: 141.2624252830129}  # N m/rad
  input_bound joint6: {value: 6.089558576138609, relation: "<=", bound: 21.3, margin: 15.210441423861392}  # N m
  linearised_lag joint6: {value: 43.96939276183376, relation: ">", bound: 0, margin: 43.96939276183376}  # N m/rad
  C2 reach: {value: 7.677469840447264, relation: ">", bound: 0.00022378804246110117, margin: 7.677246052404803}  # N m/rad
  C2 lift: {value: 7.677469840447265, relation: ">", bound: 0.00023275948995688312, margin: 7.677237080957308}  # N m/rad
cost:
  total: 56.38240974356997  # 1
  parts:
    - scenario: reach
      variant: nominal
      weight: 1
      cost: 27.52716595817619
      steady_state_error: {value: 0.003388299322971267, term: 1.6941496614856335}  # rad
      overshoot: {value: 71.88563433122735, term: 14.37712686624547}  # %
      settling_time: {value: 1.8940000000000001, term: 0.1894}  # s
      iae: {value: 1.126648943044509, term: 11.26648943044509}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 0, term: 0}  # N m/s
    - scenario: lift
      variant: nominal
      weight: 1
      cost: 28.85524378539378
      steady_state_error: {value: 0.0017718948058580441, term: 0.8859474029290221}  # rad
      overshoot: {value: 69.73387060596602, term: 13.946774121193204}  # %
      settling_time: {value: 2.048, term: 0.2048}  # s
      iae: {value: 1.3817722261271557, term: 13.817722261271555}  # rad s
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
