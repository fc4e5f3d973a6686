"""Which slip set-points the simulator sends with a sample: spans, not one per sample.

A set-point message names the samples it holds for (``sample`` ... ``last_sample``,
SlipSetpoint.msg), so the simulator sends one only where the scenario's set-point changes
(`Simulation.setpoint_last_sample`) and the controllers still pair it with their samples
by index. Two rules make that safe:

- A span of sample 0 alone (``sample = last_sample = 0``) reads as a person's set-point
  (no span: it holds from then on, until a newer one). When the scenario's set-point
  changes right after sample 0, the span from sample 1 goes out with it, so it is in
  before sample 1 is published.
- A controller that joins (or comes back) has not seen the span in force: the span goes
  out again with the next sample. Joining is counted by the publisher's matches, not by
  its readers: a restarted controller can match before its dead predecessor is unmatched.

The scenario's rider demand (`rider:` profiles, RiderDemand.msg) goes out by the same
rules (`RiderSpans`); a wheel without a rider profile gets one NaN span (no rider) for the
whole run.

No ROS here: the node publishes what `due` returns.
"""
from __future__ import annotations

from typing import Any, NamedTuple


class SetpointSpan(NamedTuple):
    """One set-point message: ``wheel`` (0 front, 1 rear) holds ``slip`` for samples
    ``sample`` ... ``last_sample``."""
    wheel: int
    sample: int
    last_sample: int
    slip: float


class RiderSpan(NamedTuple):
    """One rider-demand message: ``wheel`` demands ``torque`` [N m] (NaN: no rider) for
    samples ``sample`` ... ``last_sample``."""
    wheel: int
    sample: int
    last_sample: int
    torque: float


class SetpointSpans:
    """The set-point messages of a run of ``sim`` (a `moto_brake_sim.simulation.Simulation`)."""

    # the scenario profile and the message's tuple
    kind: str = "setpoint"
    span: type = SetpointSpan

    def __init__(self, sim: Any = None) -> None:
        self._matches = [0, 0]
        self.reset(sim)

    def reset(self, sim: Any) -> None:
        """A new run of ``sim``: the first sample sends both wheels' spans (the matches
        counted so far stay)."""
        self.sim = sim
        # last sample each wheel's sent set-point covers (-1: send one with the next sample)
        self.last = [-1, -1]

    def matched(self, wheel: int, matches: int) -> None:
        """``wheel``'s set-point publisher has matched ``matches`` readers so far: a new
        one has not seen the span in force, which then goes out with the next sample."""
        if matches > self._matches[wheel]:
            self.last[wheel] = -1
        self._matches[wheel] = matches

    def due(self, k: int, setpoints: tuple[float, float]) -> list:
        """The messages to send with sample ``k``, whose set-points (or rider demands) are
        ``setpoints`` (front, rear), in the order to send them."""
        sim, kind, span = self.sim, self.kind, self.span
        out = []
        for wheel, value in enumerate(setpoints):
            if k <= self.last[wheel]:
                continue
            last = self.last[wheel] = sim.profile_last_sample(kind, wheel)
            out.append(span(wheel, k, last, value))
            if k == 0 and last == 0 and sim.samples_left() > 1:
                profile = sim.profile_of(kind, wheel)
                last = self.last[wheel] = sim.profile_last_sample(kind, wheel, 1)
                out.append(span(wheel, 1, last, profile(sim.dt)))
        return out


class RiderSpans(SetpointSpans):
    """The rider-demand messages of a run (`SetpointSpans`' rules, the ``rider:``
    profiles)."""

    kind, span = "rider", RiderSpan
