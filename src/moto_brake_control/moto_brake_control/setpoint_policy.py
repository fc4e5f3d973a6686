"""The ``auto`` slip set-point: lambda* at the estimated friction peak, minus a margin.

Two phases per wheel, in the spirit of the peak-search ABS logics (a slip ramp until
the friction curve is seen to flatten, then regulation near the peak; Aguado-Rojas,
Pasillas-Lepine and Loria, IFAC AAC 2019, switch on the extended braking stiffness
the same way):

* SEARCH - lambda* ramps up from ``search_start`` at ``search_rate`` (capped at
  ``slip_cap`` and at the measured slip + 0.03; only while the estimator has data,
  so a wheel whose load is gone does not ramp on, and only once the slip has come down
  to lambda* in this search) while `friction_estimator` fits the curve; the search ends when the
  measured slip, low-passed (``LEAD_FILTER``), has passed the fitted target slip by
  ``confirm_slip``, with lambda*
  itself at or above the target, the slip below the target earlier in the same search
  and 30 regression samples since the start (the data then
  reach beyond the point the policy will sit at, so the target is interpolated, not
  extrapolated); on the front wheel at least ``search_min_front`` of them: the first
  application's pre-fill runs the slip past lambda* and the law pulls it back within
  ~0.1-0.2 s, and a fit of that transient put the target of a flat curve (dry
  cobblestone, peak 0.40) below 0.05, which ended the search there and left lambda* to
  climb at ``track_rate`` (the rear, light under a hard front brake, locked when its
  pre-fill, which ends with the search, ran that long); with ``search_window`` > 0 the
  search also needs the evidence of the measured data that mu has stopped rising with
  the slip (`search_evidence`);
* TRACK - lambda* follows the fitted target slip (the smallest slip where mu is
  ``(1 - margin)`` of its fitted peak) plus a learnt offset, with the rate limit
  ``track_rate``; the estimator's jump test is armed. The offset comes from a
  perturb-and-observe probe (the hill-climbing form of extremum seeking on the
  friction; Drakunov, Ozguner, Dix & Ashrafi, "ABS control using optimum search via
  sliding modes", IEEE TCST 3(1), 1995, search the slip of the largest mu the same way,
  by the sign of the change of mu): windows of ``probe_time`` alternate between lambda*
  and lambda* + ``probe_slip``; each window's mean measured mu (after ``PROBE_SETTLE``
  of the window, the slip loop's settling) is compared with the one before it, and a
  probe that gained (lost) more than ``probe_gain`` of mu moves the offset up (down) by
  ``probe_slip``. Why not the fit alone: where the actuator is slower than the
  estimator's model, the modelled torque leads the real one by ``delay x dT/dt``, in
  phase with the slip's limit cycle, and the fitted curve flattens with its peak at
  the cycle's low end (docs/control.md, Limits); over a window the torque error's mean
  is ~0 and the ``J dw/dt`` part of the measured mu sums to ``J (w_end - w_start)``,
  so a window's mean mu is the friction the set-point actually gets, noise and model
  lag averaged out.

A mu jump (declared by the estimator) sends the policy back to SEARCH from
``restart_factor`` x the current lambda*: lambda* is held there until the slip has come
down to it, then the friction fit restarts (`restart_fit`: the transient's data would
mislead it) and the ramp sees the new curve from below its peak.
"""
from __future__ import annotations

import math

import numpy as np

from moto_brake_jit import njit

from .estimation_config import EstimationConfig
from .friction_estimator import (FO_JUMP, FO_MU, FO_SAMPLES, FO_SLIP, FO_SIZE, FO_TARGET,
                                 FO_UPDATED, FrictionEstimate)

SEARCH, TRACK = 0, 1
SEARCH_LEAD = 0.03
MIN_SAMPLES = 30      # regression samples since the (re)start before a search may end
PHASE_NAMES = ("SEARCH", "TRACK")

