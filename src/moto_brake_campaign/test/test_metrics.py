"""Campaign figures against analytic values (moto_brake_eval.metrics)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from moto_brake_eval.closed_loop import COLUMNS, RunRecord
from moto_brake_eval.metrics import LOCK_EVENT_MIN_S, evaluate, limit_distance

G, L_F, H = 9.81, 0.76, 0.64


def constant_decel_record(v0=20.0, decel=7.848, mu=0.8, dt=1e-3, pitch=0.02,
                          locks=(), v_stop=0.5):
    """A stop at constant deceleration on one road (what a perfect ABS on mu would do)."""
    n = math.floor((v0 - v_stop) / decel / dt) + 1
    t = np.arange(n) * dt
    v = v0 - decel * t
    cols = {c: np.zeros(n) for c in COLUMNS}
    cols.update(t=t, k=np.arange(n), v=v, x=v0 * t - 0.5 * decel * t * t,
                a=np.full(n, -decel), mu_peak=np.full(n, mu), pitch=np.full(n, pitch),
                torque_cmd_f=np.full(n, 800.0), torque_cmd_r=np.full(n, 100.0),
                mode_f=np.ones(n), mode_r=np.ones(n))
    locked = np.zeros(n, bool)
    for start, length in locks:
        locked[start:start + length] = True
    cols["locked_f"] = locked
    t_end = n * dt
    rec = RunRecord.from_columns(cols, dt=dt, cutout_speed=3.0, g=G, l_f=L_F, h=H)
    rec.t_end, rec.v_end = t_end, v0 - decel * t_end
    rec.x_end = v0 * t_end - 0.5 * decel * t_end ** 2
    rec.stopped = True
    return rec


def test_stop_at_the_friction_limit_has_ratio_one_and_full_utilisation():
    fig = evaluate(constant_decel_record(decel=0.8 * G, mu=0.8))
    assert fig["brake_onset_speed"] == 20.0
    v_end = 20.0 - 0.8 * G * fig["stop_time_s"]
    assert fig["limit_distance_m"] == pytest.approx((400.0 - v_end ** 2) / (2 * 0.8 * G), rel=1e-12)
    assert fig["distance_ratio"] == pytest.approx(1.0, abs=1e-9)
    assert fig["braking_rate_z"] == pytest.approx(0.8, rel=1e-3)
    assert fig["adhesion_utilisation"] == pytest.approx(1.0, rel=1e-3)
    assert fig["valid_stop"] and not fig["pitch_over"]


def test_locked_wheel_stop_is_mu_peak_over_mu_slide_longer():
    # both wheels sliding on dry asphalt decelerate at g mu(1) = g (t1 (1 - e^-t2) - t3)
    mu_slide = 1.2801 * (1 - math.exp(-23.99)) - 0.52
    mu_peak = 1.1700  # limit: min(mu_peak, l_f/h = 1.1875)
    fig = evaluate(constant_decel_record(decel=mu_slide * G, mu=mu_peak))
    assert fig["distance_ratio"] == pytest.approx(mu_peak / mu_slide, rel=1e-9)
    assert fig["adhesion_utilisation"] == pytest.approx(mu_slide / mu_peak, rel=1e-3)


def test_the_rear_lift_limit_caps_the_deceleration():
    # on mu 1.5 the limit is g l_f / h, not g mu
    fig = evaluate(constant_decel_record(decel=G * L_F / H, mu=1.5))
    assert fig["rear_lift_limit_decel"] == pytest.approx(G * L_F / H)
    assert fig["distance_ratio"] == pytest.approx(1.0, abs=1e-9)


def test_limit_over_two_sections_integrates_v_squared():
    # 20 m/s, mu 1.0 for the first 10 m, then 0.5: v^2 = 400 - 2 g 10, then / (2 g 0.5)
    x = np.linspace(0.0, 60.0, 6001)
    mu = np.where(x < 10.0, 1.0, 0.5)
    d = limit_distance(x, mu, 0.0, 20.0, 0.0, G, 100.0)
    assert d == pytest.approx(10.0 + (400.0 - 2 * G * 10.0) / (2 * G * 0.5), rel=1e-12)


def test_going_over_is_a_failure_never_a_short_stop():
    threshold = math.atan2(L_F, H)
    fig = evaluate(constant_decel_record(decel=1.1 * G, mu=1.0, pitch=threshold + 0.01))
    assert fig["pitch_over"] and fig["pitch_over_threshold_rad"] == pytest.approx(threshold)
    assert fig["distance_ratio"] == math.inf and not fig["valid_stop"]
    assert fig["braking_distance_m"] < fig["limit_distance_m"]  # it looks short, and is not


def test_lock_events_count_only_locks_longer_than_20_ms_above_cut_out():
    n_event = round(LOCK_EVENT_MIN_S / 1e-3)
    rec = constant_decel_record(locks=((100, n_event + 10), (500, n_event - 5), (900, n_event + 1)))
    fig = evaluate(rec)
    assert fig["lock_events_front"] == 2 and fig["lock_events_rear"] == 0
    assert fig["lock_longest_front_s"] == pytest.approx((n_event + 10) * 1e-3)
    assert fig["lock_events"] == 2


def test_a_real_locked_wheel_stop_matches_the_sliding_friction():
    """Open loop, brakes far beyond locking, static load transfer, no tyre relaxation:
    the stop is v0^2 / (2 g mu(1)) plus the actuator's lag."""
    from moto_brake_sim.scenario import scenario_from_mapping
    from moto_brake_sim.simulation import Simulation
    sc = scenario_from_mapping({"v0": 20.0, "road": "dry_asphalt", "setpoint": 0.1,
                                "torque": {"front": 20000.0, "rear": 20000.0},
                                "load_transfer": "static", "relaxation": False, "t_max": 10.0})
    sim = Simulation(sc)
    veh = sim.vehicle.replace(T_max_f=20000.0, T_max_r=20000.0, actuator_bandwidth_hz=1000.0)
    sim = Simulation(sc, vehicle=veh)
    states = sim.run_open_loop()
    mu_slide = 1.2801 * (1 - math.exp(-23.99)) - 0.52
    cols = {c: [] for c in COLUMNS}
    for s in states[:-1]:
        for c, val in (("t", s.t), ("v", s.v), ("x", s.x), ("pitch", s.pitch),
                       ("mu_peak", 1.17), ("torque_cmd_f", 20000.0), ("torque_cmd_r", 20000.0),
                       ("locked_f", s.locked_f), ("locked_r", s.locked_r)):
            cols[c].append(val)
    rec = RunRecord.from_columns(cols, dt=sc.dt, g=veh.g, l_f=veh.l_f, h=veh.h)
    end = states[-1]
    rec.t_end, rec.x_end, rec.v_end, rec.stopped = end.t, end.x, end.v, end.stopped
    fig = evaluate(rec)
    slide = (20.0 ** 2 - end.v ** 2) / (2 * G * mu_slide)
    assert fig["braking_distance_m"] == pytest.approx(slide, rel=0.01)
    assert fig["distance_ratio"] == pytest.approx(1.17 / mu_slide, rel=0.01)
    assert fig["lock_events_front"] == 1 and fig["lock_events_rear"] == 1


