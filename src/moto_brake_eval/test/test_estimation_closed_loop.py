"""The estimators (speed, friction, auto set-point) on the simulator's roads and in closed loop."""

import math

import pytest
from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_control.friction_estimator import FrictionEstimator, burckhardt
from moto_brake_control.speed_estimator import SpeedEstimator
from moto_brake_sim.params import load_roads, load_vehicle

DT = 1e-3
VEH = load_vehicle()
ROADS = load_roads()


def test_speed_estimate_dead_reckons_through_slipping_wheels():
    """8 m/s^2 stop from 30 m/s, both wheels at 10-15 % slip after 50 ms, noisy IMU:
    the wheels never roll freely, so the estimate is the integrated acceleration."""
    import random
    rng = random.Random(3)
    est = SpeedEstimator(EstimationConfig(), VEH.r_f, VEH.r_r, DT, VEH.g)
    worst = 0.0
    for k in range(3000):
        t = k * DT
        v = 30.0 - 8.0 * t
        slip = min(1.0, t / 0.05) * 0.1
        w_f = v * (1 - slip) / VEH.r_f
        w_r = v * (1 - 1.5 * slip) / VEH.r_r
        ax = (-8.0 if k else 0.0) + rng.gauss(0.0, 0.05)
        out = est.step(w_f, w_r, True, True, ax, 0.0, True)
        if v > 3.0:
            worst = max(worst, abs(out.v - v) / v)
    # free-rolling updates while slip < free_slip bias the start by at most that much
    assert worst < 0.005


def synthetic_sweep(est, road, lam_of_t, n, a=-6.0, v0=30.0):
    """Feed `est` the signals of a wheel whose slip follows lam_of_t on `road`, with
    the torque commands that make the wheel equation and the actuator model hold."""
    r, J = est.r, est.J
    Fz = est.load(a)
    T = 0.0
    w_prev = v0 * (1 - lam_of_t(0.0)) / r
    est.step(w_prev, v0, a, True, 0.0)
    T_cmd = 0.0
    out = None
    for k in range(1, n):
        t = k * DT
        v, vp = v0 + a * t, v0 + a * (t - DT)
        w = v * (1 - lam_of_t(t)) / r
        vm, wm = 0.5 * (v + vp), 0.5 * (w + w_prev)
        lam = (vm - wm * r) / vm
        T_avg = r * Fz * burckhardt(lam, road.theta1, road.theta2, road.theta3) \
            - J * (w - w_prev) / DT
        # the command of sample k-1 whose first-order response has mean T_avg
        T_cmd = (T_avg - T * est.kavg) / (1.0 - est.kavg)
        T = T_cmd + (T - T_cmd) * est.e1
        out = est.step(w, v, a, True, T_cmd)
        w_prev = w
    return out


# a grid of 64 theta2 values (ratio 1.075) with the exact curve not on it: the chosen
# neighbour fits (t1, t3) to the swept data and its peak lands within 0.02 of the true
# one; on the flat cobblestone peak the same fit error moves the peak further, but its
# mu at the target stays within the 1 % margin plus 1 % (what the set-point costs)
@pytest.mark.parametrize("name", ["dry_asphalt", "wet_asphalt", "dry_cobblestone",
                                  "wet_cobblestone", "snow", "ice"])
def test_peak_slip_of_each_road(name):
    road = ROADS[name]
    cfg = EstimationConfig(relaxation_length=0.0)
    est = FrictionEstimator(cfg, "front", VEH, DT)
    top = min(0.45, 1.5 * road.peak_slip) if road.peak_slip < 1 else 0.1
    out = synthetic_sweep(est, road, lambda t: min(t / 0.8, 1.0) * top, 1000)
    mu_peak = road.peak_mu if road.peak_slip < 1 else road.theta1
    if road.peak_slip < 1 and name != "dry_cobblestone":
        assert out.peak_slip == pytest.approx(road.peak_slip, abs=0.02)
    assert road.mu(out.target_slip) >= (1 - cfg.margin - 0.01) * mu_peak
    assert out.target_slip <= (road.peak_slip if road.peak_slip < 1 else 1.0) + 1e-9