# pp: parameters of `policy_step`
(PP_SEARCH_START, PP_SEARCH_RATE, PP_DT, PP_SLIP_CAP, PP_CONFIRM, PP_TRACK_RATE,
 PP_RESTART, PP_PROBE_SLIP, PP_PROBE_N, PP_PROBE_GAIN, PP_SEARCH_N, PP_SEARCH_SLOPE,
 PP_SEARCH_HOLD, PP_MIN_SAMPLES) = range(14)
PP_SIZE = 14
# ps: state; the probe's: PS_OFFSET learnt offset, PS_PROBING 1 in a window at
# lambda* + probe_slip, PS_PN samples of the window, PS_PSUM / PS_PCNT the sum and count
# of its measured mu after the settling, PS_MU_BASE the previous window's mean
# the search's evidence (`search_evidence`): PS_FLAT 1 once the last comparison found mu
# no longer rising with the slip, PS_EN / PS_EMU / PS_ESLIP the window's count and sums of
# measured mu and slip, PS_EMU_REF / PS_ESLIP_REF the means of the window compared with;
# PS_FIT_END 1 once the fit's own end test has been met in this search (with the
# evidence test off the search ends there; on, the search may go on past it)
(PS_PHASE, PS_SETPOINT, PS_JUMPS, PS_LOW, PS_WAITING, PS_RESTART_FIT, PS_SLIP_LP,
 PS_OFFSET, PS_PROBING, PS_PN, PS_PSUM, PS_PCNT, PS_MU_BASE, PS_FLAT, PS_EN, PS_EMU,
 PS_ESLIP, PS_EMU_REF, PS_ESLIP_REF, PS_FIT_END) = range(20)
PS_SIZE = 20
# the first part of a probe window left out of its mean: the slip loop settling at the
# new lambda* (actuator ~16 ms, tyre relaxation sigma/v ~10-30 ms)
PROBE_SETTLE = 0.2
# the search lead is taken from the slip low-passed over this many samples: with a tone
# ring counted over a few ms the slip reads +-0.1-0.2 per sample, and the lead taken from
# the raw reading let lambda* climb along the noise's upper envelope (far past the peak
# while the lift guard, not the road, held the front torque)
LEAD_FILTER = 20.0
# the search's evidence compares two windows only once the slip has risen this much
# between them (the comparison is a secant of the curve: over a smaller step the
# window means' noise is the larger part of the change)
EVIDENCE_SLIP = 0.01


def policy_params(config: EstimationConfig, dt: float, front: bool = False) -> np.ndarray:
    """``pp`` of :func:`policy_step` for the front (``front``) or the rear wheel."""
    c = config
    pp = np.zeros(PP_SIZE)
    pp[PP_SEARCH_START], pp[PP_SEARCH_RATE], pp[PP_DT] = c.search_start, c.search_rate, dt
    pp[PP_SLIP_CAP], pp[PP_CONFIRM], pp[PP_TRACK_RATE] = c.slip_cap, c.confirm_slip, c.track_rate
    pp[PP_RESTART] = c.restart_factor
    pp[PP_PROBE_SLIP], pp[PP_PROBE_GAIN] = c.probe_slip, c.probe_gain
    pp[PP_PROBE_N] = max(1, round(c.probe_time / dt))
    pp[PP_SEARCH_N] = round(c.search_window / dt)   # 0: no evidence test
    pp[PP_SEARCH_SLOPE] = c.search_slope
    pp[PP_SEARCH_HOLD] = 1.0 if c.search_hold else 0.0
    pp[PP_MIN_SAMPLES] = max(MIN_SAMPLES, round(c.search_min_front / dt)) if front \
        else MIN_SAMPLES
    return pp


@njit
def policy_reset(pp, ps):
    ps[PS_PHASE] = SEARCH
    ps[PS_SETPOINT] = pp[PP_SEARCH_START]
    ps[PS_JUMPS] = 0.0
    ps[PS_LOW] = math.inf      # smallest slip seen in this search
    ps[PS_WAITING] = 0.0       # after a jump: until the slip is back down at lambda*
    ps[PS_RESTART_FIT] = 0.0   # tells the owner to restart the friction fit now
    ps[PS_SLIP_LP] = 0.0       # the slip, low-passed (the search lead)
    ps[PS_OFFSET] = 0.0
    probe_restart(ps)
    evidence_restart(ps)


