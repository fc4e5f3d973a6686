"""The rear wheel's mu jumps in closed loop with `abs`, and the jump test on a light wheel.

Braked behind a front on dry asphalt the rear carries 10-25 % of its static load; its
wet-to-dry jump must still be declared within 100 ms of the rear reaching the dry road,
and a light wheel's falling residual (a load-transfer transient, not a road change) must
not declare one.
"""

import numpy as np
import pytest
from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_control.friction_estimator import (FP_FZ0, FP_J, FP_K_RES, FP_R, FS_SIZE,
                                                   LOAD_GATE, PITCH_ACC_TIME,
                                                   friction_params, jump_bound, jump_cusum,
                                                   jump_excess)
from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.estimation_metrics import jump_delays
from moto_brake_sim.params import load_vehicle
from moto_brake_sim.scenario import load_scenario

VEH = load_vehicle()


@pytest.mark.parametrize("compiled", [True, False])
def test_rear_low_to_high_jump_detected_within_100ms(compiled):
    sc = load_scenario("jump_wet_to_dry")
    rec = run_offline(sc, "abs", compiled=compiled)
    delays = jump_delays(rec, sc.road_profile, VEH)
    assert delays["rear"] is not None and 0.0 <= delays["rear"] <= 0.1
    assert delays["front"] is not None and delays["front"] <= 0.1
    # the case this pins: the rear is light when it meets the dry road (its load
    # share after the load transfer (25), 1 + h a / (g l_f), below LOAD_GATE)
    k0 = int(np.argmax(np.asarray(rec.x) - VEH.l_r >= sc.road_profile.starts[1]))
    assert 1.0 + VEH.h * rec.a[k0] / (VEH.g * VEH.l_f) < LOAD_GATE
    # one declared jump per wheel: none before the rear reaches the new road
    assert int(np.count_nonzero(rec.jump_r)) == 1
    assert int(np.count_nonzero(rec.jump_r[:k0])) == 0


def test_light_wheel_counts_a_rise_against_a_load_scaled_bound_and_no_drop():
    c = EstimationConfig()
    fp = friction_params(c, "rear", VEH, 1e-3)
    mu_p = 1.0
    full = fp[FP_FZ0]
    bound = jump_bound(fp, mu_p, full, 0.0, 0.0)  # no wheel-speed noise, a steady load
    assert bound == max(c.jump_min, c.jump_threshold * mu_p)
    # a load changing at 2 N/ms: its estimate's lag (PITCH_ACC_TIME) as a mu error on top
    assert jump_bound(fp, mu_p, full, 0.0, 2000.0) == pytest.approx(
        bound + mu_p * PITCH_ACC_TIME * 2000.0 / full)
    # a loaded wheel: either sign, in units of the bound
    assert jump_excess(fp, 1.5 * bound, bound, full) == pytest.approx(1.5)
    assert jump_excess(fp, -1.5 * bound, bound, full) == pytest.approx(1.5)
    # at a sixth of its static load: the bound x LOAD_GATE / (1/6), signed (a fall drains)
    light = full / 6.0
    scaled = bound * LOAD_GATE * 6.0
    assert jump_excess(fp, scaled, bound, light) == pytest.approx(1.0)
    assert jump_excess(fp, -10.0 * scaled, bound, light) == pytest.approx(-10.0)


def test_the_noise_floor_is_the_low_passed_residual_std_of_white_wheel_speed_noise():
    """`jump_bound`'s noise term against a simulation of what it models: white noise on
    the wheel speed, through J dw/dt / (r Fz) and the residual's low-pass."""
    c = EstimationConfig()
    dt, Fz, s_w = 1e-3, 2000.0, 0.3
    fp = friction_params(c.replace(jump_min=0.0, jump_threshold=0.0, jump_noise=1.0),
                         "front", VEH, dt)
    n = np.random.default_rng(7).normal(0.0, s_w, 400_000)
    mu_noise = fp[FP_J] * np.diff(n) / dt / (fp[FP_R] * Fz)
    k = fp[FP_K_RES]
    lp = np.empty_like(mu_noise)
    acc = 0.0
    for i, y in enumerate(mu_noise):
        acc += k * (y - acc)
        lp[i] = acc
    d2 = float(np.mean(np.diff(n, 2) ** 2))
    assert jump_bound(fp, 1.0, Fz, d2, 0.0) == pytest.approx(float(np.std(lp[1000:])), rel=0.02)


def _samples_to_jump(fp, zs):
    """The first sample (1-based) at which the CUSUM declares, or None."""
    fs = np.zeros(FS_SIZE)
    for i, z in enumerate(zs, 1):
        if jump_cusum(fp, fs, z):
            return i
    return None


def test_the_cusum_declares_a_residual_at_its_bound_in_jump_hold_and_sums_a_lower_one():
    c = EstimationConfig()
    dt = 1e-3
    fp = friction_params(c, "front", VEH, dt)
    hold = round(c.jump_hold / dt)
    settle = [0.0]                       # the residual has been within the drift
    assert _samples_to_jump(fp, settle + [1.0] * 50) == 1 + hold
    assert _samples_to_jump(fp, settle + [2.0] * 50) == 1 + int(np.ceil(
        hold * (1 - c.jump_drift) / (2.0 - c.jump_drift)))
    # 0.8 of the bound: a level test never fires, the sum does, later
    n = _samples_to_jump(fp, settle + [0.8] * 100)
    assert n == 1 + int(np.ceil(hold * (1 - c.jump_drift) / (0.8 - c.jump_drift) - 1e-9))
    # at or below the drift: never
    assert _samples_to_jump(fp, settle + [c.jump_drift] * 10_000) is None
    # not settled since arming (the search's residual still decaying): nothing counts
    assert _samples_to_jump(fp, [3.0] * 100) is None
    # an excursion drained by a quiet stretch does not add up with a later one
    burst = [1.0] * (hold - 1)
    assert _samples_to_jump(fp, settle + burst + [0.0] * 10 + burst) is None
