# pbtune gain file: saturated_lag tuned by pbtune 0.1.0 from configs/tune/pelican_satlag.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/pelican_satlag.yaml
plant: {file: ../robots/pelican_2dof.yaml, actuator_limit: [150, 15]}  # actuator limits in N m
target: [0.8, 0.6]  # rad, q_a* for verify
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: saturated_lag
  gravity_compensation: true  # u = u* + law, u* = grad_{q_a} V(q*) in N m
  K: [72.38412500861473, 9.717887520973227]  # N m/rad
  T: [0.018750288451442224, 0.4987722037755811]  # s
  alpha: [1.0187802819929117, 1.008629179105133]  # 1, > 1
  alpha_1: [0.25217778467952484, 0.46297989391408884]  # 1
  alpha_2: [0.32835945291884616, 0.031159124283303852]  # 1
  beta_1: [48.4138422638484, 30.975376284499653]  # 1/rad
  beta_2: [0.5345941046903473, 0.2279009747066575]  # 1/rad
derived:
  K_P: [72.38412500861473, 9.717887520973227]  # N m/rad, (29)
  K_I: [1.3343350902048725, 0.0831399623163922]  # N m/rad
  R_c: [39.232556490210975, 23.908724419185486]  # rad/(N m s)
  linearised:
    K: [883.7302173595718, 139.36399585022158]  # N m/rad, (34): K_P alpha_1 beta_1
    T: [0.10879267936743238, 70.8435808007473]  # s
    alpha: [1.0002651148247612, 1.0000042363564936]  # 1
  input_bound: [18.691809830868348, 4.501777101947958]  # N m, (32): K_P alpha_1 + K_I alpha_2
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  corollary1 shoulder: {value: 39.232556490210975, relation: ">=", bound: 0.5641025641025642, margin: 38.66845392610841}  # rad/(N m s)
  corollary1 elbow: {value: 23.908724419185486, relation: ">=", bound: 6.2857142857142865, margin: 17.623010133471197}  # rad/(N m s)
  input_bound shoulder: {value: 30.25251998249461, relation: "<=", bound: 150, margin: 119.74748001750538}  # N m
  linearised_lag shoulder: {value: 883.4959894751449, relation: ">", bound: 0, margin: 883.4959894751449}  # N m/rad
  input_bound elbow: {value: 4.954676912307075, relation: "<=", bound: 15, margin: 10.045323087692925}  # N m
  linearised_lag elbow: {value: 139.3634054571539, relation: ">", bound: 0, margin: 139.3634054571539}  # N m/rad
  C2 up: {value: 0.0005903905679679348, relation: ">", bound: 1.8016287385745946e-05, margin: 0.0005723742805821888}  # N m/rad
  C2 out: {value: 0.0005903905737810962, relation: ">", bound: 1.2222512989260548e-05, margin: 0.0005781680607918356}  # N m/rad
  loop_stability up: {value: 1.4115505295841935e-05, relation: ">", bound: 1e-10, margin: 1.4115405295841934e-05}  # 1
  loop_stability out: {value: 1.411550515673099e-05, relation: ">", bound: 1e-10, margin: 1.411540515673099e-05}  # 1
cost:
  total: 17.02631286405479  # 1
  parts:
    - scenario: up
      variant: nominal
      weight: 1
      cost: 5.6702603045289806
      steady_state_error: {value: 0.0006672744736450088, term: 0.3336372368225044}  # rad
      overshoot: {value: 17.659594162450663, term: 3.5319188324901325}  # %
      settling_time: {value: 0.467, term: 0.046700000000000005}  # s
      iae: {value: 0.17580042344184493, term: 1.7580042344184492}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 7.978949778664202e-09, term: 7.978949778664202e-10}  # N m/s
    - scenario: up
      variant: sticky
      weight: 0.5
      cost: 2.4353653058968288
      steady_state_error: {value: 0.000807211040989908, term: 0.403605520494954}  # rad
      overshoot: {value: 13.069023902272047, term: 2.6138047804544096}  # %
      settling_time: {value: 0.456, term: 0.0456}  # s
      iae: {value: 0.1807720310444177, term: 1.8077203104441768}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 4.001174835899235e-09, term: 4.0011748358992354e-10}  # N m/s
    - scenario: out
      variant: nominal
      weight: 1
      cost: 6.061332375352738
      steady_state_error: {value: 0.0002692213233692631, term: 0.13461066168463154}  # rad
      overshoot: {value: 12.784827050659457, term: 2.5569654101318915}  # %
      settling_time: {value: 0.552, term: 0.055200000000000006}  # s
      iae: {value: 0.331455630320756, term: 3.3145563032075596}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 3.286551919501335e-09, term: 3.286551919501335e-10}  # N m/s
    - scenario: out
      variant: sticky
      weight: 0.5
      cost: 2.8593548782762417
      steady_state_error: {value: 0.000930434887252739, term: 0.46521744362636946}  # rad
      overshoot: {value: 8.334285058995583, term: 1.6668570117991166}  # %
      settling_time: {value: 0.532, term: 0.053200000000000004}  # s
      iae: {value: 0.35334353000501556, term: 3.5334353000501553}  # rad s
      saturation: {value: 0, term: 0}  # 1
      input_variation: {value: 1.0768418379214495e-08, term: 1.0768418379214495e-09}  # N m/s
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
