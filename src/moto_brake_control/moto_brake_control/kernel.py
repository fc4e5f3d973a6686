"""The slip controller's sample as one compiled function: :func:`controller_step`.

The procedure of :mod:`moto_brake_control.controller` (input check, cut-out, slip and s
(29), Levant (12), region, law (3)/(13)-(16)/(18), clamped torque integrator), written on
two arrays so that the offline closed loop (``moto_brake_eval.loop_kernel``) and the
:class:`~moto_brake_control.controller.SlipController` of a ROS node run the same machine
code: ``cp`` holds the parameters (:func:`params`, layout ``C_*``), ``cs`` the state
between samples (layout ``S_*``), ``out`` receives the :class:`ControlOutput` fields
(layout ``O_*``). The equations are the compiled functions of ``sosm``,
``differentiator`` and ``partition``.
"""
from __future__ import annotations

import math

import numpy as np

from moto_brake_jit import njit

from .differentiator import levant_step
from .partition import box_region, speed_region
from .sosm import (BETA, extremum_step, outer_control, outer_extremum, outer_init_control,
                   suboptimal)

# codes shared with moto_brake_msgs (BrakeTorqueCommand.MODE_*, SlipControllerState.*)
MODE_IDLE, MODE_ACTIVE, MODE_CUTOUT, MODE_FAILSAFE = 0, 1, 2, 3
PHASE_IDLE, PHASE_INIT, PHASE_OUTER, PHASE_SOSM, PHASE_CUTOUT, PHASE_FAILSAFE = range(6)
FAULT_NONE, FAULT_STALE, FAULT_INVALID, FAULT_NAN, FAULT_SATURATED = 0, 1, 2, 4, 8
V_EPS = 0.1  # m/s: below this slip is reported as 0 (never used for control: cut-out is higher)
MAX_REGIONS = 16
# the deep-slip decay of the hold never takes it below this fraction of the torque handed
# back: the wheel's slip at walking pace is mostly its speed noise and the lock of the
# last metres, and a hold decayed to 0 leaves the bike rolling (no rolling resistance)
HANDBACK_FLOOR = 0.5
PARTITION_NONE, PARTITION_SPEED, PARTITION_BOX = 0, 1, 2

# cp: parameters
(C_TMAX, C_R, C_DT, C_KIND, C_NREG, C_HYST, C_OB1, C_OB2, C_BOX_OUTER, C_G0, C_G1, C_G11,
 C_G21, C_F10, C_F1Z1, C_F1Z2, C_NU, C_ETA, C_PI, C_VOFF, C_VON, C_RELEASE, C_RELSTEP,
 C_STEPTHR, C_HOLD, C_HANDBACK, C_HANDBACK_KEEP, C_HANDBACK_SLIP) = range(28)
C_V = 28                        # V_i, MAX_REGIONS entries
C_ALPHA = C_V + MAX_REGIONS     # alpha*_i
C_LIM1 = C_ALPHA + MAX_REGIONS  # speed thresholds, or the boxes' z1 limits
C_LIM2 = C_LIM1 + MAX_REGIONS   # the boxes' z2 limits
C_SIZE = C_LIM2 + MAX_REGIONS
# cs: state between samples
(S_T, S_MODE, S_PHASE, S_REGION, S_SWITCHES, S_LAST_SP, S_INVALID_T, S_ZETA, S_NU1, S_Z2,
 S_DIFF_INIT, S_ZMAX, S_LAST_SIGN, S_EXT_COUNT, S_O_Z10, S_O_FIRST, S_O_VM, S_O_BETA,
 S_O_Z1M, S_BAND_LAST, S_TMEAN, S_RIDER, S_HELD, S_HANDED) = range(24)
S_SIZE = 24
# out: the ControlOutput fields in their order
(O_TORQUE, O_SLIP, O_S, O_S_DOT, O_ZMAX, O_ALPHA, O_V, O_REGION, O_PHASE, O_MODE, O_FLAGS,
 O_RATE, O_SWITCHES, O_SETPOINT) = range(14)
