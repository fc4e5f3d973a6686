"""Baseline slip controllers beside S-SOSM, with `SlipController`'s interface.

`RuleAbs` - the rule-based ABS control cycle of the Bosch Automotive Handbook (section
"Antilock braking system (ABS)", the braking-control cycle at a high coefficient of
friction: phases of pressure build-up, hold and reduction switched on the wheel's
circumferential deceleration threshold -a, its acceleration thresholds +a and +A and
the slip threshold lambda_1; about 5-12 cycles per second). Here on brake torque, per
sample (`RuleAbsConfig` thresholds; the first application's rate in T_max per second,
the dump and reapply rates in T_lock per second, T_lock the torque at the last dump, so
the modulation scales with the torque the road carries):

  APPLY    first application, torque ramps at ``apply_rate`` until -a (-> HOLD) or
           lambda > lambda_1 (-> DUMP);
  HOLD     torque held; lambda > lambda_1 -> DUMP; the deceleration back below -a
           without reaching lambda_1 -> REAPPLY;
  DUMP     torque falls at ``dump_rate`` until the wheel has stopped decelerating
           (acceleration > -a) with lambda below lambda_1 -> RECOVER (the torque where
           the dump began is remembered, T_lock);
  RECOVER  torque held while the wheel spins up; acceleration above +A -> FAST;
           below +a with lambda < lambda_1 -> REAPPLY; lambda > lambda_1 still falling
           -> DUMP;
  FAST     torque rises at ``apply_rate`` to ``reapply_fast`` x T_lock -> REAPPLY;
  REAPPLY  slow build-up at ``reapply_rate`` until -a or lambda_1 -> DUMP (a new cycle).

lambda_1 is the slip set-point plus ``slip_offset``, so the scenario's or the ``auto``
policy's lambda* moves it. `ControlOutput.region` reports the phase (`RULE_PHASES`).

`PISlip` - a PI slip controller, ``T = T_max (kp e + ki int e)``, ``e = lambda* -
lambda`` (slip low-passed over ``slip_filter``), clamped to [0, T_max] with
back-calculation anti-windup (the integrator is reset to the clamped output: no wind-up
at either bound).

Both share the shell of the S-SOSM controller (`kernel.controller_step`): the input check
and fail-safe (hold ``invalid_hold_time``, then ramp down at ``release_rate``), the
cut-out hand-back (`kernel.handback_torque`: the rider's demand, else the mean of about
the last ``handback_time`` of torque), the rider's demand as an upper bound
(`kernel.rider_limit`) and the same torque bounds.
"""
from __future__ import annotations

import math

from .baseline_config import PIConfig, RuleAbsConfig, settings
from .config import ControllerConfig
from .controller import ControlOutput, check_retune, checked_radius
from .kernel import (FAULT_INVALID, FAULT_NAN, FAULT_SATURATED, MODE_ACTIVE, MODE_CUTOUT,
                     MODE_FAILSAFE, MODE_IDLE, PHASE_CUTOUT, PHASE_FAILSAFE, PHASE_IDLE,
                     PHASE_SOSM, V_EPS, handback_coefficient, handback_torque, rider_limit,
                     track_mean)

APPLY, HOLD, DUMP, RECOVER, FAST, REAPPLY = range(6)
RULE_PHASES = ("APPLY", "HOLD", "DUMP", "RECOVER", "FAST", "REAPPLY")


