"""Rear-lift protection: a cap on the front brake torque that keeps the rear wheel down.

The rear unloads when the deceleration reaches the load-transfer limit ``g l_f / h``
(static load transfer, DESIGN.md sec. 4: N_r = m (g l_f - a h) / L), whatever the front
tyre could carry. The guard knows the nominal vehicle only (``l_f``, ``h``, ``m``,
``r_f`` of the model vehicle file), so it watches two measured signals:

* the estimated deceleration ``-a_hat`` (speed estimator: the IMU's acceleration), with
  the pitch inertia's share of the load transfer ``I_pitch pitch_acc / (m h)`` (pitch_acc
  from the gyro, as the friction estimator's load model), against
  ``a_ref = (1 - lift_margin) g l_f / h``;
* the body pitch ``theta`` integrated from the IMU pitch rate: beyond ``lift_pitch`` (more
  than the suspension's dive at the limit) the bike is rotating about the front contact,
  i.e. the rear is off the ground: the real limit is below the nominal one (CoG higher
  or further back). At each lift the reference is learned as ``(1 - lift_margin)`` x the
  deceleration the rear came up at (never raised again), and while the pitch stays
  beyond ``lift_pitch`` it is a further ``lift_extra g l_f / h`` lower, or the tipping
  limit of the rotated body where that is lower (`tip_scale`: the limit falls as the
  bike rotates about its front contact, to 0 with the CoG over it), so the bike rotates
  back onto its rear wheel. With the constant offset only, a bike that lifted near its
  limit (lighter and with a higher CoG than the nominal one) was held at about the level
  bike's limit while that of the rotated one fell below it, and went slowly over.

Per sample: while ``-a_hat > a_ref`` the cap starts at the front torque commanded last
and falls at ``lift_gain (-a_hat - a_ref) m r_f`` [N m/s]; below ``a_ref`` it rises at
the same law (so a lift-limited stop settles at ``a_ref`` from below) up to ``T_max``,
where it has no effect. The owner cuts the front controller's torque integrator to the
cap before its step (as the estimated loop does with a mu-drop limit).

Feed-forward start (``lift_start > 0``): the measured deceleration lags the torque
(actuator, tyre relaxation) and the suspension's dive unloads the rear before the static
limit is reached, so a feedback-only cap lets a fast first application lift the rear
before it acts. The cap then starts at ``lift_start T_static``, with ``T_static = m a_ref
r_f + J_f a_ref / r_f`` the front torque that decelerates the nominal bike at ``a_ref``
with the front wheel alone (wheel equation (20) with ``dw/dt = a / r_f``; near the limit
the rear carries almost nothing), and (``lift_rise > 0``) rises at most at ``lift_rise``
N m/s and only while it binds (the front torque commanded last within one rise step of
it): during the first application or on a low-friction road the deceleration is far
below ``a_ref`` without the cap being the reason, and the cap must not wind up to
``T_max`` there; a bike heavier than the nominal one raises it to its own limit.

The sample is the compiled :func:`guard_step` on the arrays ``gp`` (parameters, layout
``GP_*``) and ``gs`` (state, ``GS_*``); `LiftGuard` holds them (a node), the offline loop
(``moto_brake_eval.loop_kernel``) calls the same function on them.
"""
from __future__ import annotations

import math

import numpy as np

from moto_brake_jit import njit

from .estimation_config import EstimationConfig

# gp: parameters of `guard_step`
(GP_ENABLED, GP_T_MAX, GP_MARGIN, GP_EXTRA, GP_PITCH_LIFT, GP_K, GP_KP, GP_CAP0,
 GP_RISE, GP_TIP) = range(10)
GP_SIZE = 10
# gs: state
GS_CAP, GS_LIFTED, GS_LEARNED = range(3)
GS_SIZE = 3


