"""Test harness for ROS integration tests: isolated domains, child processes, discovery waits.

- Every test session gets its own ``ROS_DOMAIN_ID`` (see ``conftest.py``), so parallel runs
  on one machine never see each other, and discovery stays on LOCALHOST.
- :class:`ProcessGroup` (from :mod:`moto_brake_eval.processes`, the launcher's own) starts
  our executables as subprocesses in their own process group and stops them cleanly:
  SIGINT, then SIGKILL of the whole group after a timeout, so no orphan survives a test.
- ``wait_for_*`` spin an executor until endpoints are matched (fresh processes need ~2 s to
  discover each other); never a fixed sleep.
"""
from __future__ import annotations

import contextlib
import subprocess
from pathlib import Path
from typing import Callable

from moto_brake_eval.processes import ManagedProcess, ProcessGroup  # noqa: F401 (re-export)
from moto_brake_sim import ros_env

ROOT = Path(__file__).resolve().parent.parent
DISCOVERY_TIMEOUT = 20.0


def spin_until(executor, predicate: Callable[[], bool], timeout: float,
               what: str = "condition", nodes=()) -> None:
    """Spin ``executor`` until ``predicate()`` holds; fail with ``what`` after ``timeout`` s.

    The nodes' own spin loop (:func:`moto_brake_sim.nodes.runner.spin_until`): it also serves
    the realtime simulator's wall deadlines and intra-process deliveries of ``nodes``.
    """
    from moto_brake_sim.nodes import runner

    if not runner.spin_until(executor, predicate, timeout, nodes=nodes):
        raise TimeoutError(f"timed out after {timeout:.1f} s waiting for {what}")


def wait_for_subscribers(executor, publisher, count: int = 1,
                         timeout: float = DISCOVERY_TIMEOUT) -> None:
    """Wait until ``publisher`` is matched with at least ``count`` subscriptions."""
    spin_until(executor, lambda: publisher.get_subscription_count() >= count, timeout,
               f"{count} subscriber(s) on {publisher.topic_name}")


def wait_for_publishers(executor, subscription, count: int = 1,
                        timeout: float = DISCOVERY_TIMEOUT) -> None:
    """Wait until ``subscription`` is matched with at least ``count`` publishers."""
    spin_until(executor, lambda: subscription.get_publisher_count() >= count, timeout,
               f"{count} publisher(s) on {subscription.topic_name}")


def moto_brake(*args, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """Run ``bin/moto-brake`` as a user would; text output captured."""
    return subprocess.run([str(ROOT / "bin" / "moto-brake"), *map(str, args)],
                          capture_output=True, text=True, timeout=timeout,
                          env=ros_env.child_environment(), cwd=str(ROOT))


@contextlib.contextmanager
def ros_session(log_dir: Path, node_name: str):
    """For module-scoped fixtures: (child processes, executor, node) in a context of their
    own; everything is stopped and shut down afterwards."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    group = ProcessGroup(log_dir=log_dir)
    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    try:
        node = rclpy.create_node(node_name, context=context)
        executor.add_node(node)
        yield group, executor, node
    finally:
        group.stop_all()
        executor.shutdown()
        rclpy.shutdown(context=context)
