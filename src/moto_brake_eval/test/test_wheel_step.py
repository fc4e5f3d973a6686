"""One wheel's estimation step (`estimation.wheel_step`): the deep-slip dump and the
brake-apply pre-fill of the ``auto`` policy."""
import math

import pytest

from moto_brake_control.estimation import WheelEstimation
from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_control.setpoint_policy import PS_FIT_END, SEARCH
from moto_brake_sim.params import load_vehicle

V = 20.0      # m/s, the estimated vehicle speed in these tests


def _wheel(**kw) -> tuple[WheelEstimation, float]:
    veh = load_vehicle()
    cfg = EstimationConfig(setpoint_policy="auto", prefill_rate=8000.0, **kw)
    return WheelEstimation(cfg, "front", veh, 1e-3), veh.r_f


def _steps(wheel, r, slips, T=500.0):
    return [wheel.step(V * (1.0 - s) / r, True, V, -5.0, T, True, math.nan) for s in slips]


def test_deep_slip_dump_cuts_a_wheel_heading_for_a_lock():
    wheel, r = _wheel(dump_slip=0.2)
    out = _steps(wheel, r, [0.01] * 5 + [min(1.0, 0.3 + 0.05 * i) for i in range(30)])
    cut = [i for i, o in enumerate(out) if math.isfinite(o.torque_limit)]
    # not at once (5-sample filter and hold), then at every new depth of the slip
    assert cut and cut[0] >= 5 + 5
    assert all(out[i].torque_limit < 500.0 for i in cut)
    # off: no cut
    wheel, r = _wheel()
    assert not any(math.isfinite(o.torque_limit)
                   for o in _steps(wheel, r, [0.01] * 5 + [1.0] * 30))


def test_deep_slip_dump_ignores_a_two_sample_spike():
    wheel, r = _wheel(dump_slip=0.2)
    out = _steps(wheel, r, [0.01] * 5 + [1.0, 1.0] + [0.01] * 20)
    assert not any(math.isfinite(o.torque_limit) for o in out)


def test_prefill_pushes_whenever_the_search_waits_for_the_torque():
    wheel, r = _wheel()
    boost = 8000.0 * 1e-3
    out = _steps(wheel, r, [0.0] * 20)
    assert all(o.torque_boost == boost for o in out[1:])       # slip far below lambda*
    sp = out[-1].setpoint
    at = _steps(wheel, r, [sp + 0.01] * 3)
    # slip at lambda* (the estimator's slip is the period's mean: one sample late): the law alone
    assert all(o.torque_boost == 0.0 for o in at[1:])
    again = _steps(wheel, r, [0.0] * 3)
    assert again[-1].torque_boost == boost and wheel.policy.phase == 0   # still the first search


def test_prefill_never_pushes_a_wheel_already_slipping_without_a_fit():
    """The pre-fill compares the slip with lambda*: without a friction fit this sample (a
    locked or unloaded wheel, whose fit is skipped) the measured slip, not 0 - that
    pushed a locked rear to T_max."""
    wheel, r = _wheel()
    free = _steps(wheel, r, [0.0] * 5)
    assert free[-1].torque_boost > 0.0                                      # the apply
    locked = _steps(wheel, r, [1.0] * 20)
    assert all(not o.friction.updated for o in locked)
    assert all(o.torque_boost == 0.0 for o in locked)


def test_prefill_never_pushes_a_rear_below_the_load_floor():
    """A rear the front brake has nearly lifted (estimated load below the fit's floor,
    10 % of its static load): no pre-fill, whatever its slip - the tyre carries a few
    tens of N m, which 8 N m per sample overshoots at once."""
    veh = load_vehicle()
    cfg = EstimationConfig(setpoint_policy="auto", prefill_rate=8000.0)
    rear = WheelEstimation(cfg, "rear", veh, 1e-3)
    w = V / veh.r_r
    a_lim = veh.g * veh.l_f / veh.h
    loaded = [rear.step(w, True, V, -5.0, 100.0, True, math.nan) for _ in range(5)]
    assert loaded[-1].torque_boost > 0.0
    unloaded = [rear.step(w, True, V, -0.95 * a_lim, 100.0, True, math.nan)
                for _ in range(20)]
    assert rear.friction.load(-0.95 * a_lim) < 0.1 * rear.friction.load(0.0)
    assert all(o.torque_boost == 0.0 for o in unloaded)


def test_deep_slip_dump_near_the_cutout_cuts_to_the_applied_torque():
    """Below 2 x the cut-out speed the measured force is too noisy to cut to: the dump
    cuts to 0.8 x the applied torque (the actuator model's, settled at the 500 N m held),
    down to the cut-out."""
    wheel, r = _wheel(dump_slip=0.2)
    v = 5.0                    # between the cut-out (3 m/s) and 2 x the cut-out
    slips = [0.01] * 200 + [min(1.0, 0.3 + 0.05 * i) for i in range(15)]
    out = [wheel.step(v * (1.0 - s) / r, True, v, -5.0, 500.0, True, math.nan) for s in slips]
    cut = [o.torque_limit for o in out if math.isfinite(o.torque_limit)]
    assert cut and cut == pytest.approx([0.8 * 500.0] * len(cut), rel=1e-5)


@pytest.mark.parametrize("fit_end", [True, False])
def test_prefill_ends_at_the_fits_end_test_while_the_evidence_search_goes_on(fit_end):
    """With the search's evidence test on, the search may go on past the fit's own end
    test; with ``prefill_fit_end`` the pre-fill ends there (its overshoot, pushed on
    through the longer search, locked light rears), without it only with the search."""
    wheel, r = _wheel(search_window=0.05, prefill_fit_end=fit_end)
    assert _steps(wheel, r, [0.0] * 5)[-1].torque_boost > 0.0
    wheel.policy.ps[PS_FIT_END] = 1.0      # the fit's end test met, the evidence not yet
    out = _steps(wheel, r, [0.0] * 5)
    assert wheel.policy.phase == SEARCH
    if fit_end:
        assert not wheel.applying and all(o.torque_boost == 0.0 for o in out)
    else:
        assert wheel.applying and all(o.torque_boost > 0.0 for o in out)