@njit
def evidence_restart(ps):
    """The search's evidence starts again: no window, no reference, mu not seen flat,
    the fit's end test not met."""
    ps[PS_FIT_END] = 0.0
    ps[PS_FLAT] = 0.0
    ps[PS_EN] = 0.0
    ps[PS_EMU] = 0.0
    ps[PS_ESLIP] = 0.0
    ps[PS_EMU_REF] = math.nan
    ps[PS_ESLIP_REF] = math.nan


@njit
def search_evidence(pp, ps, mu, slip, sp):
    """One SEARCH sample of the evidence that mu has stopped rising (``PS_FLAT``), from
    the measured mu and slip of this sample (skipped where mu is not measured).

    The peak search of a hill-climbing ABS ends where the measured friction stops growing
    with the slip (Drakunov et al. 1995, the sign of dmu along the slip ramp; the same
    test as the probe's in TRACK): windows of ``search_window`` are averaged, and a window
    whose mean slip lies at least ``EVIDENCE_SLIP`` above the reference window's is
    compared with it: mu is flat when it rose by less than ``search_slope`` x mu x the
    slip's rise (a secant slope, relative). A window whose slip lies below the
    reference's becomes the reference (the slip came back down); one with too small a
    rise is not compared (the reference stays). Why windows of the measured mu and not
    the fit: the fit's young target, or its target biased low by a slower actuator than
    its model, is passed by the first application's overshoot and ended the search at a
    small fraction of a flat curve's peak slip (dry cobblestone, 0.40); over a window the
    ``J dw/dt`` part of the measured mu sums to ``J (w_end - w_start)`` (the noise
    telescopes) and on the ramp the modelled torque's lead over a lagging actuator is
    about constant, so it drops out of the difference of two windows. A window whose
    mean slip lies more than ``SEARCH_LEAD`` above lambda* (``sp``) is left out."""
    if not math.isfinite(mu):
        return
    ps[PS_EN] += 1.0
    ps[PS_EMU] += mu
    ps[PS_ESLIP] += slip
    if ps[PS_EN] < pp[PP_SEARCH_N]:
        return
    mu_w = ps[PS_EMU] / ps[PS_EN]
    slip_w = ps[PS_ESLIP] / ps[PS_EN]
    ps[PS_EN] = 0.0
    ps[PS_EMU] = 0.0
    ps[PS_ESLIP] = 0.0
    if slip_w > sp + SEARCH_LEAD:
        # the slip ran ahead of the ramp (the first application's overshoot): the tyre's
        # relaxation and the load's pitch transient, not the curve, set its mu
        return
    rise = slip_w - ps[PS_ESLIP_REF]
    if math.isfinite(rise) and rise < EVIDENCE_SLIP and rise >= 0.0:
        # too small a step for a secant: the reference stays for a later rise
        return
    if math.isfinite(rise) and rise > 0.0:
        gain = mu_w - ps[PS_EMU_REF]
        ps[PS_FLAT] = 1.0 if gain < pp[PP_SEARCH_SLOPE] * abs(ps[PS_EMU_REF]) * rise else 0.0
    ps[PS_EMU_REF] = mu_w
    ps[PS_ESLIP_REF] = slip_w


@njit
def probe_restart(ps):
    """The probe starts again from a window at lambda*, with no mean to compare."""
    ps[PS_PROBING] = 0.0
    ps[PS_PN] = 0.0
    ps[PS_PSUM] = 0.0
    ps[PS_PCNT] = 0.0
    ps[PS_MU_BASE] = math.nan