def test_mu_jump_detected_quickly():
    dry, wet = ROADS["dry_asphalt"], ROADS["wet_asphalt"]
    est = FrictionEstimator(EstimationConfig(relaxation_length=0.0), "front", VEH, DT)
    def lam(t):
        return min(t / 0.5, 1.0) * 0.12

    synthetic_sweep(est, dry, lam, 800)
    # continue on the wet road at the same slip, armed: count samples to the jump
    r, J, a, v0 = est.r, est.J, -6.0, 30.0
    Fz = est.load(a)
    T = est.T
    w_prev = est.w_prev
    for k in range(800, 1000):
        t = k * DT
        v, vp = v0 + a * t, v0 + a * (t - DT)
        w = v * (1 - 0.12) / r
        lm = (0.5 * (v + vp) - 0.5 * (w + w_prev) * r) / (0.5 * (v + vp))
        T_avg = r * Fz * wet.mu(lm) - J * (w - w_prev) / DT
        T_cmd = (T_avg - T * est.kavg) / (1.0 - est.kavg)
        T = T_cmd + (T - T_cmd) * est.e1
        out = est.step(w, v, a, True, T_cmd, armed=True)
        w_prev = w
        if out.jump:
            break
    assert out.jump and out.residual < 0.0
    assert (k - 800) * DT <= 0.1


def test_abs_emergency_stop_no_lock_above_cutout():
    import numpy as np
    from moto_brake_eval.closed_loop import run_offline
    from moto_brake_eval.metrics import evaluate
    rec = run_offline("emergency_wet_asphalt", "abs")
    fig = evaluate(rec)
    assert rec.stopped
    assert fig["lock_time_front_s"] == 0.0 and fig["lock_time_rear_s"] == 0.0
    above = rec.v > rec.cutout_speed
    err = (rec.v_hat[above] - rec.v[above]) / rec.v[above]
    assert float(np.sqrt(np.mean(err ** 2))) < 0.02
    # the auto set-point ended near the road's peak, on its stable side
    peak = ROADS["wet_asphalt"].peak_slip
    assert 0.5 * peak < rec.setpoint_f[above][-1] <= peak + 0.01


def test_estimation_block_round_trip_and_refusal():
    from moto_brake_control.config import (
        config_from_parameters,
        load_controller_config,
        to_parameters,
        validate_controller_config,
    )
    from moto_brake_control.errors import ControllerConfigError
    cfg = load_controller_config("abs")
    assert cfg.controller == "fs_sosm" and cfg.estimation.setpoint_policy == "auto"
    flat = to_parameters(cfg)
    assert flat["estimation.margin"] == cfg.estimation.margin
    assert config_from_parameters(flat) == cfg
    with pytest.raises(ControllerConfigError, match="estimation.marginn: unknown"):
        config_from_parameters({"estimation.marginn": 0.1})
    bad = cfg.replace(estimation=cfg.estimation.replace(setpoint_policy="peak"))
    assert any("setpoint_policy" in r for r in validate_controller_config(bad))


def test_scenario_auto_setpoint_and_speed_source(tmp_path):
    from moto_brake_sim.errors import ConfigError
    from moto_brake_sim.scenario import load_scenario
    s = load_scenario("emergency_wet_asphalt")
    assert s.setpoint_auto and s.speed_source == "estimated"
    assert s.setpoint_f(0.0) == ROADS["wet_asphalt"].peak_slip   # the baselines' answer
    assert load_scenario("emergency_ice").setpoint_f(0.0) == 0.05
    assert load_scenario("paper_steps").speed_source == "measured"
    p = tmp_path / "s.yaml"
    p.write_text("v0: 20.0\nroad: ice\nsetpoint: auto\n")
    # ice has no friction peak: the baselines get the slip where mu reaches 99 % of its limit
    assert load_scenario(p).setpoint_f(0.0) == ROADS["ice"].setpoint_slip
    p.write_text("v0: 20.0\nroad: snow\nsetpoint: 0.05\nspeed_source: gps\n")
    with pytest.raises(ConfigError, match="speed_source"):
        load_scenario(p)


def test_rls_bank_matches_the_two_parameter_rls_algebra():
    import numpy as np
    from moto_brake_control.rls_bank import bank_update
    rng = np.random.default_rng(0)
    n = 5
    t2 = np.geomspace(5.0, 100.0, n)
    phi1, th1, th3 = rng.random(n), rng.random(n), rng.random(n)
    P11, P22 = 1.0 + rng.random(n), 1.0 + rng.random(n)
    P12, cost = 0.1 * rng.random(n), rng.random(n)
    lam, c, phi2, y, rho = 0.1, 0.8, -0.09, 0.9, 0.99
    ref = [a.copy() for a in (phi1, th1, th3, P11, P12, P22, cost)]
    bank = np.array([t2, phi1, th1, th3, P11, P12, P22, cost])  # rows B_T2 ... B_COST
    best, e_best = bank_update(bank, lam, c, phi2, y, rho, 1e9, 2)
    phi1, th1, th3, P11, P12, P22, cost = bank[1:]
    p1 = c * ref[0] + (1 - c) * (1 - np.exp(-t2 * lam))
    for i in range(n):
        P = np.array([[ref[3][i], ref[4][i]], [ref[4][i], ref[5][i]]])
        x = np.array([p1[i], phi2])
        e = y - np.array([ref[1][i], ref[2][i]]) @ x
        k = P @ x / (rho + x @ P @ x)
        Pn = (P - np.outer(k, x @ P)) / rho
        np.testing.assert_allclose([th1[i], th3[i]], np.array([ref[1][i], ref[2][i]]) + k * e)
        np.testing.assert_allclose([P11[i], P12[i], P22[i]], [Pn[0, 0], Pn[0, 1], Pn[1, 1]])
        assert cost[i] == pytest.approx(rho * ref[6][i] + e * e)
        if i == 2:
            assert e_best == pytest.approx(e)
    assert best == int(np.argmin(cost))


