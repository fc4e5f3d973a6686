# sosm controller, ROS 2 parameters file: shared under /**, each wheel's under its node.
# Bounds G1/G2/F: computed from the model over design_envelope (`moto-brake design-gains`).
# Region index 0 = fastest speed band (v > speed_bands[-1]). See docs/control.md.
/**:
  ros__parameters:
    controller: sosm
    dt: 0.001
    partition: speed
    speed_bands: [10.0, 18.0, 25.0]
    speed_band_hysteresis: 0.0
    boxes_z1: [0.0]
    boxes_z2: [0.0]
    outer_box_z1: 0.0
    outer_box_z2: 0.0
    cutout_speed: 3.0
    cutout_hysteresis: 1.0
    cutout_mode: hold
    release_rate: 4000.0
    setpoint_step: 0.005
    invalid_hold_time: 0.05
    v_min_design: 3.0
    v_max_design: 40.0
    differentiator: {L: 200.0, g0: 0.0, g1: 0.0}
    design_envelope:   # what (4)/(17)/(19) are checked over (bounds from the model): docs/control.md
      roads: dry_asphalt
      slip_min: 0.0
      slip_max: 0.25
      slip_rate: [1.0]
      outer_slip_rate: 10.0
      setpoint_accel: 0.0
/moto/slip_controller_front:
  ros__parameters:
    T_max: 2500.0
    V: [6000.0]
    alpha_star: [0.3]
    outer:
      G11: 0.012249999999999999
      G21: 0.16333333333333333
      F1: [5942.441, 0.0, 2551.332]
      nu: 1.0
      eta: 1.0
      pi: 1.2
/moto/slip_controller_rear:
  ros__parameters:
    T_max: 1200.0
    V: [12000.0]
    alpha_star: [0.45]
    outer:
      G11: 0.00934375
      G21: 0.12458333333333331
      F1: [6288.867, 0.0, 1615.201]
      nu: 1.0
      eta: 1.0
      pi: 1.2
