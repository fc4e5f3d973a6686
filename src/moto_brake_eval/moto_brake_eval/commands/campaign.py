"""``moto-brake campaign run|report|case``: braking test suites and Monte-Carlo campaigns.

* ``run SPEC --out DIR [--scheduler tcp://HOST:PORT] [--workers N] [--serial]``: run the
  cases of a spec (``config/campaigns/*.yaml``) not stored in DIR yet; results are
  Parquet, one row per case (re-running resumes);
* ``report DIR [--json F] [--plots D]``: per-controller summary and the worst cases;
* ``case DIR CASE [--record BAG]``: one case again, offline (figures printed), or
  through the ROS graph recorded into a bag.

The library is ``moto_brake_campaign``; docs/campaigns.md describes specs and results.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("campaign", help="run braking test suites / Monte-Carlo "
                              "campaigns on Dask; report them",
                              description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="campaign_command", metavar="ACTION", required=True)
    r = sub.add_parser("run", help="run the cases of a spec not stored yet")
    r.add_argument("spec", type=Path, help="campaign spec YAML (e.g. config/campaigns/suite.yaml)")
    r.add_argument("--out", type=Path, required=True, metavar="DIR", help="results directory")
    r.add_argument("--scheduler", metavar="ADDR",
                   help="tcp://HOST:PORT of a running Dask scheduler (default: a local "
                        "cluster started and stopped by this command)")
    r.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the local cluster (default: one per core)")
    r.add_argument("--serial", action="store_true", help="run in this process, no Dask")
    r.add_argument("--batch", type=int, default=50, metavar="N",
                   help="rows per Parquet part (finished rows are journalled at once)")
    r.set_defaults(func=_run)
    rep = sub.add_parser("report", help="summary per controller, worst cases, plots")
    rep.add_argument("dir", type=Path, metavar="DIR")
    rep.add_argument("--json", type=Path, metavar="FILE", help="write summary.json here")
    rep.add_argument("--plots", type=Path, metavar="DIR", help="write the PNG plots here")
    rep.set_defaults(func=_report)
    c = sub.add_parser("case", help="run one case again (offline, or recorded through ROS)")
    c.add_argument("dir", type=Path, metavar="DIR")
    c.add_argument("case", type=int, metavar="CASE", help="case id")
    c.add_argument("--record", type=Path, metavar="BAG",
                   help="run it through the ROS graph (lockstep) and record this bag")
    c.set_defaults(func=_case)


def _refuse(what: str, exc: BaseException | str) -> int:
    print(f"moto-brake campaign {what}: refused: {exc}", file=sys.stderr)
    return 2


def _run(args) -> int:
    from moto_brake_campaign.runner import check_scheduler, run_campaign
    from moto_brake_campaign.spec import load_spec
    from moto_brake_sim.errors import ConfigError
    if args.workers is not None and args.workers < 1:
        return _refuse("run", f"--workers = {args.workers}: must be >= 1")
    if args.batch < 1:
        return _refuse("run", f"--batch = {args.batch}: must be >= 1")
    try:
        if args.scheduler:
            check_scheduler(args.scheduler)
        spec = load_spec(args.spec)
    except ConfigError as exc:
        return _refuse("run", exc)
    t0 = time.perf_counter()
    try:
        res = run_campaign(spec, args.out, scheduler=args.scheduler, workers=args.workers,
                           serial=args.serial, batch=args.batch)
    except ConfigError as exc:
        return _refuse("run", exc)
    except (OSError, TimeoutError) as exc:  # the scheduler or the cluster did not answer
        where = f"scheduler {args.scheduler}" if args.scheduler else "the local Dask cluster"
        print(f"moto-brake campaign run: {where}: {type(exc).__name__}: "
              f"{str(exc).splitlines()[0] if str(exc) else 'no answer'}; the finished cases "
              f"are stored in {args.out}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"moto-brake campaign run: interrupted; the finished cases are stored in "
              f"{args.out} (run the same command again to resume)", file=sys.stderr)
        return 130
    counts = ", ".join(f"{k} {v}" for k, v in sorted(res.statuses.items())) or "nothing to run"
    retried = f", {res.retried} of them failed or timed out before" if res.retried else ""
    print(f"{spec.name}: {res.total} cases, {res.skipped} stored before, ran {res.ran} "
          f"({counts}{retried}) in {time.perf_counter() - t0:.1f} s -> {args.out}")
    return 0


def _report(args) -> int:
    from moto_brake_campaign.report import (
        format_summary,
        summarise,
        write_plots,
        write_summary,
    )
    from moto_brake_campaign.results import read_results, stored_spec
    from moto_brake_sim.errors import ConfigError
    try:
        table = read_results(args.dir)
        name = stored_spec(args.dir).name
    except ConfigError as exc:
        return _refuse("report", exc)
    summary = summarise(table, name)
    print(format_summary(summary))
    if args.json:
        write_summary(summary, args.json)
        print(f"summary: {args.json}")
    if args.plots:
        for path in write_plots(table, args.plots):
            print(f"plot: {path}")
    return 0


def _case(args) -> int:
    from moto_brake_campaign.case import factor_cell, record_case
    from moto_brake_campaign.cases import case_by_id
    from moto_brake_campaign.results import stored_spec
    from moto_brake_control.errors import ControllerConfigError
    from moto_brake_sim.errors import ConfigError
    try:
        case = case_by_id(stored_spec(args.dir), args.case)
    except (ConfigError, KeyError) as exc:
        return _refuse("case", exc)
    print(f"case {case.case_id} ({case.block}), sensor seed {case.sensor_seed}")
    for name, value in case.values.items():
        print(f"  {name:24} {factor_cell(name, value)}")
    if args.record is not None:
        from moto_brake_campaign.ros import launch_case
        try:
            return launch_case(case, args.record)
        except (ConfigError, ControllerConfigError, FileExistsError) as exc:
            return _refuse("case", exc)
    try:
        _, fig, _ = record_case(case)
    except Exception as exc:
        print(f"failed: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}")
        return 1
    from moto_brake_campaign.case import figure_types
    for name in figure_types():
        val = fig[name]
        text = f"{val:.6g}" if isinstance(val, float) and not math.isnan(val) else str(val)
        print(f"{name:26} {text}")
    return 0
