"""What a slip controller needs besides its wheel speed, estimated from on-board sensors.

`WheelEstimation` - one wheel's friction estimator and ``auto`` set-point policy (what
one ``slip_controller`` node runs for its wheel); `SpeedEstimator` (from
`speed_estimator`) is the vehicle's and needs both wheel speeds and the IMU, which every
controller node receives, so each node can run its own copy and get the same floats.

Per sample k, in this order (the offline loop and a node alike):

1. ``speed.step(w_f, w_r, valid_f, valid_r, ax, pitch_rate, valid_imu, az)`` -> v_hat,
   a_hat (and pitch_acc);
2. ``wheel.step(w, valid, v_hat, a_hat, T_cmd_prev, active, scenario_setpoint,
   pitch_acc)`` ->
   lambda* for the controller (the policy's, or the scenario's with
   ``setpoint_policy: scenario``) and the friction estimate;
3. add ``torque_boost`` to the controller's torque integrator (pre-fill of the first
   brake application, clamped to T_max); if ``torque_limit`` is a number (a mu drop was
   detected at k), cut the controller's torque integrator to it
   (``controller.T = min(controller.T, torque_limit)``);
4. ``SlipController.step(w, v_hat, lambda*, valid)`` -> T_cmd_k (kept for k+1).

Steps 2-3 are the compiled :func:`wheel_step` on the arrays of the wheel's
`FrictionEstimator`, `AutoSetpoint` and its own (``wp``, ``ws``, ``wo``); the offline loop
(``moto_brake_eval.loop_kernel``) calls it with the same arrays (:meth:`WheelEstimation.arrays`).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from moto_brake_jit import njit

from .estimation_config import EstimationConfig
from .friction_estimator import (FO_JUMP, FO_MU, FO_RESIDUAL, FO_SAMPLES, FO_SLIP, FO_UPDATED,
                                 FP_FZ_MIN, FP_R, FS_T,
                                 FrictionEstimate, FrictionEstimator, friction_estimate,
                                 friction_load, friction_restart, friction_step)
from .setpoint_policy import (PS_FIT_END, PS_PHASE, PS_RESTART_FIT, PS_JUMPS, PS_WAITING, TRACK,
                              AutoSetpoint, policy_step)
from .speed_estimator import SpeedEstimate, SpeedEstimator

__all__ = [
    "SpeedEstimate",
    "SpeedEstimator",
    "WheelEstimation",
    "WheelStep",
    "make_speed_estimator",
    "wheel_step",
]


PREFILL_BAND = 0.01
ARM_SAMPLES = 300     # regression samples (0.3 s) before a search arms the jump test
# at a detected mu drop the measured mu still lags the new road (tyre relaxation, the
# residual filter): the integrator is cut below it so the wheel spins back up
DUMP_FACTOR = 0.8

# wp: parameters of `wheel_step`; ws: its state; wo: its answer
WP_AUTO, WP_V_MIN, WP_BOOST_STEP, WP_DUMP_SLIP, WP_PREFILL_FIT = range(5)
WP_SIZE = 5
WS_APPLYING, WS_DEEP, WS_SLIP_LP, WS_DEEP_N = range(4)
WS_SIZE = 4
# deep-slip dump: the slip low-passed over DEEP_FILTER samples (a tone ring counted over a
# few ms reads +-0.1-0.2 of slip per sample) and beyond the threshold for DEEP_HOLD
# samples in a row before the first cut
DEEP_FILTER = 5.0
DEEP_HOLD = 5
# below DEEP_V_FACTOR x the cut-out speed the cut is DUMP_FACTOR x the applied torque,
# not the measured force: a few samples' force reads tens of per cent off there (wheel
# speed noise through J dw/dt, a small rear load), and cuts on it to ~0 near the cut-out
# left the hand-back a near-zero torque (the bike crept)
DEEP_V_FACTOR = 2.0
WO_SETPOINT, WO_PHASE, WO_TORQUE_LIMIT, WO_TORQUE_BOOST = range(4)
WO_SIZE = 4


class WheelStep(NamedTuple):
    setpoint: float
    friction: FrictionEstimate
    phase: int            # setpoint_policy.SEARCH / TRACK (SEARCH with policy 'scenario')
    # after a detected drop of mu, or as the slip passes lambda* + dump_slip: 0.8 x the
    # torque the road carries at this sample, ``r Fz mu`` (the controller's integrator is
    # cut to it: its rate limit V would take ~0.1-0.3 s to get there, long enough to lock
    # the wheel); NaN otherwise
    torque_limit: float = float("nan")
    # brake apply (pre-fill): torque to add to the controller's integrator at this sample
    torque_boost: float = 0.0


@njit
def wheel_step(fp, fs, bank, fo, pp, ps, wp, ws, w, valid, v_hat, a_hat, T_cmd_prev,
               active, scenario_setpoint, pitch_acc, wo):
    """Steps 2-3 of the module docstring for one wheel into ``wo`` (layout ``WO_*``):
    the friction estimate (``fo``), lambda*, the policy phase, the torque limit after a
    detected mu drop (NaN otherwise) and the pre-fill torque of this sample."""
    # the jump test is armed once the search has ended, or once the fit has ARM_SAMPLES
    # of data in a search that cannot end: with the front held by the rear-lift guard the
    # slip never passes the target (the peak is out of reach), and the fit of the
    # operating point is all a jump test needs
    armed = ps[PS_PHASE] == TRACK or (fo[FO_SAMPLES] >= ARM_SAMPLES
                                      and ps[PS_WAITING] == 0.0 and ps[PS_JUMPS] == 0.0)
    friction_step(fp, fs, bank, fo, w, v_hat, a_hat, valid, T_cmd_prev,
                  armed, wp[WP_V_MIN], pitch_acc)
    wo[WO_TORQUE_LIMIT] = math.nan
    wo[WO_TORQUE_BOOST] = 0.0
    if wp[WP_AUTO] == 0.0:
        wo[WO_SETPOINT] = scenario_setpoint
        wo[WO_PHASE] = ps[PS_PHASE]
        return
    sp = policy_step(pp, ps, fo, active)
    if ps[PS_RESTART_FIT] != 0.0:
        ps[PS_RESTART_FIT] = 0.0
        friction_restart(fs, bank)
    if fo[FO_JUMP] != 0.0 and fo[FO_RESIDUAL] < 0.0:
        wo[WO_TORQUE_LIMIT] = DUMP_FACTOR * fp[FP_R] * friction_load(fp, a_hat, pitch_acc) \
            * fo[FO_MU]
    if wp[WP_DUMP_SLIP] > 0.0:
        # deep-slip dump (the slip threshold and "reduce until the wheel re-accelerates"
        # of a rule-based ABS): a wheel this far past lambda* is past the friction peak
        # of any road and heading for a lock (a mu drop the jump test has not declared,
        # or cut to a measured mu that still lags the new road through the tyre's
        # relaxation); while the slip is beyond the threshold and still growing, the
        # torque is cut to 0.8 x what the tyre carries at this sample
        deep = False
        if active and valid:
            slip_now = (v_hat - w * fp[FP_R]) / v_hat
            ws[WS_SLIP_LP] += (slip_now - ws[WS_SLIP_LP]) / DEEP_FILTER
            deep = ws[WS_SLIP_LP] > sp + wp[WP_DUMP_SLIP]
        else:
            ws[WS_SLIP_LP] = 0.0
        ws[WS_DEEP_N] = ws[WS_DEEP_N] + 1.0 if deep else 0.0
        if ws[WS_DEEP_N] >= DEEP_HOLD and ws[WS_SLIP_LP] > ws[WS_DEEP]:
            mu = fo[FO_MU]
            if math.isfinite(mu) and v_hat > DEEP_V_FACTOR * wp[WP_V_MIN]:
                cut = DUMP_FACTOR * fp[FP_R] * friction_load(fp, a_hat, pitch_acc) * mu
            else:
                # no force measured, or near the cut-out: the applied torque (a wheel
                # whose slip grows carries less than it)
                cut = DUMP_FACTOR * fs[FS_T]
            lim = wo[WO_TORQUE_LIMIT]
            wo[WO_TORQUE_LIMIT] = cut if not lim <= cut else lim
        if ws[WS_DEEP_N] >= DEEP_HOLD:
            ws[WS_DEEP] = max(ws[WS_DEEP], ws[WS_SLIP_LP])
        elif not deep:
            ws[WS_DEEP] = 0.0
    if ws[WS_APPLYING] != 0.0:
        # first application (the first search): push the torque up whenever the slip
        # is more than PREFILL_BAND below lambda*, i.e. the search ramp is waiting for
        # the torque (the law's own rate V takes 0.3-0.5 s to a flat curve's peak
        # torque); the slip controller alone once the search has ended
        # the fitted slip; without a fit this sample (an unloaded rear, whose fit is
        # skipped) the measured one - 0 there pushed a locked rear to T_max
        if fo[FO_UPDATED] != 0.0:
            slip = fo[FO_SLIP]
        elif valid and v_hat > 0.0 and math.isfinite(w):
            slip = (v_hat - w * fp[FP_R]) / v_hat
        else:
            slip = 0.0
        # and not on a wheel whose estimated load is below the fit's floor (a rear
        # nearly lifted by the front brake): its fit is skipped, so the search ramp is
        # not waiting for the torque, and the tyre carries a few tens of N m, which the
        # boost overshoots within a few samples (the limit cycle it pumps locked the
        # rear at 3-8 m/s)
        # with ``prefill_fit_end`` it also ends once the fit's own end test is met while
        # the search's evidence test goes on: the pre-fill's overshoot past the young
        # fit's target, pushed on through the longer search, locked light rears
        if ps[PS_JUMPS] != 0.0 or ps[PS_PHASE] == TRACK \
                or (wp[WP_PREFILL_FIT] != 0.0 and ps[PS_FIT_END] != 0.0):
            ws[WS_APPLYING] = 0.0
        elif active and slip < sp - PREFILL_BAND \
                and not friction_load(fp, a_hat, pitch_acc) < fp[FP_FZ_MIN]:
            wo[WO_TORQUE_BOOST] = wp[WP_BOOST_STEP]
    wo[WO_SETPOINT] = sp
    wo[WO_PHASE] = ps[PS_PHASE]


class WheelEstimation:
    def __init__(self, config: EstimationConfig | None, wheel: str, vehicle, dt: float,
                 cutout_speed: float = 3.0):
        self.config = config or EstimationConfig()
        self.friction = FrictionEstimator(self.config, wheel, vehicle, dt)
        self.policy = AutoSetpoint(self.config, dt, front=wheel == "front")
        self.auto = self.config.setpoint_policy == "auto"
        self.v_min = float(cutout_speed)
        self.boost_step = self.config.prefill_rate * float(dt)
        self.wp = np.array([1.0 if self.auto else 0.0, self.v_min, self.boost_step,
                            self.config.dump_slip,
                            1.0 if self.config.prefill_fit_end else 0.0])
        self.ws = np.zeros(WS_SIZE)
        self.wo = np.zeros(WO_SIZE)
        self.reset()

    def reset(self) -> None:
        self.friction.reset()
        self.policy.reset()
        self.ws[WS_APPLYING] = 1.0 if self.boost_step > 0.0 else 0.0
        self.ws[WS_DEEP] = self.ws[WS_SLIP_LP] = self.ws[WS_DEEP_N] = 0.0

    applying = property(lambda self: bool(self.ws[WS_APPLYING]),
                        doc="the first application's pre-fill is still on")

    def arrays(self) -> tuple:
        """``(fp, fs, bank, fo, pp, ps, wp, ws, wo)`` of :func:`wheel_step` (live: the
        compiled loop advances this object's state)."""
        f, p = self.friction, self.policy
        return f.fp, f.fs, f.bank, f.fo, p.pp, p.ps, self.wp, self.ws, self.wo

    def step(self, w: float, valid: bool, v_hat: float, a_hat: float, T_cmd_prev: float,
             active: bool, scenario_setpoint: float, pitch_acc: float = 0.0) -> WheelStep:
        wo = self.wo
        wheel_step(*self.arrays()[:8], float(w), bool(valid), float(v_hat), float(a_hat),
                   float(T_cmd_prev), bool(active), float(scenario_setpoint),
                   float(pitch_acc), wo)
        setpoint, phase, limit, boost = wo.tolist()
        return WheelStep(setpoint, friction_estimate(self.friction.fo), int(phase), limit,
                         boost)


def make_speed_estimator(config: EstimationConfig | None, vehicle, dt: float) -> SpeedEstimator:
    return SpeedEstimator(config, vehicle.r_f, vehicle.r_r, dt, vehicle.g)