def test_the_bike_that_went_over_is_no_record():
    """CoG 20 % higher, emergency stop on dry asphalt: the rear lifts and the bike flips
    (pitch of several rad); it stops 'short' of the limit, and that is a failure."""
    from moto_brake_eval.closed_loop import run_offline
    from moto_brake_sim.params import load_vehicle
    veh = load_vehicle()
    from moto_brake_sim.scenario import load_scenario
    # the true speed, as measured when the case was found (the estimated speed brakes later)
    stop = load_scenario("emergency_dry_asphalt").replace(speed_source="measured")
    fig = evaluate(run_offline(stop, "gs_sosm", vehicle=veh.replace(h=veh.h * 1.2)))
    assert fig["pitch_over"] and fig["pitch_max_rad"] > math.pi / 2
    assert fig["braking_distance_m"] < fig["limit_distance_m"]
    assert fig["distance_ratio"] == math.inf and not fig["valid_stop"]


def test_the_figures_shortcuts_give_numpys_floats():
    """`evaluate`'s helpers stand in for np.mean / np.nan_to_num / the ripple's mask: the
    same floats bit for bit (campaign tables compare figures across versions)."""
    from moto_brake_eval import metrics
    rng = np.random.default_rng(7)
    for n in (1, 7, 128, 1000, 4097):
        x = rng.normal(size=n) * 10.0 ** rng.integers(-3, 4, n)
        assert metrics._mean(x) == float(np.mean(x))
        assert metrics._rms(x) == float(math.sqrt(np.mean(x * x)))
        y = x.copy()
        y[rng.integers(0, n, max(1, n // 5))] = rng.choice([np.nan, np.inf, -np.inf])
        assert metrics._nan_to_num(y).tobytes() == np.nan_to_num(y).tobytes()
    torque = rng.normal(300.0, 40.0, 3000)
    mask = rng.random(3000) < 0.9
    kernel = np.ones(100) / 100
    valid = np.zeros(3000, bool)
    valid[50:2950] = True
    diff = (torque - np.convolve(torque, kernel, mode="same"))[mask & valid]
    assert metrics._ripple(torque, mask, 1e-3) == float(math.sqrt(np.mean(diff * diff)))
