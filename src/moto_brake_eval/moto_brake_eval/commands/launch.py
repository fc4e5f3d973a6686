"""``moto-brake launch SCENARIO --controller NAME [--mode M] [--record DIR]``."""
from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

# a ROS namespace: absolute, names of letters, digits and underscores (not leading digits)
_NAMESPACE = re.compile(r"^(/[A-Za-z_][A-Za-z0-9_]*)+$|^/$")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "launch", help="run a scenario as separate processes (simulator, controllers, recorder)",
        description="Start the simulator, both slip controllers and (with --record) the "
                    "recorder as processes, wait for discovery, run to the end, stop "
                    "everything cleanly. Exit status 1 if any process failed or the "
                    "recorded bag lost messages (fewer samples than the simulator sent).")
    parser.add_argument("scenario", help="scenario name (config/scenarios) or YAML path")
    from moto_brake_control.names import CONTROLLER_NAMES

    parser.add_argument("--controller", default="fs_sosm",
                        help=f"{' | '.join(CONTROLLER_NAMES)}, or a controller YAML path")
    parser.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    parser.add_argument("--record", type=Path, metavar="DIR",
                        help="record the run into this rosbag2 directory (must not exist)")
    parser.add_argument("--namespace", default="/moto")
    parser.add_argument("--timeout", type=float, default=600.0,
                        help="wall seconds before the run is abandoned")
    parser.add_argument("--logs", type=Path, metavar="DIR",
                        help="write each process's output to DIR/<name>.log")
    parser.add_argument("--realtime-priority", type=int, default=0, metavar="N",
                        help="run the simulator and controllers under SCHED_FIFO priority N "
                             "(1-99; needs CAP_SYS_NICE or ulimit -r >= N); 0: normal")
    parser.add_argument("--cpu-dma-latency", type=int, default=-1, metavar="US",
                        help="hold the CPUs' idle-state exit latency at most US microseconds "
                             "while the run lasts (PM QoS, /dev/cpu_dma_latency; needs root); "
                             "0: cores poll instead of halting; -1: the system's")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from moto_brake_eval.launch import check_run, launch

    if args.record is not None and args.record.exists():
        print(f"moto-brake launch: --record {args.record} exists; choose a new directory",
              file=sys.stderr)
        return 2
    if not (math.isfinite(args.timeout) and args.timeout > 0.0):
        print(f"moto-brake launch: --timeout {args.timeout} must be a finite number of "
              "seconds > 0", file=sys.stderr)
        return 2
    if not _NAMESPACE.match(args.namespace):
        print(f"moto-brake launch: --namespace {args.namespace!r} must be an absolute ROS "
              "namespace (/name/..., letters, digits, underscores)", file=sys.stderr)
        return 2
    from moto_brake_ros.scheduling import MAX_DMA_LATENCY_US, MAX_PRIORITY

    if not 0 <= args.realtime_priority <= MAX_PRIORITY:
        print(f"moto-brake launch: --realtime-priority {args.realtime_priority} must be in "
              f"0..{MAX_PRIORITY}", file=sys.stderr)
        return 2
    if not -1 <= args.cpu_dma_latency <= MAX_DMA_LATENCY_US:
        print(f"moto-brake launch: --cpu-dma-latency {args.cpu_dma_latency} must be in "
              f"-1..{MAX_DMA_LATENCY_US}", file=sys.stderr)
        return 2
    check_run(args.scenario, args.controller)  # bad files, dt: refused before any process
    result = launch(args.scenario, args.controller, args.mode, args.record, args.namespace,
                    args.timeout, args.logs, realtime_priority=args.realtime_priority,
                    cpu_dma_latency=args.cpu_dma_latency)
    if result.exit_code:
        for name, text in result.logs.items():
            if text and result.return_codes.get(name):
                print(f"--- {name} (exit {result.return_codes[name]}):\n{text[-2000:]}",
                      file=sys.stderr)
    else:
        print(f"done in {result.wall_time_s:.1f} s: {result.status_message}"
              + (f"; bag: {result.bag}" if result.bag else ""))
    return result.exit_code