@njit
def probe_step(pp, ps, mu):
    """One TRACK sample of the perturb-and-observe probe (module docstring) on this
    sample's measured mu (NaN: not measured); moves ``PS_OFFSET`` at a window's end."""
    n = pp[PP_PROBE_N]
    ps[PS_PN] += 1.0
    if ps[PS_PN] > PROBE_SETTLE * n and math.isfinite(mu):
        ps[PS_PSUM] += mu
        ps[PS_PCNT] += 1.0
    if ps[PS_PN] < n:
        return
    mean = ps[PS_PSUM] / ps[PS_PCNT] if ps[PS_PCNT] > 0.0 else math.nan
    prev = ps[PS_MU_BASE]
    if math.isfinite(mean) and math.isfinite(prev):
        # the sign of the change of mu with the slip: probe window minus the window at
        # lambda* before it, or (a window at lambda*) the probe before it minus this one
        gain = mean - prev if ps[PS_PROBING] != 0.0 else prev - mean
        if gain > pp[PP_PROBE_GAIN] * abs(prev):
            ps[PS_OFFSET] += pp[PP_PROBE_SLIP]
        elif gain < -pp[PP_PROBE_GAIN] * abs(prev):
            ps[PS_OFFSET] -= pp[PP_PROBE_SLIP]
    ps[PS_MU_BASE] = mean
    ps[PS_PROBING] = 1.0 - ps[PS_PROBING]
    ps[PS_PN] = 0.0
    ps[PS_PSUM] = 0.0
    ps[PS_PCNT] = 0.0


@njit
def policy_step(pp, ps, fo, active):
    """lambda* for the next control step, from this sample's friction estimate ``fo``
    (layout ``friction_estimator.FO_*``)."""
    slip = fo[FO_SLIP]
    updated = fo[FO_UPDATED] != 0.0
    if fo[FO_JUMP] != 0.0:
        ps[PS_JUMPS] += 1.0
        ps[PS_PHASE] = SEARCH
        ps[PS_SETPOINT] = max(pp[PP_SEARCH_START], pp[PP_RESTART] * ps[PS_SETPOINT])
        ps[PS_LOW] = math.inf
        ps[PS_WAITING] = 1.0
        ps[PS_OFFSET] = 0.0
        probe_restart(ps)
        evidence_restart(ps)
        return ps[PS_SETPOINT]
    if not active:
        return ps[PS_SETPOINT]
    if updated:
        ps[PS_SLIP_LP] += (slip - ps[PS_SLIP_LP]) / LEAD_FILTER
    if ps[PS_PHASE] == SEARCH:
        if updated:
            ps[PS_LOW] = min(ps[PS_LOW], slip)
        if ps[PS_WAITING] != 0.0 and ps[PS_LOW] <= ps[PS_SETPOINT]:
            # the slip is back at lambda*: the data of the transient after the jump
            # go, the fit starts again on the new road from here upwards
            ps[PS_WAITING] = 0.0
            ps[PS_RESTART_FIT] = 1.0
            ps[PS_LOW] = slip
            evidence_restart(ps)
        sp = ps[PS_SETPOINT]
        # with the evidence test and ``search_hold`` on, the ramp also waits while the
        # slip runs more than `SEARCH_LEAD` ahead of lambda* (the first application's
        # overshoot): lambda* ramping on behind an overshooting slip reached it far past
        # a low peak (snow, 0.06) while the evidence test left those windows out
        ahead = pp[PP_SEARCH_N] > 0.0 and pp[PP_SEARCH_HOLD] != 0.0 \
            and ps[PS_SLIP_LP] > sp + SEARCH_LEAD
        if updated and ps[PS_LOW] <= sp and not ahead:
            # the ramp starts once the slip has come down to lambda* (after a jump it
            # sits high) and never runs more than `SEARCH_LEAD` ahead of the measured
            # slip (low-passed, `LEAD_FILTER`): the set-point must not be far past the
            # peak when the search ends
            sp = min(min(pp[PP_SLIP_CAP], sp + pp[PP_SEARCH_RATE] * pp[PP_DT]),
                     max(sp, ps[PS_SLIP_LP] + SEARCH_LEAD))
            ps[PS_SETPOINT] = sp
        if updated and pp[PP_SEARCH_N] > 0.0 and ps[PS_WAITING] == 0.0:
            search_evidence(pp, ps, fo[FO_MU], slip, sp)
        flat = ps[PS_FLAT] != 0.0 or pp[PP_SEARCH_N] <= 0.0
        tgt = fo[FO_TARGET]
        # the set-point itself must have come up to the target (after a jump the slip
        # can sit high while the fresh fit has seen nothing of the new road)
        # and the slip must have been below the target in this search: the fit has
        # then seen the curve on both sides of the point the policy will sit at; the
        # slip that passes the target is the low-passed one (`LEAD_FILTER`): a noisy
        # wheel speed, or the first application's overshoot, put a raw sample past a
        # young fit's target and ended the search long before the peak of a flat curve
        if updated and math.isfinite(tgt) and ps[PS_SLIP_LP] >= tgt + pp[PP_CONFIRM] \
                and sp >= tgt and fo[FO_SAMPLES] >= pp[PP_MIN_SAMPLES] \
                and ps[PS_LOW] <= tgt - pp[PP_CONFIRM]:
            ps[PS_FIT_END] = 1.0
            if flat:
                ps[PS_PHASE] = TRACK
        return sp
    if pp[PP_PROBE_SLIP] > 0.0 and updated:
        probe_step(pp, ps, fo[FO_MU])
    tgt = fo[FO_TARGET]
    if math.isfinite(tgt):
        # anti-windup: the offset never takes lambda* beyond [search_start, slip_cap]
        # (an offset learnt while the fit came down from a first search far past the
        # peak would otherwise hold lambda* at search_start once the fit is right)
        # (and, the fit's own target out of that range, no further from 0 than it was)
        ps[PS_OFFSET] = min(max(ps[PS_OFFSET], min(0.0, pp[PP_SEARCH_START] - tgt)),
                            max(0.0, pp[PP_SLIP_CAP] - tgt))
        tgt += ps[PS_OFFSET] + (pp[PP_PROBE_SLIP] if ps[PS_PROBING] != 0.0 else 0.0)
        tgt = min(max(tgt, pp[PP_SEARCH_START]), pp[PP_SLIP_CAP])
        step = pp[PP_TRACK_RATE] * pp[PP_DT]
        ps[PS_SETPOINT] += min(max(tgt - ps[PS_SETPOINT], -step), step)
    return ps[PS_SETPOINT]


