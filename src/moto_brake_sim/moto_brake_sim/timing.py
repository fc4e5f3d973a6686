"""Timing statistics of the simulator loop (tick jitter, command latency), no ROS.

Percentiles over a bounded window of the most recent values, so a long realtime run
reports its current behaviour in constant memory; the send times of the recent samples,
which a realtime command's latency is counted from.
"""
from __future__ import annotations

import numpy as np


class RecentValues:
    """The last ``size`` samples of a quantity, with percentiles (nearest rank)."""

    def __init__(self, size: int = 5000):
        if size < 1:
            raise ValueError(f"size must be >= 1, got {size!r}")
        # a ring buffer: the status reads percentiles at 10 Hz while values come at 1 kHz,
        # and a partial sort of the buffer is ~10x cheaper than sorting a copy per query
        self._values = np.empty(size)
        self._next = 0
        self.count = 0

    def add(self, value: float) -> None:
        self._values[self._next] = value
        self._next = (self._next + 1) % len(self._values)
        self.count += 1

    def percentiles(self, *qs: float) -> list[float]:
        """The ``q``-th percentiles (0..100, nearest rank) of the window; NaN without data."""
        n = min(self.count, len(self._values))
        if n == 0:
            return [float("nan")] * len(qs)
        ranks = [min(n - 1, max(0, int(round(q / 100.0 * (n - 1))))) for q in qs]
        part = np.partition(self._values[:n], sorted(set(ranks)))
        return [float(part[r]) for r in ranks]

    def percentile(self, q: float) -> float:
        return self.percentiles(q)[0]

    def clear(self) -> None:
        self._next = 0
        self.count = 0


class SendTimes:
    """The wall times the last ``keep`` samples went out. In realtime a command may answer
    an older sample than the latest one; its latency counts from that sample's publish."""

    def __init__(self, keep: int = 1000):
        self.keep = keep
        self._at: dict[int, float] = {}

    def sent(self, k: int, now: float) -> None:
        """Sample ``k`` went out at ``now`` (samples go out in order, one k after another)."""
        self._at[k] = now
        self._at.pop(k - self.keep, None)

    def latency(self, k: int, now: float) -> float | None:
        """Seconds from sample ``k``'s publish to ``now``; None for a sample not kept."""
        at = self._at.get(k)
        return None if at is None else now - at
