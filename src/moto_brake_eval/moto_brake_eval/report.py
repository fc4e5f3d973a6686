"""What the command line prints and writes: JSON (:func:`write_json`), and the tables of
run figures (``compare``, ``evaluate``, the demo) and gain design rows (``design-gains``)
through one :func:`format_table`."""
from __future__ import annotations

import json
import math
import sys

# the first column of the run tables: the run's label (controller name, or with the bag's)
RUN_COLUMN = ("run", 12, lambda f: str(f.get("label") or f.get("controller", "")))

FIGURE_COLUMNS = (  # header, width, format of one run's figures
    RUN_COLUMN,
    ("J_s front", 10, lambda f: f"{f['rmse_front']:.5f}"),
    ("J_s rear", 9, lambda f: f"{f['rmse_rear']:.5f}"),
    ("Jn front", 9, lambda f: f"{f.get('jnorm', {}).get('front', math.nan):.1f}"),
    ("Jn rear", 8, lambda f: f"{f.get('jnorm', {}).get('rear', math.nan):.1f}"),
    ("stop [m]", 9, lambda f: f"{f['stop_distance_m']:.2f}"),
    ("stop [s]", 9, lambda f: f"{f['stop_time_s']:.3f}"),
    ("lock f [s]", 11, lambda f: f"{f['lock_time_front_s']:.3f}"),
    ("lock r [s]", 11, lambda f: f"{f['lock_time_rear_s']:.3f}"),
    ("lift [s]", 9, lambda f: f"{f['rear_lift_time_s']:.3f}"),
    ("switches", 9, lambda f: str(f["region_switches"])),
    ("ripple f", 9, lambda f: f"{f['torque_ripple_front']:.1f}"),
    ("ripple r", 9, lambda f: f"{f['torque_ripple_rear']:.1f}"),
    ("ratio", 7, lambda f: f"{f.get('distance_ratio', math.nan):.3f}"),
    ("eps R78", 8, lambda f: f"{f.get('adhesion_utilisation', math.nan):.3f}"),
    ("locks", 6, lambda f: str(f.get("lock_events", "-"))),
    ("over", 5, lambda f: "yes" if f.get("pitch_over") else "no"),
)



def _opt(value, fmt: str, scale: float = 1.0) -> str:
    return "-" if value is None else format(value * scale, fmt)


ESTIMATION_COLUMNS = (  # a run with estimators: moto_brake_eval.estimation_metrics figures
    RUN_COLUMN,
    ("v err rms [%]", 14, lambda f: _opt(f.get("speed_error_rms"), ".3f", 100.0)),
    ("v err max [m/s]", 16, lambda f: _opt(f.get("speed_error_max_mps"), ".3f")),
    ("jump f [ms]", 12, lambda f: _opt(f.get("jump_delay_front_s"), ".1f", 1e3)),
    ("jump r [ms]", 12, lambda f: _opt(f.get("jump_delay_rear_s"), ".1f", 1e3)),
)

DESIGN_COLUMNS = (  # header, width, format of one row of moto_brake_control.design
    ("wheel", 6, lambda r: r["wheel"]),
    ("reg", 4, lambda r: str(r["region"])),
    ("v band [m/s]", 15, lambda r: f"{r['v_lo']:6.1f}-{r['v_hi']:<7.1f}"),
    ("G1", 11, lambda r: f"{r['G1']:.5f}"),
    ("G2", 11, lambda r: f"{r['G2']:.5f}"),
    ("F", 11, lambda r: f"{r['F']:.3f}"),
    ("alpha*", 8, lambda r: f"{r['alpha_star']:.3f}"),
    ("V_min", 11, lambda r: f"{r['V_min']:.1f}"),
    ("V", 11, lambda r: f"{r['V']:.1f}"),
    ("certified", 10, lambda r: "yes" if r["ok"] else "no"),
    ("certified D [1/s]", 18, lambda r: f"{r['D_max']:.3g}"),
)


def format_table(rows: list[dict], columns=FIGURE_COLUMNS) -> str:
    """One line per row: the first column left-aligned and as wide as its widest entry,
    the others right-aligned in their width. ``columns``: (header, width, format) triples;
    by default the run figures (``moto_brake_eval.metrics.evaluate`` figures, plus ``label``
    and ``jnorm``): J_s per wheel, J_norm (36), stop, lock, lift, switches, torque ripple,
    distance_ratio against the physical limit, UN R78 adhesion utilisation, lock events
    (> 20 ms above cut-out), pitch-over."""
    first = columns[0]
    width = max([first[1], len(first[0])] + [len(first[2](r)) for r in rows])
    cols = [(first[0], width, first[2]), *columns[1:]]
    head = "".join(h.ljust(w) if i == 0 else h.rjust(w) for i, (h, w, _) in enumerate(cols))
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append("".join(fmt(r).ljust(w) if i == 0 else fmt(r).rjust(w)
                             for i, (_, w, fmt) in enumerate(cols)))
    return "\n".join(lines)


def _clean(obj):
    """JSON without NaN (null instead), numpy scalars as Python numbers."""
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if hasattr(obj, "item"):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def write_json(path: str, data) -> None:
    text = json.dumps(_clean(data), indent=2, sort_keys=False)
    if path == "-":
        sys.stdout.write(text + "\n")
    else:
        with open(path, "w") as fh:
            fh.write(text + "\n")