O_SIZE = 14


def params(config, wheel: str, dt: float, wheel_radius: float) -> np.ndarray:
    """``cp`` of one wheel's controller from a (validated) ``ControllerConfig``."""
    n = config.n_regions
    if n > MAX_REGIONS:
        raise ValueError(f"{n} regions: the compiled controller takes at most {MAX_REGIONS}")
    w = config.wheel(wheel)
    cp = np.zeros(C_SIZE)
    cp[C_TMAX], cp[C_R], cp[C_DT], cp[C_NREG] = w.T_max, wheel_radius, dt, n
    alpha = [float(x) for x in w.alpha_star]
    alpha = alpha if len(alpha) == n else alpha * n
    cp[C_V:C_V + n] = [float(x) for x in w.V][:n]
    cp[C_ALPHA:C_ALPHA + n] = alpha[:n]
    if config.controller == "sosm":
        cp[C_KIND] = PARTITION_NONE
    elif config.partition == "box":
        cp[C_KIND], cp[C_BOX_OUTER] = PARTITION_BOX, 1.0
        cp[C_LIM1:C_LIM1 + n - 1] = config.boxes_z1
        cp[C_LIM2:C_LIM2 + n - 1] = config.boxes_z2
    else:
        cp[C_KIND] = PARTITION_SPEED
        cp[C_LIM1:C_LIM1 + n - 1] = config.speed_bands
        cp[C_HYST] = config.speed_band_hysteresis
    cp[C_OB1], cp[C_OB2] = config.outer_box_z1, config.outer_box_z2
    d = config.differentiator
    cp[C_G0] = 1.5 * math.sqrt(d.L) if not d.g0 else float(d.g0)
    cp[C_G1] = 1.1 * d.L if not d.g1 else float(d.g1)
    o = w.outer
    cp[C_G11], cp[C_G21], cp[C_NU], cp[C_ETA], cp[C_PI] = o.G11, o.G21, o.nu, o.eta, o.pi
    cp[C_F10], cp[C_F1Z1], cp[C_F1Z2] = o.F1
    cp[C_VOFF] = config.cutout_speed
    cp[C_VON] = config.cutout_speed + config.cutout_hysteresis
    cp[C_RELEASE] = 1.0 if config.cutout_mode == "release" else 0.0
    cp[C_RELSTEP] = float(config.release_rate) * dt
    cp[C_STEPTHR] = config.setpoint_step
    cp[C_HOLD] = config.invalid_hold_time
    cp[C_HANDBACK] = handback_coefficient(config.handback_time, dt)
    cp[C_HANDBACK_KEEP] = 1.0 - config.handback_margin
    cp[C_HANDBACK_SLIP] = config.handback_slip
    return cp


def handback_coefficient(handback_time: float, dt: float) -> float:
    """Per-sample weight of the torque mean handed back at the cut-out: a first-order
    low-pass with time constant ``handback_time`` (the mean of about the last 100 ms)."""
    return 1.0 - math.exp(-dt / handback_time) if handback_time > 0.0 else 1.0


@njit
def track_mean(mean, torque, c):
    """One sample of the torque mean the cut-out hands back (low-pass weight ``c``)."""
    return mean + c * (torque - mean)


@njit
def rider_limit(torque, rider):
    """The ABS only ever reduces the rider's demand (NaN: no rider, nothing to limit)."""
    return min(torque, rider) if rider == rider else torque


