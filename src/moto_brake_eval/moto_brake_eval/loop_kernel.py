"""The offline closed loop as one compiled function (template of one module per model variant).

:func:`closed_loop` is the sample protocol of ``closed_loop.run_offline`` (sensors of x_k ->
both controllers -> the model holds the commands over [t_k, t_k + dt)) on the arrays of the
simulator's and the controllers' objects, writing ``rec[j, k]``: column j of ``COLUMNS``
(one contiguous array per column, what the record and the metrics read), sample k. It
calls the same compiled functions the objects call one sample at a time (the model
variant's ``advance``/``outputs``, ``sensor_measure``, ``profile_value``,
``controller_step``), so both give the same floats; the lockstep ROS run does the latter.

With ``estimation`` != ``EST_NONE`` the sample also runs the IMU (``imu_measure``), the
speed estimator (``speed_step``) and each wheel's friction estimation / set-point policy /
pre-fill (``wheel_step``) and the rear-lift guard (``guard_step``) between the sensors and
the controllers, in the order of ``moto_brake_control.estimation`` (what
``closed_loop._run_estimated`` does sample by sample), and writes the estimation columns
too (``N_COLUMNS_EST``). The rider's demand (the scenario's ``rider`` profiles) reaches the
controllers as ``SlipController.step``'s ``rider`` does.

The model variant is bound by :func:`loop_module`: it imports this file's text as a module
with the ``VARIANT`` line below replaced by an import of the variant's module (numba caches
compiled code per file, and a function passed as an argument is not cached).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from moto_brake_control.estimation import (WO_PHASE, WO_SETPOINT, WO_SIZE, WO_TORQUE_BOOST,
                                           WO_TORQUE_LIMIT, wheel_step)
from moto_brake_control.friction_estimator import (FO_JUMP, FO_MU, FO_PEAK_SLIP, FO_TARGET)
from moto_brake_control.kernel import (C_TMAX, O_ALPHA, O_MODE, O_PHASE, O_REGION, O_S,
                                       O_S_DOT, O_SIZE, O_SLIP, O_TORQUE, O_V, O_ZMAX,
                                       S_RIDER, S_T, controller_step)
from moto_brake_control.lift_guard import GP_ENABLED, GP_SIZE, GS_SIZE, guard_step
from moto_brake_control.speed_estimator import (SO_A, SO_PITCH, SO_PITCH_ACC, SO_SIZE, SO_V,
                                                speed_step)
from moto_brake_jit import njit
from moto_brake_sim.kernel import (LIFT, LOCKF, LOCKR, NEV, SEGF, SEGR, STOPPED, TBF, TBR,
                                   enter_segments)
from moto_brake_sim.scenario import profile_value
from moto_brake_sim.sensors import imu_measure, sensor_measure

model_advance = model_outputs = None  # VARIANT: loop_module() binds the model variant here

N_COLUMNS = 36          # closed_loop.COLUMNS up to the estimation columns
N_COLUMNS_EST = 47      # all of closed_loop.COLUMNS
# estimation: none (measured speed, scenario set-points), estimators with the measured
# speed for the controllers, estimators with the estimated speed
EST_NONE, EST_MEASURED_SPEED, EST_ESTIMATED_SPEED = 0, 1, 2
STATUS_OK, STATUS_COMMAND_NOT_FINITE, STATUS_STATE_NOT_FINITE = 0, 1, 2


@njit
def closed_loop(*args):
    """``_closed_loop(*args, scratch...)`` with the per-sample scratch arrays allocated here
    (the loop itself allocates nothing, so it runs without reference counting)."""
    return _closed_loop(*args, np.empty(O_SIZE), np.empty(O_SIZE), np.empty(6), np.empty(4),
                        np.empty(SO_SIZE))


# no reference counting: the loop and what it calls only index the arrays they are given
# (borrowed from the caller for the call) and allocate none; the count's atomic increment
# and decrement per array argument of every call were a quarter of an estimated run's CPU
@njit(refcount=False)
def _closed_loop(k0, k_max, stop_time, dt, n_sub, hs, eh, e1, T_max_f, T_max_r,
                dbuf, y, ist, ev, P, starts, wheelbase,
                sp, windows, ring, line, held, si, noise,
                spf_t, spf_v, spr_t, spr_v,
                cpf, csf, cpr, csr, rec,
                estimation, v_cut, l_r, l_f, imu, speed, wheel_f, wheel_r,
                jumps_v, jump_first, jst, guard, rider, tprev, outf, outr, meas, imo, so):
    """Run from sample ``k0`` until the vehicle stopped, sample ``k_max`` or ``t >
    stop_time``; returns ``(next sample, status)`` (``STATUS_*``; on an error the failing
    sample is the last one written). ``noise`` and the IMU's noise table hold
    the draws of samples ``k0, k0 + 1, ...`` (or one zero row: no noise), so a run goes
    in chunks, each call going on where the last one stopped (``tprev``: both wheels'
    last command, for the estimators, kept between the calls).

    Estimation (``estimation`` = ``EST_*``): ``imu = (ip, iw, iline, ifs, isi, noise)``
    (``ImuModel.arrays`` + its noise table), ``speed = (sp, ss)`` (``SpeedEstimator``),
    ``wheel_* = WheelEstimation.arrays()``; ``v_cut``: the controllers' cut-out speed
    (below it the wheels' estimation is not ``active``); ``l_r, l_f``: the CoG position
    (the IMU's heave rate, the front contact of a speed jump). Unused (any arrays of
    those types) with ``EST_NONE``. ``guard = (gp, gs)``: the front wheel's
    ``LiftGuard`` arrays (``gp[GP_ENABLED]`` 0: none). ``rider = (tf, vf, tr, vr)``: the
    rider's demand profiles (``Profile.arrays``; empty arrays: no rider, NaN).

    Speed jumps (``Simulation._speed_jump``): below ``jumps_v[j]`` (falling) the road of
    segment ``jump_first + j`` starts under the front wheel; those segments are in ``P``
    and ``starts`` from the beginning, at ``inf``. A jump puts its start at the front
    contact and every later start of the segments before it there too (zero length:
    the profile of the stepwise run, ``kept + (x_front, road)``, to ``segment_index``);
    ``jst[0]``: the next jump (the caller reads it back)."""
    # the tuples' arrays unpacked once (not an item of a tuple per sample)
    fp_f, fs_f, bank_f, fo_f, pp_f, ps_f, wp_f, ws_f, wo_f = wheel_f
    fp_r, fs_r, bank_r, fo_r, pp_r, ps_r, wp_r, ws_r, wo_r = wheel_r
    ip, iw, iline, ifs, isi, inoise = imu
    sp_s, ss_s = speed
    last_inoise = inoise.shape[0] - 1
    Tprev_f = tprev[0]
    Tprev_r = tprev[1]
    k = k0
    status = STATUS_OK
    last_noise = noise.shape[0] - 1
    gp = guard[0]
    gs = guard[1]
    guarded = gp[GP_ENABLED] != 0.0
    rdf_t, rdf_v, rdr_t, rdr_v = rider
    while ist[STOPPED] == 0 and k < k_max:
        t = k * dt
        if t > stop_time:
            break
        sensor_measure(sp, windows, ring, line, held, si, noise[min(k - k0, last_noise)], t,
                       y[2], y[3], y[0], y[10], y[11], meas)
        set_f = profile_value(spf_t, spf_v, t)
        set_r = profile_value(spr_t, spr_v, t)
        dv, _, _, _, _, slip_f, slip_r, _, _ = model_outputs(y, P[ist[SEGF], ist[SEGR]], ist)
        v_ctl = meas[2]
        valid_v = meas[5] != 0.0
        if estimation != EST_NONE:
            # VehicleState.pitch, pitch_rate, heave_rate of x_k
            imu_measure(ip, iw, iline, ifs, isi, inoise[min(k - k0, last_inoise)],
                        t, dv, (y[6] - y[8]) / wheelbase, (y[7] - y[9]) / wheelbase,
                        (l_r * y[7] + l_f * y[9]) / wheelbase, imo)
            speed_step(sp_s, ss_s, meas[0], meas[1], meas[3] != 0.0, meas[4] != 0.0,
                       imo[0], imo[2], imo[3] != 0.0, imo[1], so)
            if estimation == EST_ESTIMATED_SPEED:
                v_ctl = so[SO_V]
                valid_v = math.isfinite(v_ctl)
            active = valid_v and v_ctl > v_cut
            wheel_step(fp_f, fs_f, bank_f, fo_f, pp_f, ps_f, wp_f, ws_f, meas[0],
                       meas[3] != 0.0, v_ctl, so[SO_A], Tprev_f, active, set_f,
                       so[SO_PITCH_ACC], wo_f)
            wheel_step(fp_r, fs_r, bank_r, fo_r, pp_r, ps_r, wp_r, ws_r, meas[1],
                       meas[4] != 0.0, v_ctl, so[SO_A], Tprev_r, active, set_r,
                       so[SO_PITCH_ACC], wo_r)
            if wo_f[WO_TORQUE_BOOST] != 0.0:
                csf[S_T] = min(csf[S_T] + wo_f[WO_TORQUE_BOOST], cpf[C_TMAX])
            if wo_r[WO_TORQUE_BOOST] != 0.0:
                csr[S_T] = min(csr[S_T] + wo_r[WO_TORQUE_BOOST], cpr[C_TMAX])
            if wo_f[WO_TORQUE_LIMIT] == wo_f[WO_TORQUE_LIMIT]:   # a mu drop under the wheel
                csf[S_T] = min(csf[S_T], wo_f[WO_TORQUE_LIMIT])
            if wo_r[WO_TORQUE_LIMIT] == wo_r[WO_TORQUE_LIMIT]:
                csr[S_T] = min(csr[S_T], wo_r[WO_TORQUE_LIMIT])
            if guarded:
                csf[S_T] = min(csf[S_T], guard_step(gp, gs, so[SO_A], so[SO_PITCH], Tprev_f,
                                                    so[SO_PITCH_ACC]))
            set_f = wo_f[WO_SETPOINT]
            set_r = wo_r[WO_SETPOINT]
        # SlipController.step(..., rider) of each wheel
        csf[S_RIDER] = profile_value(rdf_t, rdf_v, t) if rdf_t.shape[0] else math.nan
        csr[S_RIDER] = profile_value(rdr_t, rdr_v, t) if rdr_t.shape[0] else math.nan
        controller_step(cpf, csf, meas[0], v_ctl, set_f, meas[3] != 0.0 and valid_v, outf)
        controller_step(cpr, csr, meas[1], v_ctl, set_r, meas[4] != 0.0 and valid_v, outr)
        # the order of closed_loop.COLUMNS, written in place (no view per sample)
        rec[0, k] = t
        rec[1, k] = k
        rec[2, k] = y[0]
        rec[3, k] = y[1]
        rec[4, k] = dv
        rec[5, k] = slip_f
        rec[6, k] = slip_r
        rec[7, k] = outf[O_SLIP]
        rec[8, k] = outr[O_SLIP]
        rec[9, k] = set_f
        rec[10, k] = set_r
        rec[11, k] = outf[O_S]
        rec[12, k] = outr[O_S]
        rec[13, k] = outf[O_S_DOT]
        rec[14, k] = outr[O_S_DOT]
        rec[15, k] = outf[O_TORQUE]
        rec[16, k] = outr[O_TORQUE]
        rec[17, k] = y[TBF]
        rec[18, k] = y[TBR]
        rec[19, k] = outf[O_MODE]
        rec[20, k] = outr[O_MODE]
        rec[21, k] = outf[O_PHASE]
        rec[22, k] = outr[O_PHASE]
        rec[23, k] = outf[O_REGION]
        rec[24, k] = outr[O_REGION]
        rec[25, k] = ist[LOCKF]
        rec[26, k] = ist[LOCKR]
        rec[27, k] = ist[LIFT]
        rec[28, k] = outf[O_ZMAX]
        rec[29, k] = outr[O_ZMAX]
        rec[30, k] = outf[O_ALPHA]
        rec[31, k] = outr[O_ALPHA]
        rec[32, k] = outf[O_V]
        rec[33, k] = outr[O_V]
        rec[34, k] = (y[6] - y[8]) / wheelbase   # pitch, as VehicleState.pitch
        rec[35, k] = ist[SEGF]                   # mapped to the road's peak mu by the caller
        Tcf = outf[O_TORQUE]
        Tcr = outr[O_TORQUE]
        if estimation != EST_NONE:
            rec[36, k] = so[SO_V]
            rec[37, k] = fo_f[FO_MU]
            rec[38, k] = fo_r[FO_MU]
            rec[39, k] = fo_f[FO_PEAK_SLIP]
            rec[40, k] = fo_r[FO_PEAK_SLIP]
            rec[41, k] = fo_f[FO_TARGET]
            rec[42, k] = fo_r[FO_TARGET]
            rec[43, k] = fo_f[FO_JUMP]
            rec[44, k] = fo_r[FO_JUMP]
            rec[45, k] = wo_f[WO_PHASE]
            rec[46, k] = wo_r[WO_PHASE]
            Tprev_f = Tcf           # the estimators' applied-torque model takes u_{k-1}
            Tprev_r = Tcr
        if not (math.isfinite(Tcf) and math.isfinite(Tcr)):
            status = STATUS_COMMAND_NOT_FINITE
            k += 1
            break
        Tcf = min(max(Tcf, 0.0), T_max_f)
        Tcr = min(max(Tcr, 0.0), T_max_r)
        ist[NEV] = 0          # the offline record keeps no event list
        model_advance(n_sub, hs, eh, e1, Tcf, Tcr, dbuf, y, ist, ev, P, starts)
        k += 1
        if not _finite(y, 15):
            status = STATUS_STATE_NOT_FINITE
            break
        j = jst[0]
        if j < jumps_v.shape[0] and y[0] < jumps_v[j]:
            while j < jumps_v.shape[0] and y[0] < jumps_v[j]:
                j += 1             # several thresholds in one period: the last one's road
            jst[0] = j
            seg = jump_first + j - 1
            x_front = y[1] + l_f
            for i in range(seg):
                if starts[i] >= x_front:
                    starts[i] = x_front
            starts[seg] = x_front
            enter_segments(y, ist, starts, l_f, l_r)
    tprev[0] = Tprev_f
    tprev[1] = Tprev_r
    return k, status


@njit
def _finite(y, n):
    """``np.isfinite(y[:n]).all()`` without the temporary array (one per sample)."""
    for i in range(n):
        if not math.isfinite(y[i]):
            return False
    return True


def no_guard() -> tuple:
    """``guard`` argument of :func:`closed_loop` without a lift guard."""
    return np.zeros(GP_SIZE), np.zeros(GS_SIZE)


def no_estimation() -> tuple:
    """``(imu, speed, wheel_f, wheel_r)`` arguments of :func:`closed_loop` with
    ``EST_NONE``: arrays of the right types, never read."""
    z1, z2 = np.zeros(1), np.zeros((1, 1))
    imu = (z1, np.zeros((0, 3)), z2, z1, np.zeros(1, dtype=np.int64), np.zeros((1, 3)))
    wheel = (z1, z1, z2, z1, z1, z1, z1, z1, np.zeros(WO_SIZE))
    return imu, (z1, z1), wheel, wheel


@lru_cache(maxsize=64)
def loop_module(model_module):
    """This template bound to one model variant's module (compiled, cached)."""
    import re
    from pathlib import Path

    from moto_brake_sim.kernel import load_generated
    binding = (f"from {model_module.__name__} import advance as model_advance, "
               "outputs as model_outputs  # noqa: E501")
    src, n = re.subn(r"^model_advance = model_outputs = None  # VARIANT.*$", binding,
                     Path(__file__).read_text(), count=1, flags=re.M)
    if n != 1:
        raise RuntimeError(f"{__file__}: the VARIANT line is missing")
    return load_generated(src, "moto_brake_loop")