@njit
def guard_step(gp, gs, a_hat, pitch, T_front_prev, pitch_acc):
    """The front torque cap for this sample [N m] (``T_max``: no limit); module docstring."""
    if gp[GP_ENABLED] == 0.0 or not math.isfinite(a_hat):
        return gs[GS_CAP]
    if math.isfinite(pitch_acc):
        a_hat = a_hat + gp[GP_KP] * pitch_acc
    lifted = math.isfinite(pitch) and pitch > gp[GP_PITCH_LIFT]
    if lifted and gs[GS_LIFTED] == 0.0:
        # the rear came up at this deceleration: the bike's real limit is below it
        # (CoG higher or further back than the nominal vehicle's)
        gs[GS_LEARNED] = min(gs[GS_LEARNED], gp[GP_MARGIN] * -a_hat)
    gs[GS_LIFTED] = 1.0 if lifted else 0.0
    ref = min(gs[GS_LEARNED] - gp[GP_EXTRA],
              gs[GS_LEARNED] * tip_scale(gp[GP_TIP], pitch - gp[GP_PITCH_LIFT])) \
        if lifted else gs[GS_LEARNED]
    err = -a_hat - ref
    if err > 0.0:
        gs[GS_CAP] = max(0.0, min(gs[GS_CAP], T_front_prev) - gp[GP_K] * err)
    elif gs[GS_CAP] < gp[GP_T_MAX]:
        rise = gp[GP_RISE]
        if rise <= 0.0:
            gs[GS_CAP] = min(gp[GP_T_MAX], gs[GS_CAP] - gp[GP_K] * err)
        elif T_front_prev >= gs[GS_CAP] - rise - 0.01 * gs[GS_CAP]:
            # the cap is what holds the front torque down: it may rise, slowly
            gs[GS_CAP] = min(gp[GP_T_MAX], gs[GS_CAP] + min(rise, -gp[GP_K] * err))
    return gs[GS_CAP]


@njit
def tip_scale(tip, rotation):
    """The tipping limit of a bike rotated by ``rotation`` [rad] about the front contact,
    relative to the level one: ``tan(tip - rotation) / tan(tip)``, ``tip = atan(l_f / h)``
    (the CoG's angle from the vertical over the front contact; balance of the
    deceleration's moment ``m a (h cos + l_f sin)`` against the weight's ``m g (l_f cos - h
    sin)``). 0 once the CoG is over the contact."""
    if not rotation > 0.0:
        return 1.0
    if rotation >= tip:
        return 0.0
    return math.tan(tip - rotation) / math.tan(tip)


def guard_reset(gp, gs, a_ref):
    """The state of a new run: the cap at its start (``lift_start``), no lift seen (plain
    Python: called between runs only)."""
    gs[GS_CAP] = gp[GP_CAP0]
    gs[GS_LIFTED] = 0.0
    gs[GS_LEARNED] = a_ref


class LiftGuard:
    def __init__(self, config: EstimationConfig | None, vehicle, dt: float, T_max: float):
        c = config or EstimationConfig()
        self.enabled = bool(c.lift_guard)
        self.dt = float(dt)
        self.T_max = float(T_max)
        self.a_lim = vehicle.g * vehicle.l_f / vehicle.h
        self.a_ref = (1.0 - c.lift_margin) * self.a_lim
        self.margin = 1.0 - c.lift_margin
        self.extra = c.lift_extra * self.a_lim
        self.pitch_lift = c.lift_pitch
        self.k = c.lift_gain * vehicle.mass * vehicle.r_f * self.dt
        # rear load N_r = m g l_f / L + (m h a + I_pitch pitch_acc) / L (the friction
        # estimator's load model, (25) with the pitch inertia): the rear lifts when
        # -(a + I_pitch pitch_acc / (m h)) reaches g l_f / h
        self.kp = vehicle.I_pitch / (vehicle.mass * vehicle.h)
        self.T_static = self.a_ref * (vehicle.mass * vehicle.r_f + vehicle.J_f / vehicle.r_f)
        self.cap0 = min(self.T_max, c.lift_start * self.T_static) if c.lift_start > 0.0 \
            else self.T_max
        self.rise = c.lift_rise * self.dt       # N m per sample; 0: the fall law's rate
        self.gp = np.zeros(GP_SIZE)
        self.gp[:] = (1.0 if self.enabled else 0.0, self.T_max, self.margin, self.extra,
                      self.pitch_lift, self.k, self.kp, self.cap0, self.rise,
                      math.atan2(vehicle.l_f, vehicle.h))
        self.gs = np.zeros(GS_SIZE)
        self.reset()

    def reset(self) -> None:
        guard_reset(self.gp, self.gs, self.a_ref)

    cap = property(lambda self: float(self.gs[GS_CAP]), doc="front torque cap [N m]")
    lifted = property(lambda self: bool(self.gs[GS_LIFTED]), doc="pitch beyond lift_pitch")
    learned = property(lambda self: float(self.gs[GS_LEARNED]),
                       doc="the deceleration reference after the lifts seen so far")

    def step(self, a_hat: float, pitch: float, T_front_prev: float,
             pitch_acc: float = 0.0) -> float:
        """The front torque cap for this sample [N m] (``T_max``: no limit)."""
        return float(guard_step(self.gp, self.gs, float(a_hat), float(pitch),
                                float(T_front_prev), float(pitch_acc)))