@njit
def handback_torque(entering, held, mean, rider, release, release_step, keep, deep, decay,
                    handed):
    """Torque below the cut-out speed: the rider's demand where there is one; else, on
    entering, ``keep`` (= 1 - ``handback_margin``) x the recent mean (never one sample of
    the limit cycle), then held - or ramped to 0 by ``release_step`` per sample with
    ``cutout_mode = release``. While the wheel slips ``deep`` (slip beyond
    ``handback_slip``) the held torque falls by the weight ``decay`` per sample (time
    constant ``handback_time``) towards ``HANDBACK_FLOOR`` x ``handed`` (the torque
    handed back), and stays where the wheel recovers.

    Why: slip control holds the wheel at the road's largest force, so the mean of its
    limit cycle is about the most the road carries (more while the wheel was losing
    speed, as it does on ice at low speed). Held constant, any excess - noise, a speed
    estimate that reads low and cuts out early, a road without a peak (ice: mu
    saturates) - decelerates the wheel slowly into a lock; the margin and the decay
    while it slips deep leave it on the rising side of the curve, with a torque > 0
    (the bike still stops)."""
    if rider == rider:
        return max(rider, 0.0)
    if release != 0.0:
        return max(0.0, held - release_step)
    if entering:
        return keep * mean
    return held - decay * (held - HANDBACK_FLOOR * handed) if deep else held


def initial_state() -> np.ndarray:
    """``cs`` of a new controller: the outer law entered at z1 = 0, then :func:`reset`."""
    cs = np.zeros(S_SIZE)
    outer_enter(cs, 0.0)
    reset(cs, 0.0, math.inf)
    cs[S_RIDER] = math.nan    # no rider's demand unless one is set (SlipController.step)
    return cs


@njit
def reset(cs, torque, T_max):
    """Back to the state before the first sample (IDLE), torque integrator at ``torque``.

    The outer law's memory is left as it is (it is entered afresh before it is used)."""
    cs[S_T] = min(max(torque, 0.0), T_max)
    cs[S_TMEAN] = cs[S_T]
    cs[S_HELD] = cs[S_T]
    cs[S_HANDED] = cs[S_T]
    cs[S_MODE] = MODE_IDLE
    cs[S_PHASE] = PHASE_IDLE
    cs[S_REGION] = 0
    cs[S_SWITCHES] = 0
    cs[S_LAST_SP] = math.nan
    cs[S_INVALID_T] = 0.0
    # differentiator: not initialised (its first update takes the measurement)
    cs[S_ZETA] = 0.0
    cs[S_NU1] = 0.0
    cs[S_Z2] = 0.0
    cs[S_DIFF_INIT] = 0.0
    _restart_extremum(cs, 0.0)
    cs[S_BAND_LAST] = -1


@njit
def _restart_extremum(cs, z1):
    cs[S_ZMAX] = z1
    cs[S_LAST_SIGN] = 0
    cs[S_EXT_COUNT] = 0


@njit
def outer_enter(cs, z1):
    """Start the initialisation phase (13) with z1(0) = z1."""
    cs[S_O_Z10] = z1
    cs[S_O_FIRST] = 1.0
    cs[S_O_VM] = 0.0
    cs[S_O_BETA] = BETA
    cs[S_O_Z1M] = z1


@njit
def _emit(out, torque, slip, s, s_dot, z_max, alpha, V, region, phase, mode, flags, rate,
          switches, setpoint):
    out[O_TORQUE] = torque
    out[O_SLIP] = slip
    out[O_S] = s
    out[O_S_DOT] = s_dot
    out[O_ZMAX] = z_max
    out[O_ALPHA] = alpha
    out[O_V] = V
    out[O_REGION] = region
    out[O_PHASE] = phase
    out[O_MODE] = mode
    out[O_FLAGS] = flags
    out[O_RATE] = rate
    out[O_SWITCHES] = switches
    out[O_SETPOINT] = setpoint


