"""``moto-brake tune SPEC --out DIR [--workers N] [--serial] [--scheduler ADDR]``: search a
controller's parameters with optuna on the campaign engine (``moto_brake_campaign.tune``):
every trial is a campaign run; writes ``DIR/best.yaml`` (a controller file) and
``DIR/report.json``."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("tune", help="search controller parameters on a campaign "
                              "(optuna); writes a controller config and a report",
                              description=__doc__)
    p.add_argument("spec", type=Path, help="tune spec YAML")
    p.add_argument("--out", type=Path, required=True, metavar="DIR")
    p.add_argument("--workers", type=int, metavar="N")
    p.add_argument("--serial", action="store_true", help="run the cases in this process")
    p.add_argument("--scheduler", metavar="ADDR", help="tcp://HOST:PORT of a Dask scheduler")
    p.set_defaults(func=_tune)


def _tune(args) -> int:
    from moto_brake_campaign.tune import load_tune_spec, tune
    from moto_brake_control.errors import ControllerConfigError
    from moto_brake_sim.errors import ConfigError
    try:
        spec = load_tune_spec(args.spec)
    except (ConfigError, ControllerConfigError) as exc:
        print(f"moto-brake tune: refused: {exc}", file=sys.stderr)
        return 2
    report = tune(spec, args.out, workers=args.workers, serial=args.serial,
                  scheduler=args.scheduler)
    for t in report["trials"]:
        params = ", ".join(f"{k}={v:.4g}" for k, v in t["parameters"].items())
        if "refused" in t:
            print(f"trial {t['trial']:3d}: refused ({t['refused']})  {params}")
            continue
        figs = " ".join(f"{k} {v:.4f}" for k, v in t["figures"].items())
        counts = " ".join(f"{c}: " + " ".join(f"{k} {n}" for k, n in cnt.items())
                          for c, cnt in t["counts"].items())
        print(f"trial {t['trial']:3d}: objective {t['objective']:.4f}"
              f"{'' if t['feasible'] else ' (infeasible)'}  {figs}  [{counts}]  {params}")
    best = report["best"]
    if best is None:
        print("no feasible trial (every trial failed, locked or went over)")
        return 1
    print(f"best: trial {best['trial']} objective {best['objective']:.4f} -> "
          f"{report['best_file']}")
    return 0
