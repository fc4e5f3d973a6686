"""Figures of one run (`evaluate`) and of a set of runs (`normalise`, eq. (36)).

Definitions (JSON names are fixed: later tools read them):

* controlled part of a wheel: the samples where that wheel's controller is in
  mode ACTIVE (not IDLE, CUTOUT or FAILSAFE);
* ``rmse_front`` / ``rmse_rear``: J_s = sqrt(sum s(i)^2 / N) (paper Sec. V) over the
  controlled part, with s = true slip - set-point (ground truth, so sensor noise is
  not counted as tracking error);
* ``stop_distance_m`` / ``stop_time_s``: distance and time from the first sample to
  the end of the run (``stopped`` says whether it ended at v_stop or at t_max);
* ``lock_time_front_s`` / ``lock_time_rear_s``: time with the wheel locked while
  v > cut-out speed (below it the ABS has handed back); ``*_total_s`` over the run;
* ``rear_lift_time_s``: time with zero rear load;
* ``region_switches``: region changes of both controllers (front + rear);
* ``torque_ripple_front`` / ``_rear``: RMS over the controlled part of the torque
  command minus its 100 ms centred moving average [N m] (the chattering the
  actuator sees; a ramp or a slow trend contributes ~0);
* ``realtime_factor``: simulated time / wall time of the loop.

How good the stop was against physics (`physical_limit`, `adhesion_utilisation`):

* ``brake_onset_time_s`` / ``brake_onset_speed``: the first sample with a brake command
  on either wheel, and the speed there;
* ``braking_distance_m``: distance from brake onset to the end of the run;
* ``limit_distance_m``: the shortest stop physics allows from the onset speed down to the
  run's final speed, decelerating at ``a_max(x) = g min(mu_peak(x), l_f / h)`` with
  ``mu_peak(x)`` the peak friction of each road section under the front wheel over the
  distance the run actually travelled (speed-triggered jumps therefore sit where the run
  met them; the last section extends beyond) and ``g l_f / h`` the rear-lift limit of the
  static load transfer (25) (``rear_lift_limit_decel``); ``limit_mu_peak_min`` /
  ``_max``: the range of mu_peak over those sections;
* ``distance_ratio`` = braking_distance_m / limit_distance_m, ``inf`` when the run is no
  valid stop (``valid_stop`` false: it went over, or did not stop within t_max) - a bike
  that flipped never counts as a short stop;
* ``pitch_over``: the pitch exceeded ``pitch_over_threshold_rad = atan(l_f / h)``, the
  angle at which the CoG is above the front contact (rotating about it, the bike no
  longer falls back: it goes over); ``pitch_max_rad`` the largest pitch of the run;
* ``lock_events_front`` / ``_rear`` / ``lock_events``: wheel locks lasting longer than
  ``LOCK_EVENT_MIN_S`` (20 ms) while v > cut-out speed; ``lock_longest_*_s`` the longest
  lock interval above the cut-out speed;
* ``braking_rate_z`` / ``adhesion_utilisation``: UN Regulation No. 78, Annex 3 (ABS
  tests, "utilisation of adhesion"): epsilon = z_max / k_peak, the braking rate achieved
  with the ABS over the peak braking coefficient of the surface (the regulation asks
  epsilon >= 0.70). Here z is the mean deceleration / g between 0.8 and 0.1 of the brake
  onset speed and k_peak the time mean of mu_peak over the same samples (the model knows
  the surface's peak; a test track measures it as the PBC). NaN when the run does not
  reach 0.1 of the onset speed.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

MODE_ACTIVE = 1
RIPPLE_WINDOW_S = 0.1
LOCK_EVENT_MIN_S = 0.020
UTILISATION_WINDOW = (0.8, 0.1)   # fractions of the brake onset speed (z over this band)


# Every figure `evaluate` returns (besides ``scenario`` and ``controller``) and its type:
# campaigns store them as Parquet columns of these types.
FIGURE_TYPES: dict[str, type] = {"samples": int}
for _w in ("front", "rear"):
    FIGURE_TYPES.update({f"rmse_{_w}": float, f"controlled_time_{_w}_s": float,
                         f"lock_time_{_w}_s": float, f"lock_time_{_w}_total_s": float,
                         f"lock_events_{_w}": int, f"lock_longest_{_w}_s": float,
                         f"torque_ripple_{_w}": float, f"region_switches_{_w}": int})
FIGURE_TYPES.update({
    "region_switches": int, "lock_events": int, "lock_longest_s": float,
    "rear_lift_time_s": float, "stop_time_s": float, "stop_distance_m": float, "v0": float,
    "mean_decel": float, "stopped": bool, "realtime_factor": float,
    "rear_lift_limit_decel": float, "pitch_over_threshold_rad": float, "pitch_max_rad": float,
    "pitch_over": bool, "brake_onset_time_s": float, "brake_onset_speed": float,
    "braking_distance_m": float, "limit_distance_m": float, "limit_mu_peak_min": float,
    "limit_mu_peak_max": float, "braking_rate_z": float, "adhesion_utilisation": float,
    "valid_stop": bool, "distance_ratio": float})


def _mean(x) -> float:
    """``np.mean`` of a 1-D float array, the same float (its pairwise sum over the size)
    without its argument handling (a few us a call, a dozen calls a run)."""
    return float(np.add.reduce(x) / x.size)


def _rms(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(math.sqrt(_mean(x * x))) if x.size else float("nan")


@lru_cache(maxsize=8)
def _box(n: int) -> np.ndarray:
    """The moving average's kernel of ``n`` samples (read-only, shared)."""
    kernel = np.ones(n) / n
    kernel.flags.writeable = False
    return kernel


