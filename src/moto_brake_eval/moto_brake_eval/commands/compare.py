"""``moto-brake compare SCENARIO --offline [--json FILE]``: SOSM vs GS-SOSM vs FS-SOSM.

Runs the scenario with each controller config and prints J_s and the normalised
J_norm = 100 J_s / max over the controllers (36) per wheel, plus the other figures.
"""
from __future__ import annotations

import argparse
import sys

CONTROLLERS = ("sosm", "gs_sosm", "fs_sosm")


def compare(scenario: str, controllers=CONTROLLERS, configs: dict | None = None) -> dict:
    from moto_brake_eval.metrics import normalise
    from moto_brake_eval.commands.simulate import run_one
    results = {}
    for name in controllers:
        _, fig = run_one(scenario, name, (configs or {}).get(name))
        results[name] = fig
    jn = normalise(results)
    for name in controllers:
        results[name]["jnorm_front"] = jn[name]["front"]
        results[name]["jnorm_rear"] = jn[name]["rear"]
        results[name]["jnorm"] = jn[name]
    return {"scenario": scenario, "controllers": results}


def format_table(out: dict) -> str:
    rows = [("controller", "J_s front", "J_s rear", "J_norm f", "J_norm r", "stop [m]", "stop [s]",
             "lock f [s]", "lock r [s]", "lift [s]", "switches", "ripple f", "ripple r", "RTF")]
    for name, f in out["controllers"].items():
        rows.append((name, f"{f['rmse_front']:.5f}", f"{f['rmse_rear']:.5f}",
                     f"{f['jnorm_front']:.1f}", f"{f['jnorm_rear']:.1f}",
                     f"{f['stop_distance_m']:.2f}", f"{f['stop_time_s']:.3f}",
                     f"{f['lock_time_front_s']:.3f}", f"{f['lock_time_rear_s']:.3f}",
                     f"{f['rear_lift_time_s']:.3f}", str(f["region_switches"]),
                     f"{f['torque_ripple_front']:.1f}", f"{f['torque_ripple_rear']:.1f}",
                     f"{f['realtime_factor']:.1f}"))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in rows]
    lines.insert(1, "-" * len(lines[0]))
    return "\n".join(lines)


def _handler(args) -> int:
    from moto_brake_control.errors import ControllerConfigError
    from moto_brake_eval.commands.simulate import write_json
    if not args.offline:
        print("compare: only --offline is implemented here", file=sys.stderr)
        return 2
    try:
        out = compare(args.scenario)
    except ControllerConfigError as exc:
        print(f"compare: refused: {exc}", file=sys.stderr)
        return 2
    print(f"scenario {args.scenario}")
    print(format_table(out))
    if args.json:
        write_json(args.json, out)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("compare", help="SOSM vs GS-SOSM vs FS-SOSM on a scenario (J_norm, eq. 36)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario")
    p.add_argument("--offline", action="store_true", help="library loop, no ROS (required here)")
    p.add_argument("--json", metavar="FILE", help="write all figures as JSON ('-' = stdout)")
    p.set_defaults(func=_handler)
