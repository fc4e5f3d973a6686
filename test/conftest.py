"""Shared fixtures: an isolated ROS domain per session, rclpy contexts, child processes."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from moto_brake_sim import ros_env

sys.path.insert(0, str(Path(__file__).resolve().parent))

# One domain per test session, derived from the pid so that two sessions on one machine
# (a developer's and CI's) do not share one; 0 is the user's default, so it is avoided.
# Fast DDS maps domain d to UDP ports 7400 + 250 d + ...: ids up to 232 are valid.
_DOMAIN_ID = str(100 + os.getpid() % 100)
os.environ["ROS_DOMAIN_ID"] = _DOMAIN_ID
ros_env.prepare()


@pytest.fixture(scope="session")
def ros_domain_id() -> int:
    return int(_DOMAIN_ID)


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
    """A single-threaded executor bound to the test's context (cheap to poll in tests)."""
    from rclpy.executors import SingleThreadedExecutor

    exe = SingleThreadedExecutor(context=rclpy_context)
    try:
        yield exe
    finally:
        exe.shutdown(timeout_sec=1.0)


@pytest.fixture
def processes(tmp_path):
    """Start child processes; all of them are stopped (SIGINT, then SIGKILL) at teardown."""
    from harness import ProcessGroup

    group = ProcessGroup(log_dir=tmp_path)
    try:
        yield group
    finally:
        group.stop_all()