def _ripple(torque, mask, dt: float) -> float:
    torque = np.asarray(torque, dtype=float)
    n = max(1, int(round(RIPPLE_WINDOW_S / dt)))
    if torque.size < n or not mask.any():
        return float("nan")
    smooth = np.convolve(torque, _box(n), mode="same")
    # edges of the moving average see zero padding: leave half a window out at each end
    inner = slice(n // 2, torque.size - n // 2)
    m = mask[inner]
    return _rms(torque[inner][m] - smooth[inner][m]) if m.any() else float("nan")


# 1-D arrays here: ``x[1:] - x[:-1]`` is np.diff, ``m.nonzero()[0]`` np.flatnonzero (without
# their argument handling, a few us a call)
def _switches(region, mask) -> int:
    r = np.asarray(region)[mask]
    return int(np.count_nonzero(r[1:] - r[:-1])) if r.size > 1 else 0


def _intervals(mask) -> list[int]:
    """Lengths (samples) of the runs of consecutive True in ``mask``."""
    mask = np.asarray(mask, bool)
    m = np.zeros(mask.size + 2, np.int8)
    m[1:-1] = mask
    d = m[1:] - m[:-1]
    return list((d == -1).nonzero()[0] - (d == 1).nonzero()[0])


def limit_distance(x, mu_peak, x_onset: float, v_onset: float, v_end: float, g: float,
                   lift_decel: float) -> float:
    """Shortest distance from ``v_onset`` to ``v_end`` at ``a_max = g min(mu_peak(x),
    lift_decel / g)``; ``mu_peak(x)`` piecewise constant from the samples (x, mu_peak),
    a section starting at the first sample of its value; beyond the last sample the last
    section holds. ``v^2`` falls by ``2 a_max dx`` over each section."""
    x = np.asarray(x, float)
    mu = np.asarray(mu_peak, float)
    keep = np.isfinite(x) & np.isfinite(mu) & (x >= x_onset)
    x, mu = x[keep], mu[keep]
    if not x.size or not (v_onset > v_end >= 0.0):
        return float("nan")
    change = (mu[1:] - mu[:-1] != 0.0).nonzero()[0] + 1
    starts = np.concatenate(([x_onset], x[change]))
    mus = np.concatenate(([mu[0]], mu[change]))
    v2, v2_end, pos = v_onset * v_onset, v_end * v_end, x_onset
    for i, m in enumerate(mus):
        a = min(g * m, lift_decel)
        if not a > 0.0:
            return float("inf")
        end = starts[i + 1] if i + 1 < len(starts) else math.inf
        need = (v2 - v2_end) / (2.0 * a)
        if pos + need <= end:
            return float(pos + need - x_onset)
        v2 -= 2.0 * a * (end - pos)
        pos = end
    return float("nan")  # not reached: the last section is unbounded


def _column(record, name: str, size: int) -> np.ndarray:
    """A float column of the record, all NaN where the record has none."""
    col = getattr(record, name, None)
    return np.full(size, np.nan) if col is None else np.asarray(col, float)


_FLOAT_MAX = float(np.finfo(float).max)


def _nan_to_num(x) -> np.ndarray:
    """``np.nan_to_num`` of a float column (NaN 0, +-inf +-max float) in two array
    operations instead of its six."""
    x = np.clip(np.asarray(x, float), -_FLOAT_MAX, _FLOAT_MAX)   # NaN stays NaN
    x[np.isnan(x)] = 0.0
    return x


def _geometry(record):
    g, l_f, h = (float(getattr(record, k, math.nan)) for k in ("g", "l_f", "h"))
    if not all(math.isfinite(v) for v in (g, l_f, h)):
        from moto_brake_sim.params import load_vehicle
        veh = load_vehicle()
        g, l_f, h = veh.g, veh.l_f, veh.h
    return g, l_f, h


def physical_limit(record) -> dict:
    """Brake onset, the run's physical limit, distance_ratio, pitch-over, adhesion
    utilisation (UN R78 Annex 3) of one record; definitions in the module docstring."""
    g, l_f, h = _geometry(record)
    t = np.asarray(record.t, float)
    v = np.asarray(record.v, float)
    x = np.asarray(record.x, float)
    mu = _column(record, "mu_peak", t.size)
    pitch = _column(record, "pitch", t.size)
    lift_decel = g * l_f / h
    threshold = math.atan2(l_f, h)
    # np.nanmax of a float array is this reduction
    pitch_max = (float(np.fmax.reduce(pitch)) if t.size and np.isfinite(pitch).any()
                 else math.nan)
    out = {"rear_lift_limit_decel": lift_decel, "pitch_over_threshold_rad": threshold,
           "pitch_max_rad": pitch_max,
           "pitch_over": bool(math.isfinite(pitch_max) and pitch_max > threshold)}
    nan = float("nan")
    out.update(brake_onset_time_s=nan, brake_onset_speed=nan, braking_distance_m=nan,
               limit_distance_m=nan, limit_mu_peak_min=nan, limit_mu_peak_max=nan,
               braking_rate_z=nan, adhesion_utilisation=nan)
    cmd = _nan_to_num(record.torque_cmd_f) + _nan_to_num(record.torque_cmd_r)
    braking = (cmd > 0.0).nonzero()[0]
    valid = bool(record.stopped) and not out["pitch_over"]
    out["valid_stop"] = valid
    out["distance_ratio"] = nan if valid else math.inf
    if not braking.size:
        return out
    k0 = int(braking[0])
    x_end = record.x_end if math.isfinite(record.x_end) else float(x[-1])
    v_end = record.v_end if math.isfinite(record.v_end) else float(v[-1])
    out["brake_onset_time_s"] = float(t[k0])
    out["brake_onset_speed"] = v_on = float(v[k0])
    out["braking_distance_m"] = float(x_end - x[k0])
    travelled = mu[k0:][np.isfinite(mu[k0:])]
    if travelled.size:
        out["limit_mu_peak_min"] = float(travelled.min())
        out["limit_mu_peak_max"] = float(travelled.max())
    lim = limit_distance(x[k0:], mu[k0:], float(x[k0]), v_on, max(v_end, 0.0), g, lift_decel)
    out["limit_distance_m"] = lim
    if valid and lim > 0.0 and math.isfinite(lim):
        out["distance_ratio"] = out["braking_distance_m"] / lim
    hi, lo = (f * v_on for f in UTILISATION_WINDOW)
    i1 = (v[k0:] <= hi).nonzero()[0]
    i2 = (v[k0:] <= lo).nonzero()[0]
    if i1.size and i2.size and i2[0] > i1[0]:
        a, b = k0 + int(i1[0]), k0 + int(i2[0])
        z = (v[a] - v[b]) / (g * (t[b] - t[a]))
        k_peak = _mean(mu[a:b])
        out["braking_rate_z"] = float(z)
        out["adhesion_utilisation"] = float(z / k_peak) if k_peak > 0 else nan
    return out


def evaluate(record) -> dict:
    """Figures of one `RunRecord` (offline or rebuilt from a bag)."""
    dt = float(record.dt)
    t = np.asarray(record.t, dtype=float)
    v = np.asarray(record.v, dtype=float)
    out: dict = {"scenario": record.scenario, "controller": record.controller,
                 "samples": int(t.size)}
    above = v > float(record.cutout_speed)
    for wheel, tag in (("front", "f"), ("rear", "r")):
        mode = np.asarray(getattr(record, f"mode_{tag}"))
        active = mode == MODE_ACTIVE
        s_true = np.asarray(getattr(record, f"slip_{tag}"), float) - \
            np.asarray(getattr(record, f"setpoint_{tag}"), float)
        out[f"rmse_{wheel}"] = _rms(s_true[active])
        out[f"controlled_time_{wheel}_s"] = float(np.count_nonzero(active) * dt)
        locked = np.asarray(getattr(record, f"locked_{tag}"), bool)
        locked_above = locked & above
        out[f"lock_time_{wheel}_s"] = float(np.count_nonzero(locked_above) * dt)
        out[f"lock_time_{wheel}_total_s"] = float(np.count_nonzero(locked) * dt)
        spans = _intervals(locked_above)
        out[f"lock_events_{wheel}"] = sum(1 for n in spans if n * dt > LOCK_EVENT_MIN_S)
        out[f"lock_longest_{wheel}_s"] = float(max(spans, default=0) * dt)
        out[f"torque_ripple_{wheel}"] = _ripple(getattr(record, f"torque_cmd_{tag}"), active, dt)
        out[f"region_switches_{wheel}"] = _switches(getattr(record, f"region_{tag}"), active)
    out["region_switches"] = out["region_switches_front"] + out["region_switches_rear"]
    out["lock_events"] = out["lock_events_front"] + out["lock_events_rear"]
    out["lock_longest_s"] = max(out["lock_longest_front_s"], out["lock_longest_rear_s"])
    out["rear_lift_time_s"] = float(np.count_nonzero(np.asarray(record.rear_lift, bool)) * dt)
    if t.size:
        t_end = record.t_end if math.isfinite(record.t_end) else t[-1] + dt
        x_end = record.x_end if math.isfinite(record.x_end) else float(record.x[-1])
        out["stop_time_s"] = float(t_end - t[0])
        out["stop_distance_m"] = float(x_end - float(record.x[0]))
        out["v0"] = float(v[0])
        out["mean_decel"] = float((v[0] - (record.v_end if math.isfinite(record.v_end)
                                           else v[-1])) / out["stop_time_s"])
    else:
        out["stop_time_s"] = out["stop_distance_m"] = float("nan")
        out["v0"] = out["mean_decel"] = float("nan")
    out["stopped"] = bool(record.stopped)
    out.update(physical_limit(record))
    sim_time = float(t.size * dt)
    wall = float(record.wall_time_s)
    out["realtime_factor"] = sim_time / wall if wall > 0 and math.isfinite(wall) else float("nan")
    return out


def normalise(results: dict) -> dict:
    """Eq. (36): per wheel, J_norm = 100 J_s / max over the controllers. ``{ctrl: {front, rear}}``."""
    out: dict[str, dict] = {name: {} for name in results}
    for wheel in ("front", "rear"):
        vals = {n: r[f"rmse_{wheel}"] for n, r in results.items()}
        worst = max((x for x in vals.values() if math.isfinite(x)), default=float("nan"))
        for n, x in vals.items():
            out[n][wheel] = 100.0 * x / worst if worst and math.isfinite(worst) else float("nan")
    return out
