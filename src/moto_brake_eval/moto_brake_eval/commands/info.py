"""``moto-brake info BAG``: what a bag holds (files, size, times, per-topic counts), like
``ros2 bag info``. A path that is no readable bag gets a one-line error and exit code 2.
"""
from __future__ import annotations

import argparse
import sys


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "info", help="summarise a bag (like `ros2 bag info`)", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bag", help="bag directory (metadata.yaml + files) or .mcap file")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from moto_brake_eval.bag.errors import BagError
    from moto_brake_eval.bag.info import format_info
    from moto_brake_eval.bag.reader import bag_info

    try:
        print(format_info(bag_info(args.bag)))
    except BagError as exc:
        print(f"moto-brake info: {exc}", file=sys.stderr)
        return 2
    return 0
