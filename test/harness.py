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

import time
from pathlib import Path
from typing import Callable

from moto_brake_eval.processes import ManagedProcess, ProcessGroup  # noqa: F401 (re-export)

ROOT = Path(__file__).resolve().parent.parent
DISCOVERY_TIMEOUT = 20.0


def spin_until(executor, predicate: Callable[[], bool], timeout: float,
               what: str = "condition") -> None:
    """Spin ``executor`` until ``predicate()`` holds; fail with ``what`` after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError(f"timed out after {timeout:.1f} s waiting for {what}")
        executor.spin_once(timeout_sec=0.02)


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
