"""``moto-brake bag reindex BAG``: make a bag whose recorder was killed readable again.

Rebuilds ``metadata.yaml`` from the MCAP files and rewrites a truncated file with every
complete message it holds (the original stays beside it as ``<file>.truncated``); prints
what was salvaged and dropped. Exit 0 on success, 2 when there is nothing to recover.
"""
from __future__ import annotations

import argparse
import sys


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "bag", help="bag maintenance (reindex a killed recording)", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    actions = parser.add_subparsers(dest="bag_command", metavar="ACTION", required=True)
    reindex = actions.add_parser("reindex", help="rebuild metadata.yaml and truncated files",
                                 description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    reindex.add_argument("bag", help="bag directory")
    reindex.set_defaults(func=run_reindex)


def run_reindex(args: argparse.Namespace) -> int:
    from moto_brake_eval.bag.errors import BagError
    from moto_brake_eval.bag.reindex import reindex

    try:
        report = reindex(args.bag)
    except BagError as exc:
        print(f"moto-brake bag reindex: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"moto-brake bag reindex: {args.bag}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(report.text())
    return 0