class AutoSetpoint:
    """The policy of one wheel; the sample is the compiled :func:`policy_step` on the
    arrays ``pp`` (parameters) and ``ps`` (state)."""

    def __init__(self, config: EstimationConfig | None, dt: float, front: bool = False):
        self.config = config or EstimationConfig()
        self.dt = float(dt)
        self.pp = policy_params(self.config, self.dt, front)
        self.ps = np.zeros(PS_SIZE)
        self._fo = np.zeros(FO_SIZE)
        self.reset()

    def reset(self) -> None:
        policy_reset(self.pp, self.ps)

    phase = property(lambda self: int(self.ps[PS_PHASE]), doc="SEARCH / TRACK")
    setpoint = property(lambda self: float(self.ps[PS_SETPOINT]))
    jumps = property(lambda self: int(self.ps[PS_JUMPS]), doc="mu jumps seen")
    waiting = property(lambda self: bool(self.ps[PS_WAITING]))

    @property
    def restart_fit(self) -> bool:
        """The owner is to restart the friction fit now (it sets this back to False)."""
        return bool(self.ps[PS_RESTART_FIT])

    @restart_fit.setter
    def restart_fit(self, value: bool) -> None:
        self.ps[PS_RESTART_FIT] = 1.0 if value else 0.0

    @property
    def armed(self) -> bool:
        return self.phase == TRACK

    def step(self, est: FrictionEstimate, active: bool = True) -> float:
        """lambda* for the next control step, from this sample's friction estimate."""
        fo = self._fo
        fo[:] = tuple(est)
        return float(policy_step(self.pp, self.ps, fo, bool(active)))
