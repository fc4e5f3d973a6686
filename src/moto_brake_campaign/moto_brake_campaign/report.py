"""The report of a campaign: per-controller summary, the worst cases, plots.

``summary.json`` names (fixed; later tools read them)::

    {"campaign": NAME, "cases": N, "status": {"ok": .., "failed": .., "timed-out": ..},
     "controllers": {NAME: {"runs", "failed", "distance_ratio_median",
                            "distance_ratio_p95", "distance_ratio_max", "lock_runs",
                            "lift_runs", "pitch_over_runs", "rmse_median", ...}},
     "worst": [10 rows: case_id, controller, distance_ratio, status and every factor],
     "failed_cases": [up to 10 rows: case_id, status, message and every factor]}

Per controller: ``runs`` all its cases, ``failed`` those not ``ok`` (failed or timed
out; ``timed_out`` counts the latter); the distance_ratio figures are over the ok runs,
as empirical quantiles without interpolation (numpy ``inverted_cdf``), so a run that is
no valid stop (ratio ``inf``: it went over or did not stop) shows as ``Infinity`` in the
JSON instead of vanishing; ``invalid_stop_runs`` counts those. ``lock_runs``: runs with
a lock event (> 20 ms above the cut-out speed), ``lift_runs``: runs with rear lift,
``pitch_over_runs``: runs that went over, ``rmse_median``: median front-wheel J_s
(``rmse_rear_median`` the rear), ``adhesion_utilisation_median`` (UN R78 Annex 3).

The estimators (`moto_brake_eval.estimation_metrics.ground_truth_figures` per case):
``speed_error_rms_max`` the largest relative RMS error of the speed estimate above the
cut-out over the ok runs (null: no run estimated the speed); per wheel (``front`` /
``rear``) ``jump_changes_*`` the runs whose road changed under that wheel,
``jumps_missed_*`` those of them in which the wheel's estimator never declared a jump
and ``jump_delay_*_max_s`` the largest detection delay over the others (null: none);
``jump_false_alarms_*`` the jumps declared with no road change under that wheel, summed
over the ok runs that have the figure (null: none has it, results stored before it existed).
``figures_missing_runs``: ok runs stored without those figures (results written before
the columns existed); the report says so instead of showing their figures as absent.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

SUMMARY_KEYS = ("runs", "failed", "distance_ratio_median", "distance_ratio_p95",
                "distance_ratio_max", "lock_runs", "lift_runs", "pitch_over_runs",
                "rmse_median")
# the per-wheel false-alarm counts (`estimation_metrics.jump_false_alarms`): their column
# in the table is shown when a summary has them (older summaries and results do not)
FALSE_ALARM_KEYS = ("jump_false_alarms_front", "jump_false_alarms_rear")
NON_FACTORS = ("case_id", "block", "status", "message", "wall_time_s", "sensor_seed")


def _quantile(values, q: float) -> float:
    vals = np.asarray([v for v in values if v is not None and not math.isnan(v)], float)
    if not vals.size:
        return float("nan")
    return float(np.quantile(vals, q, method="inverted_cdf"))


def _finite(values) -> list:
    """The values that are numbers (not None, NaN or inf)."""
    return [v for v in values if v is not None and math.isfinite(v)]


def _median(values) -> float:
    vals = _finite(values)
    return float(np.median(vals)) if vals else float("nan")


def factor_columns(rows: list[dict], figure_names) -> list[str]:
    if not rows:
        return []
    return [k for k in rows[0] if k not in NON_FACTORS and k not in figure_names]


def _finite_max(values) -> float:
    vals = _finite(values)
    return max(vals) if vals else float("nan")


def estimation_summary(ok: list[dict]) -> dict:
    """The estimators' figures of one controller's ok rows (module docstring); a row
    without the column or with null there was stored before the column existed."""
    from moto_brake_eval.estimation_metrics import GROUND_TRUTH_TYPES
    have = [r for r in ok if all(r.get(k) is not None for k in GROUND_TRUTH_TYPES
                                 if k not in FALSE_ALARM_KEYS)]
    out: dict = {"speed_error_rms_max": _finite_max(r["speed_error_rms"] for r in have),
                 "figures_missing_runs": len(ok) - len(have)}
    for wheel in ("front", "rear"):
        # NaN: the road did not change under this wheel; inf: changed, never declared
        delays = [r[f"jump_delay_{wheel}_s"] for r in have]
        changed = [d for d in delays if not math.isnan(d)]
        out[f"jump_changes_{wheel}"] = len(changed)
        out[f"jumps_missed_{wheel}"] = sum(1 for d in changed if math.isinf(d))
        out[f"jump_delay_{wheel}_max_s"] = _finite_max(changed)
        # on its own: rows stored before this figure existed keep their other figures
        alarms = [r.get(f"jump_false_alarms_{wheel}") for r in have]
        counted = [n for n in alarms if n is not None]
        out[f"jump_false_alarms_{wheel}"] = sum(counted) if counted else None
    return out


def summarise(table, name: str = "", worst: int = 10) -> dict:
    """The summary of a results table (`results.read_results`)."""
    from .case import figure_types
    rows = table.to_pylist()
    factors = factor_columns(rows, figure_types())
    statuses: dict = {}
    for r in rows:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    controllers: dict = {}
    for ctl in dict.fromkeys(r.get("controller") for r in rows):
        mine = [r for r in rows if r.get("controller") == ctl]
        ok = [r for r in mine if r["status"] == "ok"]
        ratios = [r["distance_ratio"] for r in ok]
        controllers[str(ctl)] = {
            "runs": len(mine),
            "failed": len(mine) - len(ok),
            "distance_ratio_median": _quantile(ratios, 0.5),
            "distance_ratio_p95": _quantile(ratios, 0.95),
            "distance_ratio_max": _quantile(ratios, 1.0),
            "lock_runs": sum(1 for r in ok if (r["lock_events"] or 0) > 0),
            "lift_runs": sum(1 for r in ok if (r["rear_lift_time_s"] or 0.0) > 0.0),
            "pitch_over_runs": sum(1 for r in ok if r["pitch_over"]),
            "rmse_median": _median(r["rmse_front"] for r in ok),
            "timed_out": sum(1 for r in mine if r["status"] == "timed-out"),
            "invalid_stop_runs": sum(1 for r in ok if not r["valid_stop"]),
            "rmse_rear_median": _median(r["rmse_rear"] for r in ok),
            "adhesion_utilisation_median": _median(r["adhesion_utilisation"] for r in ok),
            **estimation_summary(ok),
        }
    ok_rows = [r for r in rows if r["status"] == "ok" and r["distance_ratio"] is not None
               and not math.isnan(r["distance_ratio"])]
    ok_rows.sort(key=lambda r: (-r["distance_ratio"], r["case_id"]))
    keep = ("case_id", "controller", "distance_ratio", "status")
    worst_rows = [{**{k: r.get(k) for k in keep},
                   **{k: r[k] for k in factors if k != "controller"},
                   "stopped": r["stopped"], "pitch_over": r["pitch_over"],
                   "lock_events": r["lock_events"]}
                  for r in ok_rows[:worst]]
    failed = [{"case_id": r["case_id"], "status": r["status"], "message": r["message"],
               **{k: r[k] for k in factors}} for r in rows if r["status"] != "ok"][:worst]
    return {"campaign": name, "cases": len(rows), "status": statuses,
            "controllers": controllers, "worst": worst_rows, "failed_cases": failed}


def _num(x, fmt: str = ".3f") -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return format(x, fmt) if isinstance(x, float) else str(x)


def _scaled(x, factor: float, fmt: str) -> str:
    return _num(x if x is None else x * factor, fmt)


def _jump_cells(c: dict) -> tuple[str, str]:
    """``F 42, R 95`` (largest delay per wheel, ms) and ``F 0/12, R 5/12`` (missed of
    the runs whose road changed under the wheel); ``-`` without road changes (or in a
    summary without these figures)."""
    if not c.get("jump_changes_front", 0) + c.get("jump_changes_rear", 0):
        return "-", "-"
    delay = ", ".join(f"{w[0].upper()} {_scaled(c[f'jump_delay_{w}_max_s'], 1e3, '.0f')}"
                      for w in ("front", "rear"))
    missed = ", ".join(f"{w[0].upper()} {c[f'jumps_missed_{w}']}/{c[f'jump_changes_{w}']}"
                       for w in ("front", "rear"))
    return delay, missed


def _false_alarm_cell(c: dict) -> str:
    """``F 0, R 1``: the jumps declared with no road change under the wheel; ``-``
    without the figure."""
    if any(c.get(k) is None for k in FALSE_ALARM_KEYS):
        return "-"
    return ", ".join(f"{w[0].upper()} {c[f'jump_false_alarms_{w}']}" for w in ("front", "rear"))


def summary_table(summary: dict) -> list[str]:
    """The per-controller table (Markdown), one line per row; the ``false alarms``
    column when some controller of the summary has that figure."""
    alarms = any(c.get(k) is not None for c in summary["controllers"].values()
                 for k in FALSE_ALARM_KEYS)
    head = ("controller", "runs", "failed", "ratio median", "ratio p95", "ratio max",
            "lock runs", "lift runs", "pitch-over runs", "J_s median", "v_hat RMS max [%]",
            "jump delay max [ms]", "jumps missed") + (("false alarms",) if alarms else ())
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for ctl, c in summary["controllers"].items():
        cells = (ctl, c["runs"], c["failed"], _num(c["distance_ratio_median"]),
                 _num(c["distance_ratio_p95"]), _num(c["distance_ratio_max"]), c["lock_runs"],
                 c["lift_runs"], c["pitch_over_runs"], _num(c["rmse_median"], ".4f"),
                 _scaled(c.get("speed_error_rms_max"), 100.0, ".2f"), *_jump_cells(c),
                 *((_false_alarm_cell(c),) if alarms else ()))
        lines.append("| " + " | ".join(str(x) for x in cells) + " |")
    return lines


def missing_figures_note(summary: dict) -> list[str]:
    """One line when ok runs of the summary have no estimator figures (stored before
    the columns existed), else nothing."""
    n = sum(c.get("figures_missing_runs", 0) for c in summary["controllers"].values())
    if not n:
        return []
    return [f"{n} ok runs were stored without the speed-estimate and jump-delay figures "
            "(results older than those columns): the v_hat and jump columns leave them out; "
            "run the campaign into a new --out to have them."]


# the figures a baseline is compared on (all: lower is better), with their table names
COMPARED = (("distance_ratio_median", "ratio median", ".3f"),
            ("distance_ratio_p95", "ratio p95", ".3f"),
            ("distance_ratio_max", "ratio max", ".3f"), ("lock_runs", "lock runs", "d"),
            ("lift_runs", "lift runs", "d"), ("pitch_over_runs", "pitch-over runs", "d"),
            ("rmse_median", "J_s median", ".4f"))


def _shown(x, fmt: str):
    """``x`` rounded as `_num` shows it (``.3f``: 3 decimals)."""
    if isinstance(x, float) and math.isfinite(x) and fmt.endswith("f"):
        return round(x, int(fmt[1:-1]))
    return x


def baseline_notes(summary: dict) -> list[str]:
    """Where the S-SOSM controllers do not beat a baseline, and by how much: per baseline
    of the summary, every figure of `COMPARED` on which it is better than the best S-SOSM
    controller of the summary (the names of `names.CONTROLLER_NAMES` that are not
    `names.BASELINES`), with both values and the margin; and, so that a win is read with
    its price, the figures on which that baseline is worse than every S-SOSM controller."""
    from moto_brake_control.names import BASELINES

    ctl = summary["controllers"]
    laws = [n for n in ctl if n not in BASELINES]
    notes = []
    for base in (n for n in ctl if n in BASELINES):
        parts, worse = [], []
        for key, label, fmt in COMPARED:
            # compared as the table shows them, so that the margin is the table's
            mine = _shown(ctl[base][key], fmt)
            values = [(_shown(ctl[n][key], fmt), n) for n in laws if ctl[n][key] is not None]
            if mine is None or not values or math.isnan(mine):
                continue
            best, who = min(values)
            if mine < best:
                margin = "" if math.isinf(best) else f", by {_num(best - mine, fmt)}"
                parts.append(f"{label} {_num(mine, fmt)} against {_num(best, fmt)} "
                             f"({who}{margin})")
            worst, _ = max(values)
            if mine > worst and not math.isinf(mine):
                worse.append(f"{label} {_num(mine, fmt)} against at most {_num(worst, fmt)}")
        price = f" It is worse than every one on {'; '.join(worse)}." if worse else ""
        if laws and parts:
            notes.append(f"- `{base}` is better than every S-SOSM controller on "
                         + "; ".join(parts) + "." + price)
        elif laws:
            notes.append(f"- `{base}`: no figure better than the best S-SOSM controller's.")
    return notes


def format_summary(summary: dict) -> str:
    """The per-controller table and the worst cases, as text (Markdown table)."""
    lines = summary_table(summary)
    status = ", ".join(f"{k} {v}" for k, v in sorted(summary["status"].items()))
    lines.insert(0, f"campaign {summary['campaign']}: {summary['cases']} cases ({status})\n")
    note = missing_figures_note(summary)
    if note:
        lines += ["", *note]
    if summary["worst"]:
        lines.append(f"\n{len(summary['worst'])} worst cases (distance_ratio):")
        for r in summary["worst"]:
            extra = ", ".join(f"{k}={_num(v, '.4g')}" for k, v in r.items()
                              if k not in ("case_id", "controller", "distance_ratio", "status"))
            lines.append(f"  #{r['case_id']:<5} {r['controller']:<8} "
                         f"{_num(r['distance_ratio']):>6}  {extra}")
    if summary["failed_cases"]:
        lines.append("\nfailed / timed-out cases (first 10):")
        for r in summary["failed_cases"]:
            lines.append(f"  #{r['case_id']:<5} {r['status']}: {r['message']}")
    return "\n".join(lines)


def write_summary(summary: dict, path: str | Path) -> None:
    """JSON with ``Infinity`` for a ratio that is no valid stop and null for NaN."""
    def clean(o):
        if isinstance(o, dict):
            return {k: clean(v) for k, v in o.items()}
        if isinstance(o, list):
            return [clean(v) for v in o]
        if isinstance(o, float) and math.isnan(o):
            return None
        return o
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(clean(summary), indent=2) + "\n")


# ------------------------------------------------------------------ plots

def write_plots(table, out_dir: str | Path) -> list[Path]:
    """CDF of distance_ratio per controller, road x v0 heat map of the median ratio per
    controller, distance_ratio against each numeric perturbation."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .case import figure_types
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = [r for r in table.to_pylist() if r["status"] == "ok"]
    ctls = list(dict.fromkeys(r["controller"] for r in rows))
    written = []

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for ctl in ctls:
        vals = np.sort([r["distance_ratio"] for r in rows if r["controller"] == ctl])
        if not vals.size:
            continue
        finite = vals[np.isfinite(vals)]
        y = np.arange(1, finite.size + 1) / vals.size
        bad = vals.size - finite.size
        ax.step(finite, y, where="post", label=f"{ctl}" + (f" ({bad} no valid stop)" if bad else ""))
    ax.axvline(1.0, color="k", lw=0.8, ls=":")
    ax.set_xlabel("distance_ratio = braking distance / physical limit")
    ax.set_ylabel("fraction of runs")
    ax.set_title("CDF of distance_ratio per controller")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend()
    fig.tight_layout()
    written.append(out / "cdf_distance_ratio.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    if rows and "road" in rows[0] and "v0_kmh" in rows[0]:
        roads = list(dict.fromkeys(r["road"] for r in rows if r["road"] is not None))
        speeds = sorted({r["v0_kmh"] for r in rows if r["v0_kmh"] is not None})
        fig, axes = plt.subplots(1, len(ctls), figsize=(3.2 * len(ctls) + 1.5,
                                                        0.45 * len(roads) + 1.8),
                                 squeeze=False, sharey=True)
        for ax, ctl in zip(axes[0], ctls):
            grid = np.full((len(roads), len(speeds)), np.nan)
            for i, road in enumerate(roads):
                for j, v in enumerate(speeds):
                    cell = [r["distance_ratio"] for r in rows if r["controller"] == ctl
                            and r["road"] == road and r["v0_kmh"] == v]
                    if cell:
                        grid[i, j] = _quantile(cell, 0.5)
            shown = np.where(np.isinf(grid), np.nan, grid)
            im = ax.imshow(shown, aspect="auto", cmap="viridis_r", vmin=1.0,
                           vmax=max(1.01, np.nanmax(shown) if np.isfinite(shown).any() else 2))
            for i in range(len(roads)):
                for j in range(len(speeds)):
                    ax.text(j, i, _num(grid[i, j], ".2f"), ha="center", va="center",
                            fontsize=7, color="w" if np.isfinite(grid[i, j]) else "r")
            ax.set_xticks(range(len(speeds)), [f"{v:g}" for v in speeds])
            ax.set_yticks(range(len(roads)), roads, fontsize=7)
            ax.set_xlabel("v0 [km/h]")
            ax.set_title(ctl)
        fig.colorbar(im, ax=axes[0].tolist(), label="median distance_ratio")
        written.append(out / "heatmap_road_v0.png")
        fig.savefig(written[-1], dpi=110, bbox_inches="tight")
        plt.close(fig)

    pert = [k for k in factor_columns(rows, figure_types())
            if k not in ("controller", "road", "v0_kmh", "setpoint", "seed")
            and all(isinstance(r.get(k), (int, float)) or r.get(k) is None for r in rows)]
    if pert:
        ncol = min(3, len(pert))
        nrow = math.ceil(len(pert) / ncol)
        fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.2 * nrow), squeeze=False)
        for ax, name in zip(axes.flat, pert):
            for ctl in ctls:
                pts = [(r[name], r["distance_ratio"]) for r in rows if r["controller"] == ctl
                       and r[name] is not None and math.isfinite(r["distance_ratio"])]
                if pts:
                    factor, ratio = zip(*pts)
                    ax.plot(factor, ratio, ".", ms=3, alpha=0.6, label=ctl)
            ax.set_xlabel(name)
            ax.set_ylabel("distance_ratio")
            ax.grid(alpha=0.3)
        for ax in list(axes.flat)[len(pert):]:
            ax.set_visible(False)
        if axes.flat[0].get_legend_handles_labels()[0]:
            axes.flat[0].legend(fontsize=7)
        fig.tight_layout()
        written.append(out / "ratio_vs_perturbations.png")
        fig.savefig(written[-1], dpi=110)
        plt.close(fig)
    return written
