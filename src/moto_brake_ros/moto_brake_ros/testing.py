"""Test support for ROS tests of every package: an isolated domain, rclpy contexts, waits.

- :func:`isolate_domain` gives a test session its own ``ROS_DOMAIN_ID`` (a lease: two
  sessions on one machine never share one) and the LOCALHOST discovery range of
  :mod:`moto_brake_ros.ros_env`; a ``conftest.py`` calls it at import.
- ``rclpy_context`` and ``executor`` are pytest fixtures; a ``conftest.py`` imports them.
- ``wait_for_*`` spin an executor until endpoints are matched or services discovered (fresh
  processes need a few seconds to discover each other): never a fixed sleep.

rclpy is imported where it is used; the module needs pytest (a test dependency).
"""
from __future__ import annotations

import os
from typing import Callable

import pytest

from moto_brake_ros import ros_env

DISCOVERY_TIMEOUT = 20.0


_LEASES: dict[int, int] = {}  # domain -> the open lock file that holds it
_LEASED = [0]  # leases this process has taken: each search starts one further on
_SESSION_DOMAIN: list[int] = []


def lease_domain(first: int, last: int) -> int:
    """A ROS domain id in [first, last] that no other process on this machine holds.

    An exclusive ``flock`` on ``<tmp>/moto-brake-ros-domains/<id>.lock``, kept until this
    process ends (the kernel drops it then, also on a crash): two test sessions started
    together, whose pids map to the same id, would otherwise exchange each other's samples.
    The search starts at an offset from the pid, so sessions rarely contend for a lock, and
    one further on for each lease this process took before: the next test of a process does
    not get back the domain the last one just gave up, where a participant of that test
    (a node not destroyed yet, a TRANSIENT_LOCAL status) could still be heard."""
    import fcntl
    import tempfile
    from pathlib import Path

    locks = Path(tempfile.gettempdir()) / "moto-brake-ros-domains"
    locks.mkdir(exist_ok=True)
    span = last - first + 1
    for i in range(span):
        domain = first + (os.getpid() + _LEASED[0] + i) % span
        if domain in _LEASES:
            continue
        fd = os.open(locks / f"{domain}.lock", os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            continue
        _LEASES[domain] = fd
        _LEASED[0] += 1
        return domain
    raise RuntimeError(f"every ROS domain id in [{first}, {last}] is held by another "
                       "process on this machine")


def release_domain(domain: int) -> None:
    """Give back a domain of :func:`lease_domain` (its processes have ended)."""
    fd = _LEASES.pop(domain, None)
    if fd is not None:
        os.close(fd)  # closing the only descriptor of the lock file drops the lock


def isolate_domain() -> int:
    """Set ``ROS_DOMAIN_ID`` for this process and its children; returns it (the same one
    for every ``conftest.py`` of a session).

    Leased from 100..199 (:func:`lease_domain`); 0 (the user's default) is avoided. Fast DDS
    maps domain d to UDP ports 7400 + 250 d + ...: ids up to 232 are valid."""
    if not _SESSION_DOMAIN:
        _SESSION_DOMAIN.append(lease_domain(100, 199))
    domain = _SESSION_DOMAIN[0]
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    ros_env.prepare()
    return domain


@pytest.fixture
def rclpy_context():
    """A fresh, initialised rclpy context for one test; shut down afterwards."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        if context.ok():
            rclpy.shutdown(context=context)


@pytest.fixture
def executor(rclpy_context):
    """A single-threaded executor bound to the test's context."""
    from rclpy.executors import SingleThreadedExecutor

    exe = SingleThreadedExecutor(context=rclpy_context)
    try:
        yield exe
    finally:
        exe.shutdown(timeout_sec=1.0)


def spin_until(executor, predicate: Callable[[], bool], timeout: float,
               what: str = "condition", nodes=()) -> None:
    """Spin ``executor`` until ``predicate()`` holds; fail with ``what`` after ``timeout`` s.

    The nodes' own spin loop (:func:`moto_brake_ros.runner.spin_until`): it also serves
    the realtime simulator's wall deadlines and intra-process deliveries of ``nodes``.
    """
    from moto_brake_ros import runner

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


def wait_for_parameter_services(executor, node, target: str,
                                timeout: float = DISCOVERY_TIMEOUT) -> None:
    """Wait until ``node`` has discovered the parameter services of the node ``target``
    (its full name): a node started just now is up once they are (what ``moto-brake
    param`` and ``ros2 param`` call)."""
    from rclpy.parameter_client import AsyncParameterClient

    client = AsyncParameterClient(node, target)
    spin_until(executor, client.services_are_ready, timeout,
               f"the parameter services of {target}")


class NodeProcess:
    """A node executable run as a child process (its own session) whose output is read
    line by line: :meth:`wait_for` a log line instead of sleeping, :meth:`stop` with a
    signal and get the exit code and everything it printed."""

    def __init__(self, argv: list[str], env: dict | None = None):
        import subprocess

        self.lines: list[str] = []
        self.popen = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, text=True,
                                      env=ros_env.child_environment(env),
                                      start_new_session=True)

    def wait_for(self, text: str, timeout: float = DISCOVERY_TIMEOUT) -> str:
        """The first output line containing ``text``; TimeoutError (with the output) after
        ``timeout`` s or when the process ends first."""
        import select
        import time

        end = time.monotonic() + timeout
        for line in self.lines:
            if text in line:
                return line
        stdout = self.popen.stdout
        assert stdout is not None  # made with stdout=PIPE
        while time.monotonic() < end:
            ready, _, _ = select.select([stdout], [], [], end - time.monotonic())
            if not ready:
                break
            line = stdout.readline()
            if not line:  # the process ended
                break
            self.lines.append(line)
            if text in line:
                return line
        raise TimeoutError(f"no output line with {text!r}:\n" + "".join(self.lines[-30:]))

    def stop(self, sig: int, timeout: float = 30.0) -> tuple[int, str]:
        """Send ``sig``, wait for the exit (SIGKILL after ``timeout``: a hang the node's own
        bound did not catch); (exit code, whole output)."""
        import os
        import signal
        import subprocess

        os.killpg(self.popen.pid, sig)
        try:
            out, _ = self.popen.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(self.popen.pid, signal.SIGKILL)
            out, _ = self.popen.communicate()
        self.lines.append(out)
        return self.popen.returncode, "".join(self.lines)


def check_bounded_stop(code: int, output: str) -> bool:
    """A node stopped by SIGINT/SIGTERM: exit 0 (True), or the bounded-shutdown path,
    status 1 having said why (False); anything else fails with the output."""
    if code == 0:
        return True
    assert code == 1 and "Timeout (0:00:0" in output, f"exit {code}:\n{output[-3000:]}"
    return False