def test_jump_detected_within_100ms_in_the_jump_scenario():
    from moto_brake_eval.closed_loop import run_offline
    from moto_brake_eval.estimation_metrics import jump_delays, speed_error_rms
    from moto_brake_sim.scenario import load_scenario
    sc = load_scenario("jump_dry_to_wet")
    rec = run_offline(sc, "abs")
    delays = jump_delays(rec, sc.road_profile, VEH)
    assert delays["front"] is not None and delays["front"] <= 0.1
    assert speed_error_rms(rec) < 0.02


@pytest.mark.parametrize("scenario", ["emergency_dry_asphalt", "jump_wet_to_dry"])
@pytest.mark.parametrize("controller", ["gs_sosm", "abs"])
def test_noisy_wheel_sensors_do_not_drive_the_speed_estimate_up(scenario, controller):
    """Tone rings of 96 teeth counted over 4 ms (+-16 rad/s of quantisation, ~5 m/s at the
    rim) plus Gaussian noise, one rear dropout: a reading is taken only beyond its own
    noise (estimated online), so the estimate does not climb along the noise's upper
    envelope; the bike stops and the speed error stays within the issue-15 bound of 2 %."""
    from moto_brake_eval.closed_loop import run_offline
    from moto_brake_eval.estimation_metrics import speed_error_rms
    from moto_brake_sim.scenario import load_scenario
    from moto_brake_sim.sensors import SensorConfig, Window
    sensors = SensorConfig(seed=11, noise={"w_f": 0.3, "w_r": 0.2, "v": 0.05}, teeth_f=96,
                           teeth_r=96, window=4, delay={"w_f": 1, "w_r": 2, "v": 3},
                           dropouts=(Window("w_r", 0.5, 0.6),))
    sc = load_scenario(scenario).replace(sensors=sensors)
    assert sc.speed_source == "estimated"
    rec = run_offline(sc, controller)
    assert rec.stopped
    assert speed_error_rms(rec) <= 0.02


def _overshoot_pull(overshoot: float) -> float:
    """How far the speed estimate rises above the vehicle speed while, after 3 s of dead
    reckoning through slipping wheels, the bike brakes at 3 m/s^2 and the front wheel,
    released, overshoots the vehicle speed by ``overshoot`` x v in a damped 10 Hz swing
    (the tyre's deflection unwinding: the relaxation model does this at low speed)."""
    est = SpeedEstimator(EstimationConfig(), VEH.r_f, VEH.r_r, DT, VEH.g)
    v = 25.0
    for k in range(3000):
        a = -7.0 if k else 0.0
        v += a * DT
        slip = min(1.0, k / 50) * 0.1
        est.step(v * (1 - slip) / VEH.r_f, v * (1 - 1.5 * slip) / VEH.r_r, True, True, a,
                 0.0, True)
    assert abs(est.v - v) < 0.01
    worst = 0.0
    for k in range(300):
        v -= 3.0 * DT
        swing = 1.0 + overshoot * math.exp(-k * DT / 0.04) * math.sin(2 * math.pi * k * DT / 0.1)
        est.step(v * swing / VEH.r_f, v * 0.85 / VEH.r_r, True, True, -3.0, 0.0, True)
        worst = max(worst, est.v - v)
    return worst


def test_the_first_wheel_speed_is_a_measurement_of_the_speed():
    """The estimate starts at the first wheel speed with that speed's variance: a wheel
    faster than the estimate after a stop's dead reckoning (a released wheel's overshoot,
    the rear's swing through zero slip at a mu jump) then pulls it only as the 10x-noise
    rule says. With the prior's 1 (m/s)^2 left standing, such an overshoot pulled the
    estimate 1.5 m/s high in a validation run and the controllers released both brakes on
    the slip they then saw (the bike crept; `test_validation_creep`). Released at 4 m/s,
    the estimate follows less than a third of the swing's first crest (4 m/s x 0.29 x
    ~0.54, ~0.6 m/s above v); with the prior's variance it followed most of it."""
    crest = 4.0 * 0.29 * math.exp(-0.025 / 0.04)
    assert _overshoot_pull(0.0) < 0.01     # the trapezoid's half sample of the step in a
    assert _overshoot_pull(0.29) < crest / 3.0
