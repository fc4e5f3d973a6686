"""``moto-brake play BAG``: republish a bag with its recorded timing.

The ``player`` node in-process; see ``moto_brake_eval.nodes.player`` for the options
(rate, loop, topic filter, start offset, /clock, remapping). Exit 0 when done or
interrupted, 2 when the bag cannot be read.
"""
from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    from moto_brake_eval.nodes.player import add_arguments  # no ROS import at module level

    parser = subparsers.add_parser(
        "play", help="republish a bag (rate, loop, topics, /clock, remap)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from moto_brake_eval.nodes.player import run as play

    return play(args)
