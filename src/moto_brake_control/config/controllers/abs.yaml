# abs controller: the switched S-SOSM (FS-SOSM gains of fs_sosm.yaml, front V doubled below
# 18 m/s) with the
# vehicle speed from the rule-based Kalman filter and the `auto` slip set-point (the
# estimated friction peak minus a margin), moved online; the road is unknown to it.
# Method, sources and limits: docs/control.md, "Estimation and the auto set-point".
# prefill_rate, dump_slip, lift_start, lift_rise: from `moto-brake tune` on the suite (abs
# only), trial 0 of 6 (TPE, seed 2; ranges and command in docs/control.md, "Tuning on
# campaigns"): the best trial by the tune's objective with no rear-lift run; the other
# gains are the hand-set FS-SOSM ones.
/**:
  ros__parameters:
    controller: fs_sosm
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
    handback_margin: 0.1   # hold 0.9 x the recent mean below the cut-out (the mean sits at the road's limit: held, it locks on ice)
    handback_slip: 0.5     # and lower it (time constant handback_time, to half the torque handed back at most) while the slip exceeds 0.5
    release_rate: 4000.0
    setpoint_step: 0.005
    invalid_hold_time: 0.05
    v_min_design: 3.0
    v_max_design: 40.0
    differentiator: {L: 200.0, g0: 0.0, g1: 0.0}
    design_envelope:   # what (4)/(17)/(19) are checked over (bounds from the model): docs/control.md
      roads: dry_asphalt,wet_asphalt,dry_cobblestone,wet_cobblestone,snow,ice   # the road is unknown to abs
      slip_min: 0.0
      slip_max: 0.25
      slip_rate: [1.0]
      outer_slip_rate: 10.0
      setpoint_accel: 0.0
    estimation:
      setpoint_policy: auto
      margin: 0.01
      search_start: 0.02
      search_rate: 1.5
      confirm_slip: 0.01
      slip_cap: 0.45
      track_rate: 0.5
      restart_factor: 0.5
      prefill_rate: 9223.868711419324   # tuned (see the file's head)
      dump_slip: 0.18719898042840075   # tuned; deep-slip dump: slip beyond lambda* + dump_slip and growing: torque cut to 0.8 r Fz mu
      lift_guard: true
      lift_margin: 0.03
      lift_extra: 0.1
      lift_pitch: 0.12
      lift_gain: 20.0
      lift_start: 0.7064815579569728   # tuned; the front cap starts at this x the nominal bike's lift-limit front torque
      lift_rise: 886.1010094922658     # tuned; and rises at <= this N m/s while it binds
      accel_noise: 0.05
      wheel_noise: 0.05
      free_slip: 0.003
      forgetting: 0.9995
      relaxation_length: 0.2
      jump_threshold: 0.2
      jump_min: 0.04
      jump_hold: 0.005
/moto/slip_controller_front:
  ros__parameters:
    T_max: 2500.0
    V: [6000.0, 3430.0, 2000.0, 1000.0]   # fs_sosm: 1000, 490 below 18 m/s (too slow to recover a wheel past the peak after a mu drop)
    alpha_star: [0.3, 0.21, 0.2, 0.1]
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
    V: [12000.0, 12000.0, 8400.0, 590.0]
    alpha_star: [0.45, 0.45, 0.28, 0.1]
    outer:
      G11: 0.00934375
      G21: 0.12458333333333331
      F1: [6288.867, 0.0, 1615.201]
      nu: 1.0
      eta: 1.0
      pi: 1.2
