"""Settings of the estimators and the ``auto`` set-point policy: the ``estimation:`` block.

In a controller file (ROS 2 parameter format) the block flattens to ``estimation.<name>``
(e.g. ``estimation.setpoint_policy``), like the other dotted parameters; `parameter_specs()`
lists every name with default, description and range (:mod:`.schema`). A controller file without the
block has ``ControllerConfig.estimation = None``: such a controller takes the scenario's
set-point, and the vehicle speed of ``speed_source: estimated`` comes from a
`SpeedEstimator` with these defaults.

What each group means: `speed_estimator` (Kalman filter), `friction_estimator`
(per-wheel mu-slip identification and mu-jump detection), `setpoint_policy`.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from . import schema
from .schema import ParamSpec, param

SETPOINT_POLICIES = ("auto", "scenario")
PREFIX = "estimation."


@dataclass(frozen=True)
class EstimationConfig:
    # -- vehicle speed: rule-based Kalman filter (speed_estimator.py)
    accel_noise: float = param(0.05, "IMU acceleration noise std of the speed Kalman filter "
                               "(process noise)", "m/s^2", lo=1e-6, hi=100.0)
    bias_walk: float = param(0.0, "accelerometer bias random walk; 0 = bias not estimated",
                             "m/s^2/sqrt(s)", lo=0.0, hi=10.0)
    wheel_noise: float = param(0.05, "free-rolling wheel speed r w noise std", "m/s",
                               lo=1e-6, hi=10.0)
    free_slip: float = param(0.003, "apparent slip below which a wheel counts as free "
                             "rolling", lo=0.0, hi=0.2)
    tilt_compensation: bool = param(True, "remove g sin(pitch) from the accelerometer with "
                                    "the integrated pitch rate")
    noise_time: float = param(0.05, "averaging time of each wheel speed's online noise "
                              "estimate (speed_step; the jump test's bound in friction_step)",
                              "s", lo=1e-3, hi=10.0)
    innovation_gate: float = param(3.0, "a wheel speed corrects the estimate only beyond this "
                                   "many of its noise standard deviations (speed_step)",
                                   lo=0.0, hi=100.0)
    # -- friction (friction_estimator.py)
    theta2_min: float = param(4.0, "smallest Burckhardt theta2 of the model bank", lo=0.1,
                              hi=1e4)
    theta2_max: float = param(400.0, "largest Burckhardt theta2 of the model bank", lo=0.1,
                              hi=1e4)
    theta2_count: int = param(64, "models in the bank (geometric theta2 grid)", lo=1, hi=200)
    forgetting: float = param(0.9995, "RLS forgetting factor per sample", lo=0.5, hi=1.0)
    relaxation_length: float = param(0.2, "tyre relaxation length assumed by the friction "
                                     "estimator", "m", lo=0.0, hi=5.0)
    residual_time: float = param(0.005, "low-pass time constant of the mu residual (jump "
                                 "test)", "s", lo=0.0, hi=1.0)
    jump_threshold: float = param(0.2, "|residual| / mu_peak estimate that declares a mu jump",
                                  lo=0.0, hi=10.0)
    jump_min: float = param(0.04, "smallest |residual| that declares a mu jump", lo=0.0,
                            hi=10.0)
    jump_hold: float = param(0.005, "jump test (CUSUM): time a residual at its bound takes to "
                             "declare a jump", "s", lo=0.0, hi=1.0)
    jump_drift: float = param(0.5, "jump test (CUSUM): residual / bound below this drains the "
                              "sum (the test's drift)", lo=0.0, hi=0.99)
    jump_noise: float = param(4.0, "jump test: the bound is at least this many noise standard "
                              "deviations of the residual (from the wheel speed's noise)",
                              lo=0.0, hi=100.0)
    # -- set-point policy (setpoint_policy.py)
    setpoint_policy: str = param("scenario", "who chooses the slip set-point",
                                 choices=SETPOINT_POLICIES)
    margin: float = param(0.01, "auto: lambda* where the fitted mu is (1 - margin) of its "
                          "peak", lo=0.0, hi=0.5)
    search_start: float = param(0.02, "auto: lambda* at the start of a search", lo=0.0, hi=1.0)
    search_rate: float = param(1.5, "auto: lambda* ramp while searching", "1/s", lo=1e-3,
                               hi=100.0)
    confirm_slip: float = param(0.01, "auto: slip beyond the target that ends a search",
                                lo=0.0, hi=0.5)
    slip_cap: float = param(0.45, "auto: largest set-point", lo=0.01, hi=1.0)
    track_rate: float = param(0.5, "auto: lambda* rate limit after the search", "1/s",
                              lo=1e-3, hi=100.0)
    restart_factor: float = param(0.5, "auto: search restart at this fraction of lambda* "
                                  "after a mu jump", lo=0.0, hi=1.0)
    search_window: float = param(0.0, "auto: the search ends only once the measured mu, "
                                 "averaged over windows of this length, has stopped rising "
                                 "with the slip (search_slope); 0 = the fit alone ends it",
                                 "s", lo=0.0, hi=1.0)
    search_slope: float = param(0.5, "auto: mu counts as no longer rising below this "
                                "relative rise per unit of slip (window to window)",
                                lo=0.0, hi=100.0)
    search_min_front: float = param(0.0, "auto: the front wheel's search ends no sooner "
                                    "than this long after its fit (re)started, past the "
                                    "first application's transient (a fit of it puts a "
                                    "flat curve's target far below the peak); the rear's "
                                    "search, and with 0 the front's, after 30 samples",
                                    "s", lo=0.0, hi=10.0)
    search_hold: bool = param(False, "auto: with search_window, the search ramp waits while "
                              "the slip runs ahead of lambda* (the first application's "
                              "overshoot)")
    probe_slip: float = param(0.01, "auto: after the search, lambda* + probe_slip is tried "
                              "in every other window and the offset moves by it "
                              "(perturb and observe); 0 = off", lo=0.0, hi=0.2)
    probe_time: float = param(0.25, "auto: length of a probe window", "s", lo=0.01,
                              hi=10.0)
    probe_gain: float = param(0.005, "auto: change of the window's mean mu, relative, that "
                              "moves the offset", lo=0.0, hi=1.0)
    prefill_rate: float = param(0.0, "auto: extra torque rate of the first application "
                                "(brake apply); 0 = off", "N m/s", lo=0.0, hi=1e6)
    prefill_fit_end: bool = param(False, "auto: the first application's pre-fill ends once "
                                  "the fit's own end test is met, even while the search "
                                  "goes on (search_window)")
    dump_slip: float = param(0.0, "auto: as the slip passes lambda* + dump_slip the torque is "
                             "cut to 0.8 r Fz mu (deep-slip dump); 0 = off", lo=0.0, hi=1.0)
    # -- rear-lift protection (lift_guard.py)
    lift_guard: bool = param(False, "rear-lift protection: cap the front torque near "
                             "g l_f / h")
    lift_margin: float = param(0.03, "lift guard: deceleration reference (1 - margin) "
                               "g l_f / h", lo=0.0, hi=0.5)
    lift_extra: float = param(0.1, "lift guard: reference lowered by this x g l_f / h while "
                              "lifted", lo=0.0, hi=0.5)
    lift_pitch: float = param(0.12, "lift guard: integrated pitch that means the rear is up",
                              "rad", lo=0.0, hi=1.0)
    lift_gain: float = param(50.0, "lift guard: cap rate per m/s^2 of deceleration error, "
                             "x m r_f", "1/s", lo=0.0, hi=1e4)
    lift_start: float = param(0.0, "lift guard: the cap starts at this fraction of the "
                              "front torque that decelerates the nominal bike at the "
                              "reference; 0 = at T_max", lo=0.0, hi=2.0)
    lift_rise: float = param(0.0, "lift guard: largest rise rate of the cap, and only while "
                             "it binds; 0 = the fall law's rate, binding or not", "N m/s",
                             lo=0.0, hi=1e6)

    def replace(self, **changes) -> EstimationConfig:
        return dataclasses.replace(self, **changes)


def parameter_specs() -> tuple[ParamSpec, ...]:
    """The `ParamSpec` of every ``estimation.*`` parameter (for a node to declare)."""
    return tuple(schema.specs(EstimationConfig, PREFIX))


def to_parameters(cfg: EstimationConfig) -> dict[str, Any]:
    return schema.to_flat(cfg, PREFIX)


def from_parameters(params: Mapping[str, Any], base: EstimationConfig | None = None
                    ) -> tuple[EstimationConfig, list[str]]:
    """Config from flat ``estimation.*`` parameters (prefix optional); returns (config,
    reasons) with one reason per unknown name or wrongly typed value."""
    return schema.block_from_flat(base or EstimationConfig(), params, PREFIX)


def validate(cfg: EstimationConfig) -> list[str]:
    """Every reason `cfg` is refused (range and consistency rules); empty = accepted."""
    r = schema.violations(cfg, PREFIX)
    if not cfg.theta2_min <= cfg.theta2_max:
        r.append(f"{PREFIX}theta2_min = {cfg.theta2_min:g} must be <= theta2_max = "
                 f"{cfg.theta2_max:g}")
    if not cfg.search_start < cfg.slip_cap:
        r.append(f"{PREFIX}search_start = {cfg.search_start:g} must be below slip_cap = "
                 f"{cfg.slip_cap:g}")
    return r
