# A one-campaign tune of four abs estimation parameters on the suite alone (the form
# `campaign:` + objective weights). The shipped abs comes from abs_suite_robustness.yaml.
#   moto-brake tune src/moto_brake_campaign/config/tune/abs_suite.yaml --out DIR --workers 2
# The suite's controller factor is replaced by each trial's file: 30 cases per trial.
name: abs_suite
campaign: ../campaigns/suite.yaml
controller: abs
trials: 6
seed: 2
parameters:
  estimation.dump_slip: [0.1, 0.3]
  estimation.lift_start: [0.7, 0.95]
  estimation.lift_rise: {range: [200.0, 3000.0], log: true}
  estimation.prefill_rate: [4000.0, 16000.0]
objective: {distance_ratio: 1.0, J_s: 0.2}
