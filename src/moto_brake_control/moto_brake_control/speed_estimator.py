"""Vehicle-speed estimation from the wheel speeds and the IMU: a rule-based Kalman filter.

The method is the accelerometer / wheel-speed Kalman filter whose measurement noise is
switched by rules on the wheels' apparent slip (Cheok et al.'s rule-based Kalman
filter, SAE 920644, 1992; Kobayashi, Cheok and Watanabe, "Estimation of absolute
vehicle speed using fuzzy logic rule-based Kalman filter", ACC 1995; the bias state as
in Hwang, Uchanski and Song, "Vehicle speed estimation based on Kalman filtering of
accelerometer and wheel speed measurements", Int. J. Automotive Technology 6(5), 2005):

* state ``x = (v, b)``: speed and accelerometer bias; per sample (period dt)
  prediction ``v += (a_m - b) dt`` with the measured acceleration rotated to the level
  frame, ``a_m = f_x cos(theta) + f_z sin(theta)``, ``theta`` the integrated pitch rate
  (the accelerometer reads specific force along the pitched body axes; without ``f_z``,
  ``a_m = (f_x + g sin(theta)) / cos(theta)``, which ignores heave acceleration);
* measurement ``y = max_i r_i w_i`` (the least braked wheel). Rules (a braked wheel
  is never faster than the vehicle, its speed is ``v (1 - lambda)``):

  - apparent slip ``(v_hat - y)/v_hat <= free_slip`` while the measured deceleration is
    below 1 m/s^2: the wheel rolls freely, ordinary update with ``R = wheel_noise^2``
    (under braking a wheel always slips a little: trusting it would bias v_hat low);
  - ``y > v_hat``: the estimate is too low (no braked wheel runs faster than the
    vehicle for long), update with 10x the noise: the hub's own pitch motion shows there,
    and a wheel released from a deep slip overshoots the vehicle speed as the tyre's
    deflection unwinds (by up to ~30 % for a few tens of ms at 5 m/s in the relaxation
    model);
  - otherwise the wheels slip: no update, the estimate is the integrated acceleration.

The first wheel speed initialises the estimate, and its variance to ``wheel_noise^2``:
the estimate is a measurement from then on. Left at the prior's 1 (m/s)^2 through a
stop's dead reckoning, the first correction (the 10x-noise rule's too) took a third or
more of a wheel's excess at once.

Limits: during a continuous slip-controlled stop both wheels slip all the time, so the
estimate is dead reckoning from the first braked sample on: an accelerometer bias
``b`` gives an error ``b t`` that no wheel corrects (the bias state is observable only
while a wheel rolls freely); the gyro bias enters through ``g sin(theta)``. Only the
measured signals and the vehicle's rolling radii are used (the same numbers in a ROS
node and in the offline loop).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from moto_brake_jit import njit

from .estimation_config import EstimationConfig

FREE_ACCEL = 1.0   # [m/s^2] a wheel counts as free rolling only while the bike barely brakes
# [s] low-pass time constant of the pitch acceleration (the gyro's rate differenced: its
# noise); the load estimate's pitch term lags by it (`friction_estimator.jump_bound`)
PITCH_ACC_TIME = 0.005

# sp: parameters of `speed_step`
(SP_R_F, SP_R_R, SP_DT, SP_G, SP_Q_V, SP_Q_B, SP_R, SP_K_QD, SP_FREE_SLIP, SP_TILT,
 SP_P_BB0, SP_K_NOISE, SP_GATE) = range(13)
SP_SIZE = 13
# ss: state between samples (per wheel: last speed r w, its noise variance estimate)
(SS_V, SS_B, SS_THETA, SS_A, SS_Q_PREV, SS_PITCH_ACC, SS_PVV, SS_PVB, SS_PBB, SS_Y_F,
 SS_Y_R, SS_S2_F, SS_S2_R, SS_Y2_F, SS_Y2_R) = range(15)
SS_SIZE = 15
# so: the SpeedEstimate fields in their order
SO_V, SO_A, SO_BIAS, SO_PITCH, SO_PITCH_ACC, SO_FREE = range(6)
SO_SIZE = 6


class SpeedEstimate(NamedTuple):
    v: float          # estimated vehicle speed [m/s]
    a: float          # acceleration used in the prediction (bias removed) [m/s^2]
    bias: float       # estimated accelerometer bias [m/s^2]
    pitch: float      # integrated pitch [rad]
    pitch_acc: float  # low-passed derivative of the pitch rate [rad/s^2] (load transfer)
    free: bool        # a wheel speed corrected the estimate at this sample


def speed_params(config: EstimationConfig, r_f: float, r_r: float, dt: float,
                 g: float) -> np.ndarray:
    """``sp`` of :func:`speed_step` from the ``estimation`` settings and the rolling radii."""
    c = config
    sp = np.zeros(SP_SIZE)
    sp[SP_R_F], sp[SP_R_R], sp[SP_DT], sp[SP_G] = r_f, r_r, dt, g
    sp[SP_Q_V] = (c.accel_noise * dt) ** 2
    sp[SP_Q_B] = c.bias_walk ** 2 * dt
    sp[SP_R] = c.wheel_noise ** 2
    sp[SP_K_QD] = 1.0 - math.exp(-dt / PITCH_ACC_TIME)   # low-pass of d(pitch rate)/dt
    sp[SP_FREE_SLIP] = c.free_slip
    sp[SP_TILT] = 1.0 if c.tilt_compensation else 0.0
    # the bias starts known to +-0.1 m/s^2 only when it is modelled at all
    sp[SP_P_BB0] = 0.01 if c.bias_walk > 0.0 else 0.0
    sp[SP_K_NOISE] = 1.0 - math.exp(-dt / c.noise_time)
    sp[SP_GATE] = c.innovation_gate
    return sp


@njit
def speed_reset(sp, ss):
    """The state before the first sample (the estimate is NaN until a wheel speed)."""
    ss[SS_V] = math.nan
    ss[SS_B] = 0.0
    ss[SS_THETA] = 0.0
    ss[SS_A] = 0.0
    ss[SS_Q_PREV] = math.nan
    ss[SS_PITCH_ACC] = 0.0
    # covariance [[pvv, pvb], [pvb, pbb]]
    ss[SS_PVV] = 1.0
    ss[SS_PVB] = 0.0
    ss[SS_PBB] = sp[SP_P_BB0]
    ss[SS_Y_F] = math.nan
    ss[SS_Y_R] = math.nan
    ss[SS_Y2_F] = math.nan
    ss[SS_Y2_R] = math.nan
    ss[SS_S2_F] = 0.0
    ss[SS_S2_R] = 0.0


@njit
def _wheel_noise(ss, i_y, i_y2, i_s2, y, k):
    """Update one wheel's noise variance estimate with its speed ``y`` (``-inf``: none);
    returns the estimate.

    A sixth of the square of the second difference ``y_k - 2 y_{k-1} + y_{k-2}``: for
    white noise of variance s^2 its mean is s^2 (a tone ring's counting error is
    correlated negatively from sample to sample: overestimated, the safe side), while a
    wheel's own motion at a steady acceleration cancels (a lock or a spin-up adds little
    at 1 kHz). Exponentially averaged with gain ``k``."""
    if y == -math.inf:
        ss[i_y] = math.nan
        ss[i_y2] = math.nan
        return ss[i_s2]
    y1, y2 = ss[i_y], ss[i_y2]
    ss[i_y2] = y1
    ss[i_y] = y
    if math.isfinite(y1) and math.isfinite(y2):
        d = (y - y1) - (y1 - y2)
        ss[i_s2] += k * (d * d / 6.0 - ss[i_s2])
    return ss[i_s2]


@njit
def speed_step(sp, ss, w_f, w_r, valid_f, valid_r, ax, q, valid_imu, az, out):
    """One sample of the filter (module docstring) into ``out`` (layout ``SO_*``)."""
    dt = sp[SP_DT]
    y_f = y_r = -math.inf
    if valid_f and math.isfinite(w_f):
        y_f = w_f * sp[SP_R_F]
    if valid_r and math.isfinite(w_r):
        y_r = w_r * sp[SP_R_R]
    y = max(y_f, y_r)
    if math.isnan(ss[SS_V]):                # first sample: the wheels roll freely
        ss[SS_Y_F] = y_f if y_f > -math.inf else math.nan
        ss[SS_Y_R] = y_r if y_r > -math.inf else math.nan
        out[SO_BIAS] = ss[SS_B]
        out[SO_PITCH] = ss[SS_THETA]
        out[SO_PITCH_ACC] = 0.0
        if y == -math.inf:
            out[SO_V] = math.nan
            out[SO_A] = math.nan
            out[SO_FREE] = 0.0
            return
        ss[SS_V] = y
        ss[SS_PVV] = sp[SP_R]               # a measurement now (module docstring)
        ss[SS_Q_PREV] = q
        out[SO_V] = y
        out[SO_A] = 0.0
        out[SO_FREE] = 1.0
        return
    a_prev = ss[SS_A]
    if valid_imu and math.isfinite(ax) and math.isfinite(q):
        if math.isfinite(ss[SS_Q_PREV]):
            ss[SS_PITCH_ACC] += sp[SP_K_QD] * ((q - ss[SS_Q_PREV]) / dt - ss[SS_PITCH_ACC])
        ss[SS_Q_PREV] = q
        if sp[SP_TILT] != 0.0:
            ss[SS_THETA] += q * dt
            th = ss[SS_THETA]
            if math.isfinite(az):
                ss[SS_A] = ax * math.cos(th) + az * math.sin(th)
            else:
                ss[SS_A] = (ax + sp[SP_G] * math.sin(th)) / math.cos(th)
        else:
            ss[SS_A] = ax
        qv = sp[SP_Q_V]
    else:
        qv = 25.0 * sp[SP_Q_V]               # holding the last acceleration: less sure
    # predict: v' = v + (a - b) dt, b' = b, with the mean of the period's two
    # acceleration samples (trapezoid: the apply ramps a by ~10 m/s^2 in 0.1 s)
    b = ss[SS_B]
    a = 0.5 * (ss[SS_A] + a_prev) - b
    v = ss[SS_V] + a * dt
    pvv0, pvb0, pbb0 = ss[SS_PVV], ss[SS_PVB], ss[SS_PBB]
    pvv = pvv0 - 2.0 * dt * pvb0 + dt * dt * pbb0 + qv
    pvb = pvb0 - dt * pbb0
    pbb = pbb0 + sp[SP_Q_B]
    k_n = sp[SP_K_NOISE]
    s2_f = _wheel_noise(ss, SS_Y_F, SS_Y2_F, SS_S2_F, y_f, k_n)
    s2_r = _wheel_noise(ss, SS_Y_R, SS_Y2_R, SS_S2_R, y_r, k_n)
    free = False
    if y > -math.inf:
        # the noise of the wheel that gives y: it widens both rules' thresholds by
        # `innovation_gate` of its standard deviations (a reading is never taken because
        # its noise put it high: that would drive the estimate up along the noise)
        s2 = s2_f if y_f >= y_r else s2_r
        gate = sp[SP_GATE] * math.sqrt(s2)
        free_roll = abs(ss[SS_A]) < FREE_ACCEL and v > 0.0 and \
            (v - y) <= sp[SP_FREE_SLIP] * v + gate
        if free_roll or y - v > gate:
            # a wheel faster than the estimate under braking: partly the pitch motion of
            # the hub (rear touch-down), so it pulls only with 10x the noise
            R = max(sp[SP_R], s2)
            s = pvv + (R if free_roll else 100.0 * R)
            kv, kb = pvv / s, pvb / s
            e = y - v
            v += kv * e
            b += kb * e
            pvv, pvb, pbb = (1.0 - kv) * pvv, (1.0 - kv) * pvb, pbb - kb * pvb
            free = True
    v = max(v, 0.0)
    ss[SS_V] = v
    ss[SS_B] = b
    ss[SS_PVV], ss[SS_PVB], ss[SS_PBB] = pvv, pvb, pbb
    out[SO_V] = v
    out[SO_A] = a
    out[SO_BIAS] = b
    out[SO_PITCH] = ss[SS_THETA]
    out[SO_PITCH_ACC] = ss[SS_PITCH_ACC]
    out[SO_FREE] = 1.0 if free else 0.0


class SpeedEstimator:
    """Per-sample `step`; `reset` before a run. The sample is the compiled
    :func:`speed_step` on this object's arrays ``sp`` (parameters) and ``ss`` (state)."""

    def __init__(self, config: EstimationConfig | None, r_f: float, r_r: float,
                 dt: float, g: float = 9.81):
        self.config = config or EstimationConfig()
        self.r_f, self.r_r = float(r_f), float(r_r)
        self.dt, self.g = float(dt), float(g)
        self.sp = speed_params(self.config, self.r_f, self.r_r, self.dt, self.g)
        self.ss = np.zeros(SS_SIZE)
        self._out = np.zeros(SO_SIZE)
        self.reset()

    def reset(self) -> None:
        speed_reset(self.sp, self.ss)

    v = property(lambda self: float(self.ss[SS_V]), doc="estimated speed [m/s]")
    b = property(lambda self: float(self.ss[SS_B]), doc="accelerometer bias [m/s^2]")
    theta = property(lambda self: float(self.ss[SS_THETA]), doc="integrated pitch [rad]")

    def step(self, w_f: float, w_r: float, valid_f: bool, valid_r: bool,
             ax: float, q: float, valid_imu: bool, az: float = math.nan) -> SpeedEstimate:
        out = self._out
        speed_step(self.sp, self.ss, float(w_f), float(w_r), bool(valid_f), bool(valid_r),
                   float(ax), float(q), bool(valid_imu), float(az), out)
        return speed_estimate(out)


def speed_estimate(out) -> SpeedEstimate:
    """:class:`SpeedEstimate` of :func:`speed_step`'s ``out`` array."""
    v, a, bias, pitch, pitch_acc, free = out.tolist()
    return SpeedEstimate(v, a, bias, pitch, pitch_acc, free != 0.0)
