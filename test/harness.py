"""Test harness for ROS integration tests: isolated domains, child processes, discovery waits.

- Every test session gets its own ``ROS_DOMAIN_ID`` (see ``conftest.py``), so parallel runs
  on one machine never see each other, and discovery stays on LOCALHOST.
- :class:`ProcessGroup` starts our executables as subprocesses in their own process group
  and stops them cleanly: SIGINT, then SIGKILL of the whole group after a timeout, so no
  orphan survives a failing test.
- ``wait_for_*`` spin an executor until endpoints are matched (fresh processes need ~2 s to
  discover each other); never a fixed sleep.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from moto_brake_sim import ros_env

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


@dataclass
class ManagedProcess:
    name: str
    popen: subprocess.Popen
    log_path: Path

    def log(self) -> str:
        try:
            return self.log_path.read_text(errors="replace")
        except OSError:
            return ""

    @property
    def running(self) -> bool:
        return self.popen.poll() is None

    def stop(self, timeout: float = 10.0, sig: int = signal.SIGINT) -> int:
        """Send ``sig`` to the process group, wait, then SIGKILL it; return the exit code."""
        if self.popen.poll() is None:
            try:
                os.killpg(self.popen.pid, sig)
            except ProcessLookupError:
                pass
            try:
                self.popen.wait(timeout)
            except subprocess.TimeoutExpired:
                self.kill()
        self._reap_group()
        return self.popen.returncode

    def kill(self) -> None:
        try:
            os.killpg(self.popen.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.popen.wait(10)

    def _reap_group(self) -> None:
        # Children of the process (if any) share its group: make sure none is left behind.
        try:
            os.killpg(self.popen.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


@dataclass
class ProcessGroup:
    """Child processes of one test; everything still running is stopped at teardown."""
    log_dir: Path
    processes: list[ManagedProcess] = field(default_factory=list)

    def start(self, name: str, argv: Sequence[str], env: dict[str, str] | None = None,
              cwd: Path | None = None) -> ManagedProcess:
        log_path = self.log_dir / f"{name}.log"
        log = open(log_path, "wb")
        popen = subprocess.Popen(
            list(argv), stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
            env=ros_env.child_environment(env), cwd=str(cwd or ROOT), start_new_session=True)
        log.close()
        proc = ManagedProcess(name, popen, log_path)
        self.processes.append(proc)
        return proc

    def start_node(self, name: str, package: str, executable: str,
                   arguments: Sequence[str] = (), **kwargs) -> ManagedProcess:
        """Start one of our executables the way `moto-brake node` does (ament index)."""
        from moto_brake_eval.commands.node import find_executable

        return self.start(name, [str(find_executable(package, executable)), *arguments],
                          **kwargs)

    def start_python(self, name: str, script: Path | str, arguments: Sequence[str] = (),
                     **kwargs) -> ManagedProcess:
        return self.start(name, [sys.executable, str(script), *arguments], **kwargs)

    def stop_all(self) -> None:
        for proc in reversed(self.processes):
            proc.stop()
