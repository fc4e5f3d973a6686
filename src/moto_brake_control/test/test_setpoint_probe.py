"""The perturb-and-observe probe of the `auto` set-point (`setpoint_policy.probe_step`)
and its anti-windup, on the policy's arrays (no simulation)."""
import math

import numpy as np

from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_control.friction_estimator import (FO_MU, FO_SAMPLES, FO_SIZE, FO_SLIP,
                                                   FO_TARGET, FO_UPDATED)
from moto_brake_control.setpoint_policy import (PP_PROBE_N, PS_OFFSET, PS_PHASE, PS_PROBING,
                                                PS_SIZE,
                                                PS_SETPOINT, TRACK, policy_params,
                                                policy_reset, policy_step, probe_step)

DT = 0.001
CFG = EstimationConfig(setpoint_policy="auto")


def _policy():
    pp = policy_params(CFG, DT)
    ps = np.zeros(PS_SIZE)
    policy_reset(pp, ps)
    return pp, ps


def _window(pp, ps, mu):
    for _ in range(int(pp[PP_PROBE_N])):
        probe_step(pp, ps, mu)


def test_a_probe_that_gains_friction_moves_the_offset_up_by_one_step():
    pp, ps = _policy()
    _window(pp, ps, 0.180)            # at lambda*: the reference
    assert ps[PS_PROBING] == 1.0      # next window probes
    _window(pp, ps, 0.180 * 1.02)     # 2 % more mu at lambda* + probe_slip
    assert ps[PS_OFFSET] == CFG.probe_slip
    _window(pp, ps, 0.180 * 1.02)     # back at the new lambda*: no change measured
    assert ps[PS_OFFSET] == CFG.probe_slip


def test_a_probe_that_loses_friction_moves_the_offset_down():
    pp, ps = _policy()
    _window(pp, ps, 0.40)
    _window(pp, ps, 0.40 * 0.98)
    assert ps[PS_OFFSET] == -CFG.probe_slip


def test_changes_within_probe_gain_leave_the_offset_and_missing_mu_is_skipped():
    pp, ps = _policy()
    _window(pp, ps, 0.40)
    _window(pp, ps, 0.40 * (1.0 + 0.5 * CFG.probe_gain))
    assert ps[PS_OFFSET] == 0.0
    _window(pp, ps, math.nan)         # a window without a measured mu compares nothing
    _window(pp, ps, 0.50)
    assert ps[PS_OFFSET] == 0.0


def test_the_offset_never_holds_lambda_star_outside_search_start_and_the_cap():
    pp, ps = _policy()
    ps[PS_PHASE] = TRACK
    ps[PS_SETPOINT] = 0.03
    ps[PS_OFFSET] = -0.2              # learnt while the fit came down from far past the peak
    fo = np.zeros(FO_SIZE)
    fo[FO_TARGET], fo[FO_SLIP], fo[FO_MU], fo[FO_UPDATED], fo[FO_SAMPLES] = \
        0.03, 0.03, 0.2, 1.0, 100.0
    policy_step(pp, ps, fo, True)
    assert ps[PS_OFFSET] == CFG.search_start - 0.03
    # a fit target already below search_start leaves a zero offset at zero
    pp, ps = _policy()
    ps[PS_PHASE] = TRACK
    fo[FO_TARGET] = 0.5 * CFG.search_start
    policy_step(pp, ps, fo, True)
    assert ps[PS_OFFSET] == 0.0


def _search_sample(pp, ps, slip, target):
    fo = np.zeros(FO_SIZE)
    fo[FO_TARGET], fo[FO_SLIP], fo[FO_MU], fo[FO_UPDATED], fo[FO_SAMPLES] = \
        target, slip, 0.2, 1.0, 100.0
    return policy_step(pp, ps, fo, True)


def test_a_search_is_not_ended_by_one_noisy_slip_sample_past_the_target():
    """The search ends on the low-passed slip: a single reading past the target (a tone
    ring's noise, the first application's overshoot) is no evidence that the wheel has
    passed it; a slip that stays past it is."""
    pp, ps = _policy()
    target = 0.08
    sp = ps[PS_SETPOINT]
    for _ in range(500):                      # the slip following lambda* up the ramp
        sp = _search_sample(pp, ps, min(sp, target) - 0.005, target)
    assert sp >= target and ps[PS_PHASE] != TRACK
    _search_sample(pp, ps, 0.30, target)      # one sample far past it
    assert ps[PS_PHASE] != TRACK
    for _ in range(100):                      # the slip past the target for 0.1 s
        _search_sample(pp, ps, target + 2 * CFG.confirm_slip, target)
    assert ps[PS_PHASE] == TRACK
