"""Per-wheel tyre-road friction estimation from measured data, and mu-jump detection.

Per control sample k (period dt), from the measured wheel speed, the estimated vehicle
speed and acceleration (`speed_estimator`) and the torque this wheel's controller
commanded at k-1 - never from the simulator's truth:

1. applied torque through the actuator model (first order, time constant tau, Sec. V):
   over ``[t_{k-1}, t_k)`` the command ``Tc`` was held, so exactly
   ``T(t) = Tc + (T0 - Tc) exp(-t/tau)``; its mean over the period ``T_avg`` and its end
   value are known;
2. tyre force from the wheel equation (20), ``J dw/dt = r Fx - T``:
   ``Fx = (T_avg + J (w_k - w_{k-1})/dt) / r`` (the period's mean force);
3. normal load from the measured deceleration with (25) plus the pitch-inertia term
   of the body's moment balance (the gyro's rate, differentiated):
   ``Fz_f = m g l_r/l - m h a/l - I theta''/l``, ``Fz_r = m g l_f/l + m h a/l + I theta''/l``
   (heave acceleration neglected);
4. ``mu = Fx / Fz`` against the slip ``lambda = (v - w r)/v`` at the period's middle;
5. the mu-slip curve near the operating point: a bank of Burckhardt curves (24)
   ``mu = t1 (1 - exp(-t2 lambda)) - t3 lambda``, one per ``t2`` of a geometric grid;
   for a fixed ``t2`` the curve is linear in ``(t1, t3)``, identified by recursive least
   squares with exponential forgetting (the Burckhardt/Kiencke-Nielsen parametrisation
   identified by RLS as in Kiencke & Nielsen, *Automotive Control Systems*, ch. 7; the
   bank over ``t2`` makes the nonlinear parameter a model choice). The model with the
   smallest forgetting-weighted a-priori error is the estimate. The tyre's relaxation
   (force lags ``Fz mu(lambda)`` with time constant ``sigma / v``) is put on the
   regressors: they pass through the same first-order lag before the regression;
6. the peak of the chosen curve ``lambda_p = ln(t1 t2 / t3)/t2`` (or the slip cap for a
   curve that does not fall) and the *target* slip: the smallest slip where the fitted
   mu reaches ``(1 - margin) mu_p`` - on the stable side, costing at most ``margin`` of
   the available friction by construction;
7. mu jump: the a-priori residual of the chosen model, low-passed, in units of its bound
   ``B = max(jump_min, jump_threshold mu_p, jump_noise s_res)`` (``s_res`` the residual's
   own noise std, from the wheel speed's noise estimated online; plus the mu error of
   the load estimate's lag at its own rate, ``mu_p PITCH_ACC_TIME |dFz/dt| / Fz``:
   `jump_bound`), enters a
   CUSUM test (Page's cumulative sum; Basseville & Nikiforov, *Detection of Abrupt
   Changes*, 1993, ch. 2): ``g = max(0, g + |res|/B - jump_drift)``, a jump when ``g``
   reaches ``(1 - jump_drift) jump_hold / dt`` - a residual at the bound for
   ``jump_hold``, twice the bound in a third of it, or 0.8 of the bound in ~2 jump_hold.
   The sum is what low speed needs: there the wheel's slip dynamics (rate ~ r^2 Fz/(J v))
   outrun the tyre's relaxation (sigma / v), so after a jump the wheel settles at the
   new road's slip before the force has moved far and the residual's peak is lower and
   longer (a low-to-high jump at a held torque leaves mu where it was: only the
   transient shows it); a fixed level held for a few samples missed those jumps. On a
   jump the bank restarts (covariances back to the prior) so it re-learns the new road.
   The test runs only when the caller arms it (the set-point policy does once its
   search has ended: during a search the fit is not yet meant to predict), counts only
   once the residual has been within ``jump_drift`` of its bound since it was armed
   (the search's own residual decays through the first samples), and pauses while the
   pitch acceleration exceeds 8 rad/s^2 (a rear wheel touching down: the load estimate
   is then wrong by more than a jump's worth); on a wheel carrying less than 30 % of its
   static load (small load errors are large mu errors there) only a rise counts,
   against the bound scaled by ``0.3 Fz0 / Fz``, and a fall it sets aside (a re-load
   transient) must decay within the drift before the test counts again (`jump_excess`).

The extended braking stiffness (XBS) of Aguado-Rojas, Pasillas-Lepine and Loria
("A hybrid controller for ABS based on extended-braking-stiffness estimation", IFAC
AAC 2019), ``dmu/dlambda`` at the operating point, is reported from the chosen curve
(``xbs``): positive on the stable side, 0 at the peak.

Limits: the slip controller holds lambda near its set-point, so once the search has
ended the data excite the curve only near the operating point (the forgetting is
bounded by a covariance-trace limit so the unexcited direction does not wind up); the
load ignores the heave acceleration, and its pitch term lags the transfer term by the
pitch acceleration's low-pass (10-15 % of a light rear's load for ~10 ms at a step of
the front's force; the jump test's bound allows for it); the estimator assumes the
nominal J, r, tau, sigma, m, h, l_f, l_r.
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from moto_brake_jit import njit

from .estimation_config import EstimationConfig
from .rls_bank import (B_COST, B_P11, B_P12, B_P22, B_PHI1, B_ROWS, B_T2, B_TH1,
                       B_TH3, bank_update)
from .speed_estimator import PITCH_ACC_TIME

P0 = 4.0          # prior covariance of (t1, t3) after a (re)start
TRACE_MAX = 50.0  # covariance-trace limit (bounded forgetting)
THETA_PRIOR = (1.0, 0.2)
# [rad/s^2] above this the body is hitting its suspension (rear touch-down after a lift):
# the load estimate is off by more than a jump's worth, so the jump test pauses
PITCH_ACC_GATE = 8.0
# below this fraction of its static load a wheel is light: a few per cent of error in Fz
# are tens of per cent in mu, so the jump test widens its bound and watches for rises only
LOAD_GATE = 0.3
# at a smaller fitted slip the jump test holds its sum: a wheel barely braked (spinning
# back up after a torque cut, or running ahead of a low speed estimate, slip <= 0) carries
# next to nothing, (24) is not a braking curve at lambda <= 0, and the residual there is
# the fit's extrapolation (it declared false jumps on snow at the 10 m/s band edge, where
# the rear's torque drops); the search's start (0.02) is the same order
JUMP_SLIP_MIN = 0.02

# fp: parameters of `friction_step`
(FP_R, FP_J, FP_DT, FP_FZ0, FP_KZ, FP_KP, FP_FZ_MIN, FP_MG, FP_E1, FP_KAVG, FP_INV_SIGMA,
 FP_RHO, FP_K_RES, FP_SUM_H, FP_SLIP_CAP, FP_MARGIN, FP_JUMP_MIN, FP_JUMP_THR, FP_DRIFT,
 FP_NOISE_GATE, FP_K_NOISE, FP_NOISE_GAIN) = range(22)
FP_SIZE = 22
# fs: scalar state (the bank's per-model state is `bank`, rows `B_*`); FS_SUM the CUSUM,
# FS_SETTLED 1 once the residual has been within the drift since the test armed, FS_D2
# the mean square of the wheel speed's second difference (its noise), FS_W_PREV2 w_{k-2},
# FS_FZ_PREV the load of the last regression sample (NaN after a gap: the load's rate)
(FS_T, FS_W_PREV, FS_V_PREV, FS_PHI2, FS_N, FS_RES, FS_SUM, FS_BEST, FS_SETTLED, FS_D2,
 FS_W_PREV2, FS_FZ_PREV) = range(12)
FS_SIZE = 12
# fo: the FrictionEstimate fields in their order; it is also the estimate held (with
# mu = NaN, not updated) while the regression pauses
(FO_MU, FO_SLIP, FO_TH1, FO_TH2, FO_TH3, FO_PEAK_SLIP, FO_PEAK_MU, FO_TARGET, FO_XBS,
 FO_RESIDUAL, FO_JUMP, FO_UPDATED, FO_SAMPLES) = range(13)
FO_SIZE = 13


class FrictionEstimate(NamedTuple):
    mu: float            # measured mu = Fx/Fz of this period (NaN when not updated)
    slip: float          # slip at the period's middle
    theta1: float        # chosen Burckhardt curve
    theta2: float
    theta3: float
    peak_slip: float     # its peak (or slip cap)
    peak_mu: float
    target_slip: float   # smallest slip with mu >= (1 - margin) peak_mu
    xbs: float           # dmu/dlambda of the curve at `slip` (extended braking stiffness)
    residual: float      # low-passed a-priori residual of the chosen curve
    jump: bool           # a mu jump was declared at this sample
    updated: bool        # this sample entered the regression
    samples: int = 0     # regression samples since the last (re)start


@njit
def burckhardt(lam, t1, t2, t3):
    """(24)."""
    return t1 * (1.0 - math.exp(-t2 * lam)) - t3 * lam


@njit
def curve_peak(t1, t2, t3, cap):
    """argmax of (24) over [0, cap]."""
    if t1 <= 0.0:
        return 0.0
    if t3 > 0.0 and t1 * t2 > t3:
        return min(cap, math.log(t1 * t2 / t3) / t2)
    return cap if t1 * t2 > t3 else 0.0


# the bracket of `target_slip`: half width [slip], and the margin on (24) and its slope,
# relative to the curve's size, far beyond the rounding error of evaluating them (~1e-14)
BRACKET = 1e-8
BRACKET_TOL = 1e-12


@njit
def target_slip(t1, t2, t3, peak, margin):
    """Smallest slip in [0, peak] with mu >= (1 - margin) mu(peak) (mu rises there): 20
    bisection steps on (24) (0.45 / 2^20 < 1e-6 of slip).

    The steps whose midpoint lies outside :func:`_goal_bracket` take the branch the
    evaluation of (24) would take there (the curve is monotone on each side), the others
    evaluate it: the floats of a plain bisection with a third of its ``exp`` calls."""
    return target_slip_at(t1, t2, t3, peak, burckhardt(peak, t1, t2, t3), margin)


@njit
def target_slip_at(t1, t2, t3, peak, mu_p, margin):
    """:func:`target_slip` given ``mu_p = burckhardt(peak, t1, t2, t3)`` (which the
    caller has computed: one ``exp`` fewer)."""
    goal = (1.0 - margin) * mu_p
    below, above = _goal_bracket(t1, t2, t3, peak, mu_p, goal)
    lo, hi = 0.0, peak
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        if mid >= above:
            reached = True
        elif mid <= below:
            reached = False
        else:
            reached = burckhardt(mid, t1, t2, t3) >= goal
        if reached:
            hi = mid
        else:
            lo = mid
    return hi


@njit
def _goal_bracket(t1, t2, t3, peak, mu_p, goal):
    """``(below, above)``: (24) is surely below ``goal`` on [0, below] and surely reaches it
    on [above, peak], as evaluated in floats; ``(-inf, inf)`` when that cannot be shown.

    The root of ``mu(lambda) = goal`` by Halley's method, started from the quadratic of
    (24) at the peak; then, with ``tol`` far above the rounding error of (24): for
    ``t1, t2 > 0`` the curve is concave, so it stays at or above ``min(mu(above),
    mu(peak)) >= goal + tol`` on [above, peak], and with a positive slope at ``below``
    it rises on [0, below] and stays at or below ``mu(below) < goal - tol`` there."""
    if not (t1 > 0.0 and t2 > 0.0):
        return -math.inf, math.inf
    size = abs(t1) + abs(t3)
    tol = BRACKET_TOL * size
    tol_slope = BRACKET_TOL * (t1 * t2 + abs(t3))
    # mu(peak - h) ~ mu_p - slope h - curv h^2 / 2 = goal; exp(-t2 peak) from mu_p (to
    # rounding: the start is a guess)
    e_p = max(1.0 - (mu_p + t3 * peak) / t1, 0.0)
    slope = t1 * t2 * e_p - t3
    curv = t1 * t2 * t2 * e_p
    room = mu_p - goal
    # at an interior peak (the curve's maximum) the slope is 0 up to rounding: the
    # start then takes it as 0 (what the checks below accept is all that counts)
    if not (room >= tol and slope >= -tol_slope):
        return -math.inf, math.inf
    slope = max(slope, 0.0)
    x = max(peak - 2.0 * room / (slope + math.sqrt(slope * slope + 2.0 * curv * room)), 0.0)
    for _ in range(8):
        e = math.exp(-t2 * x)
        d = t1 * t2 * e - t3
        if not d > 0.0:
            return -math.inf, math.inf
        f = t1 * (1.0 - e) - t3 * x - goal
        # Halley's step (mu'' = -t1 t2^2 e comes with the exp): cubic convergence, after
        # a step s the root is ~s^3 away, far inside the bracket at s = 1e-6
        step = 2.0 * f * d / (2.0 * d * d + f * t1 * t2 * t2 * e)
        x = max(x - step, 0.0)
        if abs(step) < 100.0 * BRACKET:
            break
    below, above = x - BRACKET, x + BRACKET
    e_b = math.exp(-t2 * below)
    if not (t1 * (1.0 - e_b) - t3 * below < goal - tol and t1 * t2 * e_b - t3 > tol_slope
            and burckhardt(above, t1, t2, t3) >= goal + tol):
        return -math.inf, math.inf
    return below, above


def friction_params(config: EstimationConfig, wheel: str, vehicle, dt: float) -> np.ndarray:
    """``fp`` of :func:`friction_step` for one wheel of the (nominal) vehicle."""
    if wheel not in ("front", "rear"):
        raise ValueError(f"wheel = {wheel!r} must be 'front' or 'rear'")
    c, veh = config, vehicle
    front = wheel == "front"
    fp = np.zeros(FP_SIZE)
    fp[FP_R] = float(veh.r_f if front else veh.r_r)
    fp[FP_J] = float(veh.J_f if front else veh.J_r)
    fp[FP_DT] = dt
    l = veh.l_f + veh.l_r
    mg = veh.mass * veh.g
    # Fz = Fz0 + kz a  (25): a < 0 loads the front, unloads the rear
    fp[FP_FZ0] = mg * (veh.l_r if front else veh.l_f) / l
    fp[FP_KZ] = (-1.0 if front else 1.0) * veh.mass * veh.h / l
    fp[FP_KP] = (-1.0 if front else 1.0) * veh.I_pitch / l
    # below this estimated load (rear nearly lifting) Fx/Fz says nothing: no update
    fp[FP_FZ_MIN] = 0.1 * fp[FP_FZ0]
    fp[FP_MG] = mg
    tau = float(veh.actuator_tau)
    e1 = math.exp(-dt / tau)
    fp[FP_E1] = e1
    fp[FP_KAVG] = tau / dt * (1.0 - e1)   # mean of exp(-t/tau) over a period
    fp[FP_INV_SIGMA] = 1.0 / c.relaxation_length if c.relaxation_length > 0 else math.inf
    fp[FP_RHO] = float(c.forgetting)
    k_res = (1.0 - math.exp(-dt / c.residual_time)) if c.residual_time > 0 else 1.0
    fp[FP_K_RES] = k_res
    # the CUSUM's decision level: a residual at the bound reaches it in jump_hold
    fp[FP_SUM_H] = max(1, round(c.jump_hold / dt)) * (1.0 - c.jump_drift)
    fp[FP_SLIP_CAP], fp[FP_MARGIN] = c.slip_cap, c.margin
    fp[FP_JUMP_MIN], fp[FP_JUMP_THR] = c.jump_min, c.jump_threshold
    fp[FP_DRIFT], fp[FP_NOISE_GATE] = c.jump_drift, c.jump_noise
    fp[FP_K_NOISE] = 1.0 - math.exp(-dt / c.noise_time)
    # white wheel-speed noise s_w: its second difference has variance 6 s_w^2, the
    # measured mu carries J (n_k - n_{k-1}) / (dt r Fz), and the residual's low-pass
    # k / (1 - (1 - k) z^-1) passes 2 k^2 / (2 - k) of a first difference's variance
    fp[FP_NOISE_GAIN] = (fp[FP_J] / (dt * fp[FP_R]) * math.sqrt(2.0 * k_res * k_res
                                                                / (2.0 - k_res) / 6.0))
    return fp


def friction_bank(config: EstimationConfig) -> np.ndarray:
    """``bank`` of :func:`friction_step`: row ``B_T2`` the geometric theta2 grid."""
    bank = np.zeros((B_ROWS, config.theta2_count))
    bank[B_T2] = _theta2_grid(float(config.theta2_min), float(config.theta2_max),
                              int(config.theta2_count))
    return bank


@lru_cache(maxsize=16)
def _theta2_grid(lo: float, hi: float, n: int) -> np.ndarray:
    """The geometric grid, computed once per (lo, hi, n) (``geomspace`` costs more than
    a batch case's other set-up of the bank); read-only, copied into each bank."""
    grid = np.geomspace(lo, hi, n)
    grid.flags.writeable = False
    return grid


@njit
def friction_reset(fs, bank, fo):
    """The state before the first sample: no torque, no previous sample, no fit."""
    fs[FS_T] = 0.0                  # actuator model state (applied torque at t_k)
    fs[FS_W_PREV] = math.nan
    fs[FS_W_PREV2] = math.nan
    fs[FS_V_PREV] = math.nan
    fs[FS_D2] = 0.0
    fs[FS_FZ_PREV] = math.nan
    bank[B_PHI1, :] = 0.0
    fs[FS_PHI2] = 0.0
    friction_restart(fs, bank)
    fo[:] = math.nan
    fo[FO_RESIDUAL] = 0.0
    fo[FO_JUMP] = 0.0
    fo[FO_UPDATED] = 0.0
    fo[FO_SAMPLES] = 0.0


@njit
def friction_restart(fs, bank):
    """Forget the road: prior parameters and covariances, residual and jump state."""
    bank[B_TH1, :] = THETA_PRIOR[0]
    bank[B_TH3, :] = THETA_PRIOR[1]
    bank[B_P11, :] = P0
    bank[B_P12, :] = 0.0
    bank[B_P22, :] = P0
    bank[B_COST, :] = 0.0
    fs[FS_N] = 0.0
    fs[FS_RES] = 0.0
    fs[FS_SUM] = 0.0
    fs[FS_SETTLED] = 0.0
    fs[FS_BEST] = 0.0


@njit
def friction_load(fp, a_hat, pitch_acc):
    """Estimated normal load [N] of this wheel (step 3 of the module docstring)."""
    # one wheel carries at most the whole weight (the other one lifted; heave neglected)
    return min(max(fp[FP_FZ0] + fp[FP_KZ] * a_hat + fp[FP_KP] * pitch_acc, 0.0), fp[FP_MG])


@njit
def jump_bound(fp, mu_p, Fz, d2, fz_rate):
    """The residual's bound (step 7): ``max(jump_min, jump_threshold mu_p, jump_noise
    s_res)``, ``s_res`` the low-passed residual's noise std for the wheel-speed noise
    whose second difference has mean square ``d2`` (white noise assumed; the wheel's own
    motion barely enters a second difference). Without the noise term a noisy tone ring
    (a few tenths of rad/s, i.e. J dw/dt of tens of per cent of mu per sample) crosses a
    bound set for the curve alone many times a second.

    Plus the mu error of the load estimate's lag at the estimated load's rate
    ``fz_rate`` [N/s]: ``mu_p PITCH_ACC_TIME |dFz/dt| / Fz`` (step 3). At a step of
    the braking force the suspension's forces have not moved, so the body's pitch
    acceleration balances the transfer ``m h a`` and the true load stays put; the
    estimate's transfer term moves at once while its pitch term, low-passed over
    ``PITCH_ACC_TIME``, catches up: the estimate is off by about ``PITCH_ACC_TIME`` times
    its own rate, which the real load (the suspension's ~2 Hz) never has. Without it the
    rear's estimate read 10-15 % light for ~10 ms as the front met a new road, and that
    was declared as the rear's jump before the rear got there."""
    noise = fp[FP_NOISE_GATE] * fp[FP_NOISE_GAIN] * math.sqrt(d2) / Fz
    mu = max(mu_p, 0.0)
    return max(fp[FP_JUMP_MIN], fp[FP_JUMP_THR] * mu, noise) \
        + mu * PITCH_ACC_TIME * fz_rate / Fz


@njit
def jump_excess(fp, res, bound, Fz):
    """This sample's residual in units of its bound as it enters the CUSUM (step 7).

    ``|res| / bound``; on a light wheel (below ``LOAD_GATE`` of its static load) only a
    rise counts: ``res / (bound LOAD_GATE Fz0 / Fz)``, signed (a fall drains the sum).
    The factor: a load error ``dFz`` is a mu error ``mu dFz / Fz``, so the test keeps
    tolerating the absolute load error it tolerates at ``LOAD_GATE Fz0``. Rises only: a
    light wheel is a rear braked behind a front on a high-mu road (10-25 % of its static
    load), so the road change it can meet while light is a rise (a test paused there
    missed the rear's wet-to-dry jump while the fit learnt the new road); a drop under
    the front re-loads it first, and while it re-loads the quasi-static load (25) runs
    ahead of the body's pitch, the measured mu reads far low and the residual falls by
    more than a jump's worth."""
    light = LOAD_GATE * fp[FP_FZ0]
    if Fz < light:
        return res / (bound * light / Fz)
    return abs(res) / bound


@njit
def jump_cusum(fp, fs, z):
    """One sample of the CUSUM (step 7) on ``z`` (`jump_excess`); True: a jump. The sum
    counts once ``|z|`` has been below the drift since the test was armed."""
    if abs(z) < fp[FP_DRIFT]:
        fs[FS_SETTLED] = 1.0
    if fs[FS_SETTLED] == 0.0:
        return False
    fs[FS_SUM] = max(0.0, fs[FS_SUM] + z - fp[FP_DRIFT])
    return fs[FS_SUM] >= fp[FP_SUM_H]


@njit
def _hold(fs, fo):
    fs[FS_FZ_PREV] = math.nan       # no load rate across a gap
    fo[FO_MU] = math.nan
    fo[FO_JUMP] = 0.0
    fo[FO_UPDATED] = 0.0


@njit
def friction_step(fp, fs, bank, fo, w, v_hat, a_hat, valid, T_cmd_prev, armed, v_min,
                  pitch_acc):
    """Sample k (steps 1-7 of the module docstring) into ``fo`` (layout ``FO_*``)."""
    T0 = fs[FS_T]
    Tc = T_cmd_prev
    T_avg = Tc + (T0 - Tc) * fp[FP_KAVG]
    fs[FS_T] = Tc + (T0 - Tc) * fp[FP_E1]
    w_prev, v_prev, w_prev2 = fs[FS_W_PREV], fs[FS_V_PREV], fs[FS_W_PREV2]
    ok = valid and math.isfinite(w) and math.isfinite(v_hat) and math.isfinite(a_hat)
    fs[FS_W_PREV] = w if ok else math.nan
    fs[FS_W_PREV2] = w_prev if ok else math.nan
    fs[FS_V_PREV] = v_hat if ok else math.nan
    if ok and math.isfinite(w_prev) and math.isfinite(w_prev2):
        # the wheel speed's noise: mean square of its second difference
        d2 = w - 2.0 * w_prev + w_prev2
        fs[FS_D2] += fp[FP_K_NOISE] * (d2 * d2 - fs[FS_D2])
    if not (ok and math.isfinite(w_prev) and math.isfinite(v_prev)):
        _hold(fs, fo)
        return
    v = 0.5 * (v_hat + v_prev)
    wm = 0.5 * (w + w_prev)
    if not (v > v_min and w > 0.0 and w_prev > 0.0 and T_avg > 0.0):
        _hold(fs, fo)
        return
    Fz = friction_load(fp, a_hat, pitch_acc)
    if Fz < fp[FP_FZ_MIN]:
        _hold(fs, fo)
        return
    fz_prev = fs[FS_FZ_PREV]
    fz_rate = abs(Fz - fz_prev) / fp[FP_DT] if fz_prev > 0.0 else 0.0
    fs[FS_FZ_PREV] = Fz
    r = fp[FP_R]
    dt = fp[FP_DT]
    lam = (v - wm * r) / v
    Fx = (T_avg + fp[FP_J] * (w - w_prev) / dt) / r
    y = Fx / Fz
    # relaxation on the regressors: the same lag sigma/v the force has
    c = math.exp(-dt * v * fp[FP_INV_SIGMA])
    phi2 = c * fs[FS_PHI2] + (1.0 - c) * (-lam)
    fs[FS_PHI2] = phi2
    best, e_best = bank_update(bank, lam, c, phi2, y, fp[FP_RHO], TRACE_MAX,
                               int(fs[FS_BEST]))
    fs[FS_BEST] = best
    fs[FS_N] += 1.0
    t1, t3, t2b = bank[B_TH1, best], bank[B_TH3, best], bank[B_T2, best]
    peak = curve_peak(t1, t2b, t3, fp[FP_SLIP_CAP])
    mu_p = burckhardt(peak, t1, t2b, t3)
    target = target_slip_at(t1, t2b, t3, peak, mu_p, fp[FP_MARGIN]) if mu_p > 0.0 else 0.0
    xbs = t1 * t2b * math.exp(-t2b * lam) - t3
    res = fs[FS_RES] + fp[FP_K_RES] * (e_best - fs[FS_RES])
    fs[FS_RES] = res
    jump = False
    if armed and abs(pitch_acc) < PITCH_ACC_GATE:
        # below JUMP_SLIP_MIN the test holds its state (see there)
        if lam > JUMP_SLIP_MIN:
            bound = jump_bound(fp, mu_p, Fz, fs[FS_D2], fz_rate)
            jump = jump_cusum(fp, fs, jump_excess(fp, res, bound, Fz))
    else:
        fs[FS_SUM] = 0.0
        fs[FS_SETTLED] = 0.0
    fo[FO_MU] = y
    fo[FO_SLIP] = lam
    fo[FO_TH1] = t1
    fo[FO_TH2] = t2b
    fo[FO_TH3] = t3
    fo[FO_PEAK_SLIP] = peak
    fo[FO_PEAK_MU] = mu_p
    fo[FO_TARGET] = target
    fo[FO_XBS] = xbs
    fo[FO_RESIDUAL] = res
    fo[FO_JUMP] = 1.0 if jump else 0.0
    fo[FO_UPDATED] = 1.0
    fo[FO_SAMPLES] = fs[FS_N]
    if jump:
        friction_restart(fs, bank)


def friction_estimate(fo) -> FrictionEstimate:
    """:class:`FrictionEstimate` of :func:`friction_step`'s ``fo`` array."""
    (mu, slip, t1, t2, t3, peak, mu_p, target, xbs, res, jump, updated,
     samples) = fo.tolist()
    return FrictionEstimate(mu, slip, t1, t2, t3, peak, mu_p, target, xbs, res, jump != 0.0,
                            updated != 0.0, int(samples))


class FrictionEstimator:
    """One wheel's estimator; `step` once per control sample, `restart` after a jump.

    The sample is the compiled :func:`friction_step` on this object's arrays: ``fp``
    (parameters), ``fs`` (scalar state), ``bank`` (the model bank, rows ``B_*``) and
    ``fo`` (the last estimate)."""

    def __init__(self, config: EstimationConfig | None, wheel: str, vehicle, dt: float):
        c = self.config = config or EstimationConfig()
        self.wheel = wheel
        self.dt = float(dt)
        self.fp = friction_params(c, wheel, vehicle, self.dt)
        self.bank = friction_bank(c)
        self.fs = np.zeros(FS_SIZE)
        self.fo = np.zeros(FO_SIZE)
        self.reset()

    r = property(lambda self: float(self.fp[FP_R]), doc="rolling radius [m]")
    J = property(lambda self: float(self.fp[FP_J]), doc="wheel inertia [kg m^2]")
    e1 = property(lambda self: float(self.fp[FP_E1]), doc="actuator decay over a period")
    kavg = property(lambda self: float(self.fp[FP_KAVG]),
                    doc="mean of exp(-t/tau) over a period")
    T = property(lambda self: float(self.fs[FS_T]), doc="actuator model torque [N m]")
    w_prev = property(lambda self: float(self.fs[FS_W_PREV]))
    t2 = property(lambda self: self.bank[B_T2], doc="theta2 grid of the bank")

    def reset(self) -> None:
        friction_reset(self.fs, self.bank, self.fo)

    def restart(self) -> None:
        """Forget the road: prior parameters and covariances, residual and jump state."""
        friction_restart(self.fs, self.bank)

    @property
    def last(self) -> FrictionEstimate:
        return friction_estimate(self.fo)

    def step(self, w: float, v_hat: float, a_hat: float, valid: bool, T_cmd_prev: float,
             armed: bool = False, v_min: float = 3.0, pitch_acc: float = 0.0
             ) -> FrictionEstimate:
        """Sample k: measured wheel speed, estimated speed, acceleration and pitch
        acceleration, the command of sample k-1; ``armed`` enables the jump test."""
        friction_step(self.fp, self.fs, self.bank, self.fo, float(w), float(v_hat),
                      float(a_hat), bool(valid), float(T_cmd_prev), bool(armed),
                      float(v_min), float(pitch_acc))
        return friction_estimate(self.fo)

    def load(self, a_hat: float, pitch_acc: float = 0.0) -> float:
        """Estimated normal load [N] of this wheel (step 3 of the module docstring)."""
        return friction_load(self.fp, float(a_hat), float(pitch_acc))