@njit
def controller_step(cp, cs, wheel_speed, vehicle_speed, slip_setpoint, valid, out):
    """Answer one sensor sample: the torque to hold over the next period into ``out``."""
    dt = cp[C_DT]
    if not (valid and math.isfinite(wheel_speed) and math.isfinite(vehicle_speed)
            and math.isfinite(slip_setpoint)):
        _failsafe(cp, cs, wheel_speed, vehicle_speed, slip_setpoint, valid, out)
        return
    v = vehicle_speed
    lam = (v - wheel_speed * cp[C_R]) / v if v > V_EPS else 0.0
    s = lam - slip_setpoint
    mode = int(cs[S_MODE])
    if mode == MODE_ACTIVE:
        if v < cp[C_VOFF]:
            _cutout(cp, cs, lam, s, slip_setpoint, out)
            return
    elif v > cp[C_VON]:
        # activation: differentiator at (s, 0), this sample an extremum (z_max := s)
        cs[S_MODE] = MODE_ACTIVE
        cs[S_PHASE] = PHASE_SOSM
        cs[S_TMEAN] = cs[S_T]
        cs[S_DIFF_INIT] = 1.0
        cs[S_ZETA] = s
        cs[S_NU1] = 0.0
        cs[S_Z2] = 0.0
        _restart_extremum(cs, s)
        cs[S_LAST_SP] = slip_setpoint
    else:
        _cutout(cp, cs, lam, s, slip_setpoint, out)
        return
    cs[S_INVALID_T] = 0.0

    last = cs[S_LAST_SP]
    if slip_setpoint != last:
        jump = slip_setpoint - last
        if abs(jump) > cp[C_STEPTHR]:
            cs[S_ZETA] += -jump           # shift the differentiator by the jump in s
            _restart_extremum(cs, s)
            phase = int(cs[S_PHASE])
            if phase == PHASE_INIT or phase == PHASE_OUTER:
                outer_enter(cs, s)
                cs[S_PHASE] = PHASE_INIT
        cs[S_LAST_SP] = slip_setpoint
    if cs[S_DIFF_INIT] == 0.0:
        cs[S_ZETA] = s
        cs[S_DIFF_INIT] = 1.0
    z2, zeta, nu1 = levant_step(cs[S_ZETA], cs[S_NU1], s, cp[C_G0], cp[C_G1], dt)
    cs[S_ZETA] = zeta
    cs[S_NU1] = nu1
    cs[S_Z2] = z2
    found, sign = extremum_step(int(cs[S_LAST_SIGN]), z2)
    cs[S_LAST_SIGN] = sign
    if found:
        cs[S_ZMAX] = s
        cs[S_EXT_COUNT] += 1

    kind = int(cp[C_KIND])
    nlim = int(cp[C_NREG]) - 1
    if kind == PARTITION_SPEED:
        region = speed_region(v, cp[C_LIM1:C_LIM1 + nlim], cp[C_HYST], int(cs[S_BAND_LAST]))
        cs[S_BAND_LAST] = region
    elif kind == PARTITION_BOX:
        region = box_region(s, z2, cp[C_LIM1:C_LIM1 + nlim], cp[C_LIM2:C_LIM2 + nlim])
    else:
        region = 0
    if region != int(cs[S_REGION]):
        cs[S_SWITCHES] += 1
        cs[S_REGION] = region
    ob1, ob2 = cp[C_OB1], cp[C_OB2]
    outer = (cp[C_BOX_OUTER] != 0.0 and region == 0) or \
        (ob1 > 0.0 and abs(s) > ob1) or (ob2 > 0.0 and abs(z2) > ob2)
    if outer:
        phase = int(cs[S_PHASE])
        if phase != PHASE_INIT and phase != PHASE_OUTER:
            outer_enter(cs, s)
            cs[S_PHASE] = PHASE_INIT
        elif found:
            V_M, beta_j = outer_extremum(cp[C_G11], cp[C_G21], cp[C_F10], cp[C_F1Z1],
                                         cp[C_F1Z2], cp[C_ETA], cp[C_PI], s)
            cs[S_O_VM] = V_M
            cs[S_O_BETA] = beta_j
            cs[S_O_Z1M] = s
            cs[S_PHASE] = PHASE_OUTER
        if int(cs[S_PHASE]) == PHASE_INIT:
            first = cs[S_O_FIRST] != 0.0
            cs[S_O_FIRST] = 0.0
            u = outer_init_control(cp[C_G11], cp[C_F10], cp[C_F1Z1], cp[C_F1Z2], cp[C_NU],
                                   cs[S_O_Z10], first, s, z2)
        else:
            u = outer_control(cs[S_O_VM], cs[S_O_BETA], cs[S_O_Z1M], s)
        alpha = 1.0
        gain = abs(u)
        z_max = cs[S_O_Z1M]
    else:
        cs[S_PHASE] = PHASE_SOSM
        gain = cp[C_V + region]
        z_max = cs[S_ZMAX]
        u, alpha = suboptimal(s, z_max, gain, cp[C_ALPHA + region])

    T = cs[S_T] + u * dt
    flags = 0
    T_max = rider_limit(cp[C_TMAX], cs[S_RIDER])
    if T <= 0.0:
        T = 0.0
        flags = FAULT_SATURATED
    elif T >= T_max:
        T = max(T_max, 0.0)
        flags = FAULT_SATURATED
    cs[S_T] = T
    cs[S_TMEAN] = track_mean(cs[S_TMEAN], T, cp[C_HANDBACK])
    _emit(out, T, lam, s, z2, z_max, alpha, gain, region, cs[S_PHASE], MODE_ACTIVE, flags, u,
          cs[S_SWITCHES], slip_setpoint)


