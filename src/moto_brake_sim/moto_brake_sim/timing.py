"""Timing statistics of the simulator loop (tick jitter, command latency), no ROS.

Percentiles over a bounded window of the most recent values, so a long realtime run
reports its current behaviour in constant memory.
"""
from __future__ import annotations

from collections import deque


class Window:
    """The last ``size`` samples of a quantity, with percentiles."""

    def __init__(self, size: int = 5000):
        self._values: deque[float] = deque(maxlen=size)
        self.count = 0

    def add(self, value: float) -> None:
        self._values.append(value)
        self.count += 1

    def percentile(self, q: float) -> float:
        """The ``q``-th percentile (0..100, nearest rank); NaN without data."""
        if not self._values:
            return float("nan")
        ordered = sorted(self._values)
        rank = min(len(ordered) - 1, max(0, int(round(q / 100.0 * (len(ordered) - 1)))))
        return ordered[rank]

    def clear(self) -> None:
        self._values.clear()
        self.count = 0
