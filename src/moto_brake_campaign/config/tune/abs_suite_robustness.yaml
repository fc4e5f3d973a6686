# The tune run the shipped abs gains come from (docs/control.md, "Tuning on campaigns"):
#   moto-brake tune src/moto_brake_campaign/config/tune/abs_suite_robustness.yaml --out DIR --workers 2
# Each trial runs the suite (30 abs cases) and a 200-point Latin-hypercube subset of the
# robustness campaign (the full campaign has 400; the shipped file is then checked on all
# 400). Trial 0 is abs.yaml as it is. The S-SOSM gain ranges keep V above the (17) bound of
# the bounds the file carries (V_Max = 465 front / 435 rear N m/s, from the slowest band's
# alpha* = 0.1, which is not searched).
name: abs_suite_robustness
campaigns:
  suite: ../campaigns/suite.yaml
  robustness:
    spec: ../campaigns/robustness.yaml
    sampling: {n: 200}
    # lock: the must-show, lock-free in >= 99 % of the runs; rear lift > 50 ms: its
    # must-show has none (h +20 % lifts the rear), the tune is not to make it worse than
    # the abs.yaml it started from (17 of these 200 runs)
    allow: {lock_runs: 2, lift_runs: 17}
controller: abs
trials: 180                   # the run abs.yaml comes from (trial 177; see its head)
seed: 16
parameters:
  estimation.margin: [0.0, 0.05]
  estimation.prefill_rate: {range: [4000.0, 24000.0], log: true}
  estimation.dump_slip: [0.1, 0.3]
  estimation.search_start: [0.01, 0.08]
  estimation.search_rate: {range: [0.5, 4.0], log: true}
  estimation.track_rate: {range: [0.2, 3.0], log: true}
  estimation.restart_factor: [0.3, 0.9]
  estimation.lift_start: [0.6, 1.0]
  estimation.lift_rise: {range: [200.0, 5000.0], log: true}
  estimation.lift_margin: [0.0, 0.08]
  front.V[0]: {range: [2000.0, 15000.0], log: true}
  front.V[1]: {range: [1000.0, 10000.0], log: true}
  front.V[2]: {range: [600.0, 8000.0], log: true}
  front.V[3]: {range: [500.0, 4000.0], log: true}
  front.alpha_star[0]: [0.1, 0.6]
  front.alpha_star[1]: [0.1, 0.6]
  front.alpha_star[2]: [0.1, 0.6]
  rear.V[0]: {range: [3000.0, 20000.0], log: true}
  rear.V[1]: {range: [3000.0, 20000.0], log: true}
  rear.V[2]: {range: [1500.0, 15000.0], log: true}
  rear.V[3]: {range: [500.0, 4000.0], log: true}
objective:
  - {campaign: suite, metric: distance_ratio, stat: max, weight: 1.0}
  - {campaign: robustness, metric: distance_ratio, stat: p95, weight: 1.0}
  - {campaign: suite, metric: distance_ratio, stat: mean, weight: 0.5}
  - {campaign: suite, metric: J_s, stat: median, weight: 0.2}
