"""Figures of the estimators in a run: speed-estimate error, mu-jump detection delay.

For a `RunRecord` with the estimation columns (``v_hat``, ``jump_f``, ``jump_r``; runs
without estimation have NaN / 0 there and give None):

* `speed_error_rms` - ``sqrt(mean(((v_hat - v) / v)^2))`` over the samples above the
  cut-out speed (the part where the controllers use the estimate);
* `jump_delays` - per wheel, the time from the first sample whose contact point is on a
  new road segment (front at ``x + l_f``, rear at ``x - l_r``, as the model places them)
  to the first jump the wheel's estimator declared from then on; None where the road
  does not change under that wheel or no jump was declared;
* `jump_false_alarms` - per wheel, the jumps the wheel's estimator declared with no road
  change under that wheel: each change of segment under the contact point is answered by
  the first declaration from then on; every other declaration (before any change, or a
  second one after it) is a false alarm;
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


def _segment_changes(rec, road_profile, vehicle) -> dict:
    """Per wheel, the samples whose contact point (front at ``x + l_f``, rear at
    ``x - l_r``) is on another segment of the profile than at the sample before."""
    if len(road_profile.segments) < 2:
        return {"front": np.zeros(0, int), "rear": np.zeros(0, int)}
    x = np.asarray(rec.x, dtype=float)
    changes = {}
    for wheel, offset in (("front", vehicle.l_f), ("rear", -vehicle.l_r)):
        seg = np.array([road_profile.index_at(p + offset) for p in x])
        changes[wheel] = np.nonzero(np.diff(seg))[0] + 1
    return changes


def _road_changes(rec, road_profile, vehicle) -> dict:
    """Per wheel, the first sample whose contact point is on another segment of the
    profile than the run's first sample, or None."""
    return _first_changes(_segment_changes(rec, road_profile, vehicle))


def _first_changes(changes: dict) -> dict:
    return {wheel: int(ch[0]) if len(ch) else None for wheel, ch in changes.items()}


def jump_false_alarms(rec, road_profile, vehicle) -> dict:
    """``{"front": n, "rear": n}``: the jumps each wheel's estimator declared that answer
    no road change under that wheel. In time order, a change of segment under the
    contact point opens one answer and the first declaration from then on (at the same
    sample too) takes it; a declaration with no open answer is a false alarm. A change
    never answered is a missed jump (`jump_delays`), not counted here."""
    return _false_alarms(rec, _segment_changes(rec, road_profile, vehicle))


def _false_alarms(rec, changes: dict) -> dict:
    out = {}
    for wheel, flags in (("front", rec.jump_f), ("rear", rec.jump_r)):
        declared = np.nonzero(np.asarray(flags, dtype=bool))[0]
        # changes open answers before a declaration at the same sample takes one
        events = sorted([(int(k), 0) for k in changes[wheel]]
                        + [(int(k), 1) for k in declared])
        waiting, false = False, 0
        for _, declaration in events:
            if not declaration:
                waiting = True     # two changes before a declaration: one answer
            elif waiting:
                waiting = False
            else:
                false += 1
        out[wheel] = false
    return out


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
                                       "jump_delay_rear_s": float,
                                       "jump_false_alarms_front": int,
                                       "jump_false_alarms_rear": int}


def ground_truth_figures(rec, road_profile, vehicle) -> dict:
    """``speed_error_rms`` (NaN: no speed estimate) and per wheel ``jump_delay_*_s``
    from `jump_delays` on ``road_profile`` (the one the run ended on,
    ``RunRecord.road_profile``) with the simulated ``vehicle``: NaN where the road does
    not change under that wheel, ``inf`` where it changes and the wheel's estimator
    never declares a jump (a missed jump is counted, not hidden as "no change"), and per
    wheel ``jump_false_alarms_*`` from `jump_false_alarms` (0 in a run without
    estimation: no jump is ever declared there)."""
    rms = speed_error_rms(rec)
    out = {"speed_error_rms": float("nan") if rms is None else rms}
    changes = _segment_changes(rec, road_profile, vehicle)
    starts = _first_changes(changes)
    delays = _delays(rec, starts)
    for wheel in ("front", "rear"):
        d = delays[wheel]
        out[f"jump_delay_{wheel}_s"] = (float("nan") if starts[wheel] is None
                                        else float("inf") if d is None else d)
    for wheel, n in _false_alarms(rec, changes).items():
        out[f"jump_false_alarms_{wheel}"] = n
    return out
