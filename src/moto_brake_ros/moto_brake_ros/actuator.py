"""The realtime actuator's contract between the simulator and the controllers (one place for
both sides; docs/ros-interface.md, "Faults").

In realtime the simulated actuator, as an ABS unit's hydraulic modulator does, applies a
wheel's latest command only while it answers a sample at most ``command_timeout`` of plant
time older than the current one; otherwise it falls back to ``FALLBACK``. A controller that
knows the timeout can tell when its own answers came too late to be applied
(:class:`moto_brake_control.watchdog.LateAnswers`).
"""
from __future__ import annotations

COMMAND_TIMEOUT = 0.02  # [s] of plant time (the simulator's ``command_timeout`` default)
FALLBACK = 0.0  # N m: release (the rider's demand reaches the plant only through the controllers)