class BaselineController:
    """The shell: input check, cut-out, rider's demand, torque bounds; `_law` is the rest."""

    _T: float  # the torque the law holds now (property T)

    def __init__(self, config: ControllerConfig, wheel: str, dt: float | None = None,
                 wheel_radius: float = 0.3, validate: bool = True):
        self.wheel = wheel
        self.r = checked_radius(config, wheel, wheel_radius, validate)
        self.dt = float(dt if dt is not None else config.dt)
        self._configure(config)
        self.reset()

    def _configure(self, config: ControllerConfig) -> None:
        """Everything the parameters determine; the controller's state is left alone."""
        self.config = config
        self.T_max = float(config.wheel(self.wheel).T_max)
        self.settings = settings(config.controller, config.baseline)
        self.v_off = config.cutout_speed
        self.v_on = config.cutout_speed + config.cutout_hysteresis
        self.release = 1.0 if config.cutout_mode == "release" else 0.0
        self.release_step = config.release_rate * self.dt
        self.c_mean = handback_coefficient(config.handback_time, self.dt)
        self.keep = 1.0 - config.handback_margin
        self.deep_slip = config.handback_slip

    def retune(self, config: ControllerConfig, validate: bool = True) -> None:
        """New parameters from the next sample on (a live ``set_parameters``); the state
        (torque, phase, filters) carries over; kind and period stay. ``validate=False``:
        the caller checked ``config`` (`SlipController.retune`)."""
        check_retune(self.config, config, self.wheel, validate)
        self._configure(config)
        self._T = min(self._T, self.T_max)

    def reset(self, torque: float = 0.0) -> None:
        self._T = min(max(float(torque), 0.0), self.T_max)
        self.mean = self._T
        self.handed = self._T
        self.mode = MODE_IDLE
        self.phase = PHASE_IDLE
        self.invalid_t = 0.0
        self.region = 0
        self.region_switches = 0
        self._reset_law()

    T = property(lambda self: self._T, lambda self, x: self._set_T(float(x)),
                 doc="torque the next sample starts from [N m]")
    z_max = 0.0

    def _set_T(self, x: float) -> None:
        self._T = x

    def step(self, wheel_speed: float, vehicle_speed: float, slip_setpoint: float,
             valid: bool = True, rider: float = math.nan) -> ControlOutput:
        """Answer one sensor sample (`SlipController.step`); ``rider``: the rider's brake
        demand [N m] (NaN: none), which the torque never exceeds."""
        w, v, sp = float(wheel_speed), float(vehicle_speed), float(slip_setpoint)
        if not (valid and math.isfinite(w) and math.isfinite(v) and math.isfinite(sp)):
            return self._failsafe(valid, w, v, sp)
        lam = (v - w * self.r) / v if v > V_EPS else 0.0
        if self.mode == MODE_ACTIVE:
            if v < self.v_off:
                return self._cutout(lam, sp, rider)
        elif v > self.v_on:
            self.mode, self.phase = MODE_ACTIVE, PHASE_SOSM
            self.mean = self._T
            self._activate(w, lam)
        else:
            return self._cutout(lam, sp, rider)
        self.invalid_t = 0.0
        T_prev = self._T
        T, aux = self._law(w, lam, sp)
        limit = rider_limit(self.T_max, rider)
        flags = 0
        if T <= 0.0 or T >= limit:
            T = min(max(T, 0.0), max(limit, 0.0))
            flags = FAULT_SATURATED
        self._T = T
        self._clamped(T)
        self.mean = track_mean(self.mean, T, self.c_mean)
        return ControlOutput(T, lam, lam - sp, aux, 0.0, 0.0, 0.0, self.region, PHASE_SOSM,
                             MODE_ACTIVE, flags, (T - T_prev) / self.dt, self.region_switches,
                             sp)

    def _cutout(self, lam: float, sp: float, rider: float) -> ControlOutput:
        entering = self.mode == MODE_ACTIVE
        self.mode, self.phase, self.invalid_t = MODE_CUTOUT, PHASE_CUTOUT, 0.0
        self._T = min(handback_torque(entering, self._T, self.mean, rider, self.release,
                                      self.release_step, self.keep, lam > self.deep_slip,
                                      self.c_mean, self.handed), self.T_max)
        if entering:
            self.handed = self._T
        return ControlOutput(self._T, lam, lam - sp, 0.0, 0.0, 1.0, 0.0, self.region,
                             PHASE_CUTOUT, MODE_CUTOUT, 0, 0.0, self.region_switches, sp)

    def _failsafe(self, valid: bool, w: float, v: float, sp: float) -> ControlOutput:
        flags = FAULT_INVALID if not valid else 0
        if not (math.isfinite(w) and math.isfinite(v) and math.isfinite(sp)):
            flags |= FAULT_NAN
        self.invalid_t += self.dt
        if self.invalid_t > self.config.invalid_hold_time:
            self._T = max(0.0, self._T - self.release_step)
        self.handed = self._T     # a cut-out after the fail-safe holds what it left
        if self.mode != MODE_CUTOUT:
            self.mode, self.phase = MODE_FAILSAFE, PHASE_FAILSAFE
        return ControlOutput(self._T, math.nan, math.nan, 0.0, 0.0, 1.0, 0.0, self.region,
                             self.phase, self.mode, flags, 0.0, self.region_switches, sp)

    def _to(self, phase: int) -> None:
        if phase != self.region:
            self.region = phase
            self.region_switches += 1

    # the law: subclasses
    def _reset_law(self) -> None: ...
    def _activate(self, w: float, lam: float) -> None: ...
    def _clamped(self, T: float) -> None: ...

    def _law(self, w: float, lam: float, sp: float) -> tuple[float, float]:
        raise NotImplementedError


