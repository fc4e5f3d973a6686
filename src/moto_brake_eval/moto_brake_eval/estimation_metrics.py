"""Figures of the estimators in a run: speed-estimate error, mu-jump detection delay.

For a `RunRecord` with the estimation columns (``v_hat``, ``jump_f``, ``jump_r``; runs
without estimation have NaN / 0 there and give None):

* `speed_error_rms` - ``sqrt(mean(((v_hat - v) / v)^2))`` over the samples above the
  cut-out speed (the part where the controllers use the estimate);
* `jump_delays` - per wheel, the time from the first sample whose contact point is on a
  new road segment (front at ``x + l_f``, rear at ``x - l_r``, as the model places them)
  to the first jump the wheel's estimator declared from then on; None where the road
  does not change under that wheel or no jump was declared;
* `recorded_jump_delays` - the same from the record alone (a bag): the front wheel's road
  changes where the recorded ``mu_peak`` (the peak of the road under the front wheel)
  changes, the rear's one wheelbase of travel later (speed-triggered jumps included);
* `estimation_figures` - the figures `moto-brake evaluate` adds for a run with estimation;
* `ground_truth_figures` - the figures a campaign stores per case (`GROUND_TRUTH_TYPES`),
  the delays from the road profile the run ended on, where "no road change" (NaN) and
  "changed, never declared" (inf) are told apart.
"""
from __future__ import annotations

import numpy as np


def speed_error_rms(rec) -> float | None:
    v, v_hat = np.asarray(rec.v, dtype=float), np.asarray(rec.v_hat, dtype=float)
    above = (v > rec.cutout_speed) & np.isfinite(v_hat)
    if not above.any():
        return None
    err = (v_hat[above] - v[above]) / v[above]
    return float(np.sqrt(np.mean(err * err)))


def jump_delays(rec, road_profile, vehicle) -> dict:
    """``{"front": s | None, "rear": s | None}``."""
    return _delays(rec, _road_changes(rec, road_profile, vehicle))


def _road_changes(rec, road_profile, vehicle) -> dict:
    """Per wheel, the first sample whose contact point is on another segment of the
    profile than the run's first sample, or None."""
    if len(road_profile.segments) < 2:
        return {"front": None, "rear": None}
    x = np.asarray(rec.x, dtype=float)
    starts = {}
    for wheel, offset in (("front", vehicle.l_f), ("rear", -vehicle.l_r)):
        seg = np.array([road_profile.index_at(p + offset) for p in x])
        change = np.nonzero(np.diff(seg))[0]
        starts[wheel] = int(change[0] + 1) if len(change) else None
    return starts


def recorded_jump_delays(rec, wheelbase: float) -> dict:
    """`jump_delays` from the record's ``mu_peak`` column (the front wheel's road). The
    column places the front's road change between two samples, so the rear's start (one
    wheelbase further on) is known to within one sample: the rear delay may differ from
    the road profile's by one control period."""
    mu = np.asarray(rec.mu_peak, dtype=float)
    x = np.asarray(rec.x, dtype=float)
    change = np.nonzero(np.diff(mu))[0]
    starts: dict = {"front": None, "rear": None}
    if len(change):
        k0 = int(change[0] + 1)
        starts["front"] = k0
        # the rear contact reaches the front's point of change one wheelbase later
        later = np.nonzero(x >= x[k0] + wheelbase)[0]
        starts["rear"] = int(later[0]) if len(later) else None
    return _delays(rec, starts)


def _delays(rec, starts: dict) -> dict:
    out: dict[str, float | None] = {}
    for wheel, flags in (("front", rec.jump_f), ("rear", rec.jump_r)):
        k0 = starts[wheel]
        out[wheel] = None
        if k0 is not None:
            hits = np.nonzero(np.asarray(flags[k0:], dtype=bool))[0]
            if len(hits):
                out[wheel] = float(hits[0] * rec.dt)
    return out


def estimation_figures(rec, wheelbase: float) -> dict:
    """``speed_error_rms`` (relative, above the cut-out), ``speed_error_max_mps``
    (largest ``|v_hat - v|`` above the cut-out), ``jump_delay_front_s`` /
    ``jump_delay_rear_s`` (None: no road change or none detected); {} for a run without
    a speed estimate."""
    v, v_hat = np.asarray(rec.v, dtype=float), np.asarray(rec.v_hat, dtype=float)
    if not np.isfinite(v_hat).any():
        return {}
    above = (v > rec.cutout_speed) & np.isfinite(v_hat)
    delays = recorded_jump_delays(rec, wheelbase)
    return {"speed_error_rms": speed_error_rms(rec),
            "speed_error_max_mps": float(np.max(np.abs(v_hat[above] - v[above])))
            if above.any() else None,
            "jump_delay_front_s": delays["front"], "jump_delay_rear_s": delays["rear"]}


# the figures of `ground_truth_figures`: the columns a campaign adds to every case
GROUND_TRUTH_TYPES: dict[str, type] = {"speed_error_rms": float, "jump_delay_front_s": float,
                                       "jump_delay_rear_s": float}


def ground_truth_figures(rec, road_profile, vehicle) -> dict:
    """``speed_error_rms`` (NaN: no speed estimate) and per wheel ``jump_delay_*_s``
    from `jump_delays` on ``road_profile`` (the one the run ended on,
    ``RunRecord.road_profile``) with the simulated ``vehicle``: NaN where the road does
    not change under that wheel, ``inf`` where it changes and the wheel's estimator
    never declares a jump (a missed jump is counted, not hidden as "no change")."""
    rms = speed_error_rms(rec)
    out = {"speed_error_rms": float("nan") if rms is None else rms}
    starts = _road_changes(rec, road_profile, vehicle)
    delays = _delays(rec, starts)
    for wheel in ("front", "rear"):
        d = delays[wheel]
        out[f"jump_delay_{wheel}_s"] = (float("nan") if starts[wheel] is None
                                        else float("inf") if d is None else d)
    return out
