"""The ``realtime_priority`` parameter: every thread of a node's process under SCHED_FIFO.

Across processes each sample wakes a thread in another process several times over (a DDS
receive thread, then the executor's), and under the normal scheduler a woken thread may
wait for a core behind whatever runs there. Measured here (2 cores, ``bench/ros_speed.py``,
18 runs each): under SCHED_FIFO priority 10 the three-process realtime run's command
latency p99 fell from a median of 1.8 ms to 0.72 ms, and the lockstep run went from a
median of 1.7x to 2.2x real time.
``chrt -f 10 <executable>`` does the same from outside; the parameter keeps it in the
node's configuration. A FIFO thread that never blocked would starve the core, but every
thread of ours blocks each sample and the kernel keeps 5 % of each second for the others
(``/proc/sys/kernel/sched_rt_runtime_us``).
"""
from __future__ import annotations

import os

PARAMETER = "realtime_priority"
MAX_PRIORITY = 99


def declare(node) -> int:
    """Declare ``realtime_priority`` on ``node`` (read-only, 0..99, 0: normal scheduling)."""
    from rcl_interfaces.msg import IntegerRange, ParameterDescriptor

    descriptor = ParameterDescriptor(
        description="SCHED_FIFO priority of every thread of this process (1-99; needs "
                    "CAP_SYS_NICE or an RLIMIT_RTPRIO of at least this); 0: the normal "
                    "scheduler", read_only=True,
        integer_range=[IntegerRange(from_value=0, to_value=MAX_PRIORITY, step=1)])
    try:
        return node.declare_parameter(PARAMETER, 0, descriptor).value
    except Exception as exc:  # out of range, not an integer: a start-up refusal
        raise ValueError(f"parameter {PARAMETER}: {exc} (an integer 0..{MAX_PRIORITY})") from None


def requested_priority(nodes) -> int:
    """The highest ``realtime_priority`` the nodes of one process ask for."""
    return max((getattr(n, "realtime_priority", 0) for n in nodes), default=0)


def fifo_refusal(priority: int) -> str | None:
    """Why this process may not use SCHED_FIFO at ``priority``; None when it may (tried on
    the calling thread and put back)."""
    try:
        before = os.sched_getscheduler(0), os.sched_getparam(0)
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        os.sched_setscheduler(0, *before)
        return None
    except (AttributeError, OSError) as exc:
        return f"SCHED_FIFO {priority} refused here: {exc}"


def use_fifo(priority: int) -> int:
    """Put every thread of this process (threads started later inherit it) under SCHED_FIFO
    at ``priority``; returns how many threads. PermissionError says what is missing."""
    if not 1 <= priority <= MAX_PRIORITY:
        raise ValueError(f"{PARAMETER} = {priority} must be in 1..{MAX_PRIORITY}")
    if not hasattr(os, "sched_setscheduler"):
        raise PermissionError(f"{PARAMETER}: this system has no SCHED_FIFO (Linux only)")
    threads = [int(t) for t in os.listdir("/proc/self/task")]
    try:
        for tid in threads:
            os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
    except PermissionError:
        for tid in threads:  # all or nothing
            try:
                os.sched_setscheduler(tid, os.SCHED_OTHER, os.sched_param(0))
            except OSError:
                pass
        raise PermissionError(
            f"{PARAMETER} = {priority}: SCHED_FIFO refused; it needs CAP_SYS_NICE (root) or "
            f"an RLIMIT_RTPRIO of at least {priority} (ulimit -r)") from None
    return len(threads)
