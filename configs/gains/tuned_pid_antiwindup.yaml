# pbtune gain file: pid tuned by pbtune 0.1.0 from configs/tune/quanser_2dsfj_pid_antiwindup.yaml
# Units: SI. Each number's unit is in the comment beside it; cost terms are dimensionless (value / scale).
description: tuned by pbtune tune configs/tune/quanser_2dsfj_pid_antiwindup.yaml
plant: {file: ../plants/quanser_2dsfj.yaml, actuator_limit: [0.5, 0.35]}  # actuator limits in N m
target: [1, -1]  # rad, q_a* for verify
expected_failures:  # checks this file is known to fail, and why (pbtune verify)
  input_regime: "tuned with the clamp in the loop: the PID commands up to 9x the limits at the step and saturates (anti-windup acts)"
sample_rate: 1000  # Hz, the controller rate the gains were tuned at
controller:
  type: pid
  G_P: [4.243004564784282, 3.1854730559820656]  # N m/rad
  G_D: [0.5044180134104673, 0.07996262167648449]  # N m s/rad
  G_I: [4.520677878307113, 5.07862868787563]  # N m/(rad s)
  derivative_cutoff: [457.3223192685804, 25.44963628807486]  # rad/s
  anti_windup: back_calculation
margins:  # every constraint of the search: value, relation, bound, margin (positive holds), unit; corollary1 includes the spec's margin 0.1
  {}
cost:
  total: 3.559692704426237  # 1
  parts:
    - scenario: step
      variant: nominal
      weight: 1
      cost: 1.763786961823065
      steady_state_error: {value: 0.00045880104915250786, term: 0.04588010491525078}  # rad
      overshoot: {value: 0.10402054294404994, term: 0.02080410858880999}  # %
      settling_time: {value: 2.124, term: 0.042480000000000004}  # s
      iae: {value: 1.6544735043466963, term: 1.6544735043466963}  # rad s
      saturation: {value: 0.1024897510248975, term: 0}  # 1
      input_variation: {value: 0.0014924397230818807, term: 0.00014924397230818809}  # N m/s
    - scenario: clamp
      variant: nominal
      weight: 1
      cost: 1.795905742603172
      steady_state_error: {value: 0.00046452482010862973, term: 0.046452482010862974}  # rad
      overshoot: {value: 0.09949161705631315, term: 0.01989832341126263}  # %
      settling_time: {value: 2.319, term: 0.04638}  # s
      iae: {value: 1.6830256932087382, term: 1.6830256932087382}  # rad s
      saturation: {value: 0.24447962669777518, term: 0}  # 1
      input_variation: {value: 0.0014924397230819087, term: 0.00014924397230819088}  # N m/s
provenance:
  pbtune_version: 0.1.0
  spec: configs/tune/quanser_2dsfj_pid_antiwindup.yaml
  spec_sha256: 862787b4284dac714d1897a38b30eb13ef6f74c37546177c9ad4e666314b4d70
  plant_file: configs/plants/quanser_2dsfj.yaml
  plant_sha256: 42c7bdbcadcd6b95996ff0ef733568ddd3206ad83a1a429029a7b0922032a734
  seed: 1
  algorithm: NLopt 2.7.1 GN_ISRES + LN_COBYLA
  evaluations: 1953
  global_evaluations: 999
  date: 2026-12-15  # UTC
