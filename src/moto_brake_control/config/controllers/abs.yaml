# abs controller: the switched S-SOSM (fs_sosm law, (17)) with the vehicle speed from the
# rule-based Kalman filter and the `auto` slip set-point (the estimated friction peak minus
# a margin), moved online; the road is unknown to it.
# Method, sources and limits: docs/control.md, "Estimation and the auto set-point".
# The values marked "tuned" (front/rear V per band, front alpha* in bands 0-2, margin,
# prefill_rate, dump_slip, search_start, search_rate, track_rate, restart_factor,
# lift_start, lift_rise, lift_margin) are trial 177 of `moto-brake tune
# src/moto_brake_campaign/config/tune/abs_suite_robustness.yaml` (multivariate TPE, seed
# 16, 180 trials; each trial the suite and a 200-point subset of the robustness campaign;
# docs/control.md, "Tuning on campaigns"): of the twelve best feasible trials by the tune's
# objective, the best one with no pitch-over run on all 400 robustness points (trial 163,
# the tune's best, has 2 there). The other parameters are the hand-set ones.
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
      margin: 0.007886704055621765   # tuned
      search_start: 0.05476847590826046   # tuned
      search_rate: 0.8559317205490949   # tuned
      confirm_slip: 0.01
      search_window: 0.0   # the search's evidence test off: it ends dry cobblestone's early searches, but on the campaigns none of its variants passed (docs/control.md, Limits): alone it locked rears on dry asphalt; with prefill_fit_end one more rear-lift run and more missed rear jumps in the suite; with search_hold too a lock in the suite
      prefill_fit_end: true   # inert while search_window is 0 (the fit's end is the search's end); with it, the pre-fill ends at the fit's end test
      search_min_front: 0.2  # the front's search runs past the first application's transient (setpoint_policy)
      search_hold: false      # with search_window: the ramp waits while the slip runs ahead of lambda* (snow); off: it cost the suite a lock event
      slip_cap: 0.45
      track_rate: 0.22637409470260533   # tuned
      restart_factor: 0.8016991465392007   # tuned
      prefill_rate: 20596.444247510226   # tuned (see the file's head)
      dump_slip: 0.14824447380886213   # tuned; deep-slip dump: slip beyond lambda* + dump_slip and growing: torque cut to 0.8 r Fz mu
      lift_guard: true
      lift_margin: 0.013288291646795156   # tuned
      lift_extra: 0.1
      lift_pitch: 0.12
      lift_gain: 20.0
      lift_start: 0.6386151219831797   # tuned; the front cap starts at this x the nominal bike's lift-limit front torque
      lift_rise: 947.197315487532     # tuned; and rises at <= this N m/s while it binds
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
    V: [5619.804473441145, 1969.6640750854197, 1306.2192793155727, 1845.705928221822]   # tuned
    alpha_star: [0.29749397950155826, 0.5196330156429547, 0.19822506903048503, 0.1]   # tuned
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
    V: [6007.319802480261, 12011.78551730332, 7570.608717858206, 678.7017905977493]   # tuned
    alpha_star: [0.45, 0.45, 0.28, 0.1]
    outer:
      G11: 0.00934375
      G21: 0.12458333333333331
      F1: [6288.867, 0.0, 1615.201]
      nu: 1.0
      eta: 1.0
      pi: 1.2