@njit
def _cutout(cp, cs, lam, s, setpoint, out):
    entering = int(cs[S_MODE]) == MODE_ACTIVE
    cs[S_MODE] = MODE_CUTOUT
    cs[S_PHASE] = PHASE_CUTOUT
    cs[S_INVALID_T] = 0.0
    # the held torque is the cut-out's own (S_HELD): the estimators' caps of the active
    # law (mu-drop cut, deep-slip dump) act on S_T and would turn the hold into samples
    # of a friction fit at walking pace
    held = cs[S_T] if cp[C_RELEASE] != 0.0 else cs[S_HELD]
    cs[S_HELD] = min(max(handback_torque(entering, held, cs[S_TMEAN], cs[S_RIDER],
                                         cp[C_RELEASE], cp[C_RELSTEP], cp[C_HANDBACK_KEEP],
                                         lam > cp[C_HANDBACK_SLIP], cp[C_HANDBACK],
                                         cs[S_HANDED]), 0.0),
                     cp[C_TMAX])
    if entering:
        cs[S_HANDED] = cs[S_HELD]
    cs[S_T] = cs[S_HELD]
    _emit(out, cs[S_T], lam, s, 0.0, cs[S_ZMAX], 1.0, 0.0, cs[S_REGION], PHASE_CUTOUT,
          MODE_CUTOUT, 0, 0.0, cs[S_SWITCHES], setpoint)


@njit
def _failsafe(cp, cs, w, v, setpoint, valid, out):
    flags = FAULT_INVALID if not valid else 0
    if not (math.isfinite(w) and math.isfinite(v) and math.isfinite(setpoint)):
        flags |= FAULT_NAN
    cs[S_INVALID_T] += cp[C_DT]
    if cs[S_INVALID_T] > cp[C_HOLD]:
        cs[S_T] = max(0.0, cs[S_T] - cp[C_RELSTEP])
    cs[S_HELD] = cs[S_T]      # a cut-out after the fail-safe holds what it left
    cs[S_HANDED] = cs[S_T]
    # leaving fail-safe re-activates through the activation (v above v_on) or cut-out
    if int(cs[S_MODE]) != MODE_CUTOUT:
        cs[S_MODE] = MODE_FAILSAFE
        cs[S_PHASE] = PHASE_FAILSAFE
    _emit(out, cs[S_T], math.nan, math.nan, 0.0, cs[S_ZMAX], 1.0, 0.0, cs[S_REGION],
          cs[S_PHASE], cs[S_MODE], flags, 0.0, cs[S_SWITCHES], setpoint)
