# Out-of-sample check of the shipped abs (docs/control.md, "Tuning on campaigns"): the
# robustness envelope of robustness.yaml, an independent Latin-hypercube sample five times
# its size, controller abs only. abs was selected on robustness.yaml's 400 points (its
# tune ran a 200-point sample of the same envelope and the pick had to have no pitch-over
# on the 400), so that campaign's abs row is partly in-sample; this one is not.
name: robustness_validation
description: The robustness envelope, 2000 fresh Latin-hypercube points, controller abs.
base: emergency_dry_asphalt
scenario:
  t_max: 90.0
timeout_s: 300
sampling: {method: lhs, n: 2000, seed: 1225}
factors:
  controller: [abs]
  road: [dry_asphalt, wet_asphalt, dry_cobblestone, wet_cobblestone, snow, ice]
  setpoint: [peak]
  vehicle.mass: {range: [-0.2, 0.2], mode: relative}
  vehicle.h: {range: [-0.2, 0.2], mode: relative}
  vehicle.J: {range: [-0.2, 0.2], mode: relative}
  vehicle.sigma: {range: [-0.2, 0.2], mode: relative}
  vehicle.actuator_bandwidth_hz: {range: [-0.3, 0.3], mode: relative}
  vehicle.actuator_delay_s: {range: [0.0, 0.005]}
  scenario.sensors.noise.w_f: {range: [0.0, 0.5]}
  scenario.sensors.noise.w_r: {range: [0.0, 0.5]}
  scenario.sensors.noise.v: {range: [0.0, 0.2]}
