"""The search of the `auto` set-point and its evidence test (`setpoint_policy.
search_evidence`): the search ends only once the measured mu, averaged over windows of
``search_window``, has stopped rising with the slip; on the policy's arrays, with a
stand-in slip loop (the slip follows lambda*), no simulation."""
import math

import numpy as np
import pytest

from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_control.friction_estimator import (FO_MU, FO_SAMPLES, FO_SIZE, FO_SLIP,
                                                   FO_TARGET, FO_UPDATED)
from moto_brake_control.setpoint_policy import (PS_ESLIP_REF, PS_FIT_END, PS_FLAT, PS_PHASE,
                                                PS_SETPOINT, PS_SIZE, SEARCH, TRACK,
                                                policy_params, policy_reset, policy_step)

DT = 0.001
COBBLE = (1.3713, 6.4565, 0.6691)   # dry cobblestone (config/roads.yaml): peak 0.40
SNOW = (0.1946, 94.129, 0.0646)     # snow: peak 0.06


def _mu(curve, lam):
    t1, t2, t3 = curve
    return t1 * (1.0 - math.exp(-t2 * lam)) - t3 * lam


def _edge(curve, q):
    """The slip below the peak where mu is ``q`` of the peak."""
    t1, t2, t3 = curve
    peak = math.log(t1 * t2 / t3) / t2
    lo, hi = 0.0, peak
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if _mu(curve, mid) >= q * _mu(curve, peak) else (mid, hi)
    return hi


def _search(curve, target, window, bias=0.0, t_max=1.0, slip_of=None, hold=False,
            front=False, **config):
    """Run the policy with the slip at last sample's lambda* (or ``slip_of(k, sp)``), the
    measured mu the curve's plus ``bias`` and the fit's target fixed at ``target``;
    ``config``: further `EstimationConfig` fields, ``front``: the front wheel's policy;
    (lambda* where the search ended or None, pp, ps)."""
    cfg = EstimationConfig(setpoint_policy="auto", search_window=window, search_hold=hold,
                           **config)
    pp = policy_params(cfg, DT, front=front)
    ps = np.zeros(PS_SIZE)
    policy_reset(pp, ps)
    fo = np.zeros(FO_SIZE)
    sp = ps[PS_SETPOINT]
    for k in range(int(t_max / DT)):
        slip = sp if slip_of is None else slip_of(k, sp)
        fo[FO_SLIP], fo[FO_MU] = slip, _mu(curve, slip) + bias
        fo[FO_TARGET], fo[FO_UPDATED], fo[FO_SAMPLES] = target, 1.0, k + 1
        sp = policy_step(pp, ps, fo, True)
        if ps[PS_PHASE] == TRACK:
            return sp, pp, ps
    return None, pp, ps


def test_on_a_flat_curve_a_fit_target_biased_low_no_longer_ends_the_search_early():
    # the fit's target at 0.08 (young, or biased low by a slower actuator than its model)
    # and the measured mu read high by a constant amount (the modelled torque's lead on
    # a steady ramp): the fit alone ends the search at once, the evidence near the peak
    fit_alone, _, _ = _search(COBBLE, 0.08, 0.0, bias=0.05)
    assert fit_alone is not None and fit_alone < 0.5 * _edge(COBBLE, 0.97)
    ended, _, ps = _search(COBBLE, 0.08, 0.05, bias=0.05)
    assert ended is not None and ended >= _edge(COBBLE, 0.97), ended
    assert ps[PS_FLAT] == 1.0


def test_on_a_peaked_curve_the_search_ends_within_two_windows_of_the_peak():
    t1, t2, t3 = SNOW
    peak = math.log(t1 * t2 / t3) / t2
    ended, _, ps = _search(SNOW, _edge(SNOW, 0.99), 0.05)
    ramp = EstimationConfig().search_rate * 0.05
    assert ended is not None and ended <= peak + 2.0 * ramp, ended
    assert ps[PS_FLAT] == 1.0


def test_windows_of_the_slip_running_ahead_of_lambda_star_are_left_out():
    # the first application's overshoot: the slip at 0.3 while lambda* ramps from its
    # start; mu is flat there, but no such window counts as evidence
    def overshoot(k, sp):
        return 0.3 if k < 200 else sp
    ended, _, ps = _search(COBBLE, 0.08, 0.05, t_max=0.2, slip_of=overshoot)
    assert ended is None and ps[PS_PHASE] == SEARCH
    assert ps[PS_FLAT] == 0.0 and math.isnan(ps[PS_ESLIP_REF])


def test_without_a_window_the_fit_alone_ends_the_search_as_before():
    ended, _, ps = _search(COBBLE, 0.08, 0.0)
    assert ended is not None and ended < 0.5 * _edge(COBBLE, 0.97)
    assert ps[PS_FLAT] == 0.0


def test_the_fits_end_test_is_kept_while_the_evidence_search_goes_on():
    # the fit's end test met long before the peak; the search goes on, PS_FIT_END says so
    ended, _, ps = _search(COBBLE, 0.08, 0.05, bias=0.05, t_max=0.1)
    assert ended is None and ps[PS_PHASE] == SEARCH and ps[PS_FIT_END] == 1.0


@pytest.mark.parametrize("hold", [True, False])
def test_with_search_hold_the_ramp_waits_while_the_slip_runs_ahead(hold):
    # the first application's overshoot from a slip at 0: the slip at 0.3 for 0.3 s; the
    # fit's target out of reach (its end test not met); with search_hold lambda* waits
    # near its start, without it lambda* ramps on behind the slip as before
    def overshoot(k, sp):
        return 0.0 if k < 5 else 0.3 if k < 300 else sp
    _, pp, ps = _search(SNOW, 0.5, 0.05, t_max=0.3, slip_of=overshoot, hold=hold)
    start = EstimationConfig().search_start
    if hold:
        assert ps[PS_SETPOINT] < start + 0.02, ps[PS_SETPOINT]
    else:
        assert ps[PS_SETPOINT] > 0.2, ps[PS_SETPOINT]


def _first_search(front: bool):
    """`_search` of dry cobblestone with the fit's target at 0.035 from the start (a young
    fit of the first application's transient) and `abs`'s search_min_front, for one
    wheel: (fit samples when the search ended, lambda* there)."""
    samples = []

    def slip_of(k, sp):
        samples.append(k + 1)
        return sp if k >= 5 else 0.0          # the wheel rolls freely before the brake

    sp, _, _ = _search(COBBLE, 0.035, 0.0, slip_of=slip_of, front=front, search_start=0.055,
                       search_rate=0.86, search_min_front=0.2)
    return (samples[-1] if sp is not None else None), sp


def test_the_front_s_search_outlasts_the_first_application_s_transient():
    """A young fit's target far below a flat curve's peak ends the rear's search as soon as
    the low-passed slip has passed it (~30 samples), the front's only after
    search_min_front (0.2 s) of fit data, by when the ramp has taken lambda* 0.86 /s
    further up the curve for every sample in between."""
    n_rear, sp_rear = _first_search(front=False)
    n_front, sp_front = _first_search(front=True)
    assert n_rear is not None and 30 <= n_rear < 50
    assert n_front == 200
    assert sp_front - sp_rear == pytest.approx(0.86 * (n_front - n_rear) * DT, rel=1e-6)