class RuleAbs(BaselineController):
    """Rule-based ABS cycle (module docstring); ``s_dot_hat`` reports the wheel's
    circumferential acceleration r dw/dt [m/s^2] the rules use."""
    settings: RuleAbsConfig

    def _reset_law(self) -> None:
        self.w_prev = math.nan
        self.acc = 0.0
        self.T_lock = self.T_max
        self.region = APPLY

    def _activate(self, w: float, lam: float) -> None:
        self.w_prev = w
        self.acc = 0.0
        self._to(APPLY)

    def _law(self, w: float, lam: float, sp: float) -> tuple[float, float]:
        c, dt, Tm = self.settings, self.dt, self.T_max
        raw = (w - self.w_prev) * self.r / dt if self.w_prev == self.w_prev else 0.0
        self.w_prev = w
        k = 1.0 - math.exp(-dt / c.accel_filter) if c.accel_filter > 0.0 else 1.0
        self.acc += k * (raw - self.acc)
        acc, lam1, T = self.acc, sp + c.slip_offset, self._T
        decel = -acc
        ph = self.region
        if ph in (APPLY, REAPPLY, HOLD) and lam > lam1:
            self.T_lock = T
            ph = DUMP
        elif ph in (APPLY, REAPPLY) and decel > c.decel_threshold:
            ph = HOLD if ph == APPLY else DUMP
            if ph == DUMP:
                self.T_lock = T
        elif ph == HOLD and decel < c.decel_threshold:
            ph = REAPPLY
        elif ph == DUMP and acc > -c.decel_threshold and lam < lam1:
            ph = RECOVER
        elif ph == RECOVER:
            if acc > c.accel_high:
                ph = FAST
            elif acc < c.accel_threshold and lam < lam1:
                ph = REAPPLY
            elif lam > lam1 and acc < 0.0:
                ph = DUMP
        elif ph == FAST and T >= c.reapply_fast * self.T_lock:
            ph = REAPPLY
        self._to(ph)
        if ph == APPLY or ph == FAST:
            T += c.apply_rate * Tm * dt
        elif ph == DUMP:
            T -= c.dump_rate * self.T_lock * dt
        elif ph == REAPPLY:
            T += c.reapply_rate * self.T_lock * dt
        return T, acc


class PISlip(BaselineController):
    """PI slip controller with back-calculation anti-windup (module docstring);
    ``s_dot_hat`` reports the integrator [N m]."""
    settings: PIConfig

    def _reset_law(self) -> None:
        self.integral = self._T / self.T_max   # [T_max]
        self.lam_f = 0.0
        self.e = 0.0

    def _activate(self, w: float, lam: float) -> None:
        self.lam_f = lam
        self.integral = self._T / self.T_max

    def _set_T(self, x: float) -> None:
        # the estimated loop's pre-fill / torque cut: the integrator takes the new torque
        self._T = x
        self.integral = x / self.T_max - self.settings.kp * self.e

    def _law(self, w: float, lam: float, sp: float) -> tuple[float, float]:
        c, dt = self.settings, self.dt
        k = 1.0 - math.exp(-dt / c.slip_filter) if c.slip_filter > 0.0 else 1.0
        self.lam_f += k * (lam - self.lam_f)
        self.e = e = sp - self.lam_f
        self.integral += c.ki * e * dt
        return self.T_max * (c.kp * e + self.integral), self.integral * self.T_max

    def _clamped(self, T: float) -> None:
        # back-calculation: the integrator is what makes the clamped output exact
        self.integral = T / self.T_max - self.settings.kp * self.e


BASELINE_CLASSES = {"rule_abs": RuleAbs, "pi": PISlip}
