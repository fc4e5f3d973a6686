"""Assemble one controller input from messages that arrive on separate topics.

A controller answers sensor sample ``k`` only when it holds the wheel speed *and* the
vehicle speed of that same sample (and, with ``sync_setpoint``, a set-point the simulator
published for a span of samples that covers ``k``). DDS does not order messages across
topics, so pairing by sample index, not by arrival, is what makes a lockstep run reproduce
the offline loop. A set-point holds for the samples ``sample .. last_sample`` its message
names: the simulator publishes one only where the scenario's profile changes, and a sender
that names a span ending before it starts (``0 < sample``, ``last_sample`` < ``sample``)
covers its own sample only.

A set-point with no span at all (``sample`` = ``last_sample`` = 0: what ``ros2 topic pub``
sends when given only ``wheel`` and ``slip``) is a person's: it holds *from now on*, for
every sample answered after it arrived, in this run and the next, until a newer set-point
arrives (where several cover a sample, the newest received wins). It never starts a new
run, so publishing it at any rate, before or during a run, leaves the controller's state
alone.

With estimation (``needs_imu``) a sample also needs the IMU of sample ``k`` and, with
``speed_source: estimated`` (``needs_vehicle`` false), no measured vehicle speed; the
other wheel's speed comes with this wheel's (one ``WheelSpeeds`` carries both).

The scenario's rider demand (``RiderDemand``, the simulator's ``rider_profile/<wheel>``)
comes in spans like the set-points: with ``sync_rider`` a sample also needs a demand
whose span covers it (``ControllerInput.rider``, NaN: no rider), and a rider span from
sample 0 opens a run as the simulator's first set-point span does; without, the newest
demand received is used (NaN before any). An external rider's ``rider_demand/<wheel>``
(latest value) is not paired: the node applies it (`input_check.rider_for`).

Older incomplete samples are dropped once a newer one completes: a controller never
answers a sample out of order. A set-point span from sample 0 (the simulator's first of
a run), or a topic whose index goes back to 0 after later samples, starts a new run (the
simulator was reset): the assembler starts afresh and calls ``on_restart``. DDS keeps
the order of one topic, not across topics: a reader matched on the writer's side before
the run but on its own side only during it can get the writer's history from sample 0
after the other topics' live samples, so a topic's *first* message behind the last
answered sample is a late one, never a new run. (A topic the controller
does not wait for, the vehicle speed with ``speed_source: estimated``, comes that late
under load; taken as a new run it reset the law mid-run and dropped its set-point span, so
the controller answered nothing more. So does the simulator's first set-point span when a
person's set-point answered the samples before it: that span still holds for the samples
it covers after the last answered one.)

The lockstep simulator's start handshake sends sample 0 again (its set-point and rider
spans first, then its sensor messages) until every expected controller has answered it
(docs/ros-interface.md, "The start of a lockstep run"): a reader matched on the writer's
side but not yet on its own loses what was sent meanwhile, and so does an answer sent
before the simulator's reader matched the controller's writer. So:

- sample 0 again (its wheel speeds, equal to those it was answered with) once it is the
  last answered sample is a repeat: :meth:`SampleAssembler.wheel` returns a
  :class:`Repeat`, and the node sends the stored answer again without stepping the law;
- a span from sample 0 equal to one the assembler holds is a copy: it changes nothing,
  whenever it comes (a copy delayed behind later samples must not reset the law mid-run).
  A new run whose first span is this run's again (a constant set-point) opens when the
  sample topics go back to 0, and keeps that span.

Hostile or broken input is counted in ``rejected`` and never stops the controller:
- a sample index above :data:`MAX_SAMPLE` (no run has that many samples) is dropped;
- a message more than :data:`RESYNC_GAP` samples behind the last answered one, on a topic
  that had gone further, means that index was not the run's (a forged or corrupt
  ``sample = 2^40``) or the sender started a new sequence: the assembler resynchronises
  on it instead of dropping every later sample as late (the law is not reset: its torque
  carries on);
- a set-point that is not in [0, 1) (NaN, inf, 5.0) still completes its samples, marked
  invalid, so the law answers them with its fail-safe rather than with that set-point.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from moto_brake_ros.qos import CONTROL_DEPTH

# 2^53: sample indices above it are not even exact as floats (t = k dt); at 1 kHz it is
# 285 000 years of samples
MAX_SAMPLE = 2**53
# DDS keeps at most this many samples of a topic for a slow reader (moto_brake_ros.qos:
# KEEP_LAST 5000): a message further behind than this is no late message of the same run
RESYNC_GAP = CONTROL_DEPTH


def _same(a: float, b: float) -> bool:
    """Equal floats, NaN equal to NaN (a span of no rider; an invalid speed)."""
    return a == b or (a != a and b != b)


class Repeat(NamedTuple):
    """Sample ``sample`` again, the one answered last, with the inputs it was answered
    with: the node sends that answer again (module docstring)."""

    sample: int


def setpoint_valid(slip: float) -> bool:
    """A slip set-point the law can track: finite and in [0, 1)."""
    return math.isfinite(slip) and 0.0 <= slip < 1.0


@dataclass(slots=True)
class ControllerInput:
    sample: int
    stamp_ns: int
    wheel_speed: float
    vehicle_speed: float
    slip_setpoint: float
    valid: bool
    # with estimation: this wheel's validity alone, the other wheel's speed and validity,
    # the IMU as (ax, az, pitch_rate, valid); the measured speed's validity
    wheel_valid: bool = True
    other_wheel_speed: float = math.nan
    other_valid: bool = False
    imu: tuple | None = None
    vehicle_valid: bool = True
    # the scenario's rider demand for this sample [N m] (NaN: none)
    rider: float = math.nan


class SampleAssembler:
    """Pairs wheel speed and vehicle speed of one sample index with its set-point span."""

    # Samples kept while waiting for their partners: as many as a topic keeps for a slow
    # reader. A controller that was stopped or starved gets its backlog topic by topic (one
    # topic's queued samples, then the next one's); with room for only 64 the wheel speeds
    # of a 0.4 s backlog pushed each other out before their IMU samples came, those samples
    # were never answered, and the speed estimate, dead reckoning, lost their 0.4 s of
    # deceleration for the rest of the stop.
    MAX_PENDING = CONTROL_DEPTH
    MAX_SPANS = 64    # set-point spans kept (a per-sample sender fills one per sample)

    def __init__(self, sync_setpoint: bool, default_setpoint: float = 0.0,
                 on_restart=None, needs_vehicle: bool = True, needs_imu: bool = False,
                 sync_rider: bool = False):
        self.sync_setpoint = sync_setpoint
        self.sync_rider = sync_rider
        self.latest_rider = math.nan
        # (first, last, torque) of the scenario's rider demand, oldest first
        self._rider_spans: list[tuple[int, int, float]] = []
        self.needs_vehicle = needs_vehicle
        self.needs_imu = needs_imu
        self.on_restart = on_restart
        self.latest_setpoint = float(default_setpoint)
        self.latest_setpoint_valid = setpoint_valid(self.latest_setpoint)
        self.last_answered = -1
        self.rejected = 0  # messages refused or that forced a resync (module docstring)
        self._pending: dict[int, list] = {}
        # (first, last, slip, arrival, valid), oldest first
        self._spans: list[tuple[int, int, float, int, bool]] = []
        # (arrival, slip, valid) of a set-point with no span (a person's), or None
        self._standing: tuple[int, float, bool] | None = None
        self._arrivals = 0
        # the highest index each topic delivered in this run ("wheel", "vehicle", ...)
        self._latest: dict[str, int] = {}
        self.repeats = 0  # samples sent again and answered again (module docstring)
        # the wheel message of the last answered sample (stamp, speed, valid, other, valid)
        self._answered_wheel: tuple | None = None
        # (topic, span) copies of spans from sample 0 received since the last answer: a
        # new run opened by the sample topics keeps them
        self._copies: list[tuple[str, tuple]] = []

    def _stepped_back(self, topic: str, sample: int) -> bool:
        """Record ``sample`` on ``topic``: True if the topic had delivered a later index."""
        latest = self._latest.get(topic, -1)
        if sample > latest:
            self._latest[topic] = sample
        return sample < latest

    def _restart_if_new_run(self, sample: int, topic: str, opens_run: bool = False) -> bool:
        """False for a late message of a sample already answered or skipped. ``opens_run``:
        the message is a run's first by the protocol (a set-point span from sample 0)."""
        stepped_back = self._stepped_back(topic, sample) or (opens_run and sample == 0)
        if sample > self.last_answered:
            return True
        if not stepped_back:
            return False  # the topic's first message, or a repeat: late (module docstring)
        if sample != 0:
            if self.last_answered - sample <= RESYNC_GAP:
                return False
            # far behind: the index answered last was no index of this run
            self.rejected += 1
            self.last_answered = -1
            self._pending.clear()
            self._spans = [span for span in self._spans if span[0] <= sample]
            self._rider_spans = [span for span in self._rider_spans if span[0] <= sample]
        else:
            copies = self._copies
            self.reset()  # sample 0 again: a new run
            for span_topic, span in copies:  # its first spans, come before its samples
                self._spans_of(span_topic).append(span)
            if self.on_restart is not None:
                self.on_restart()
        self._latest = {topic: sample}
        return True

    def _spans_of(self, topic: str) -> list:
        return self._spans if topic == "setpoint" else self._rider_spans

    def _copy_held(self, topic: str, last: int, value: float) -> bool:
        """A span from sample 0 to ``last`` of ``value`` on ``topic`` equals one held: a
        copy (module docstring), kept in case a new run opens with it."""
        for span in self._spans_of(topic):
            if span[0] == 0 and span[1] == last and _same(span[2], value):
                self._copies.append((topic, span))
                return True
        return False

    def _slot(self, sample: int, topic: str) -> list | None:
        if sample > MAX_SAMPLE:
            self.rejected += 1
            return None
        if not self._restart_if_new_run(sample, topic):
            return None
        slot = self._pending.get(sample)
        if slot is None:
            if len(self._pending) >= self.MAX_PENDING:
                # the oldest slot made (a dict keeps its insertion order): O(1), so a flood
                # of samples that never complete costs no more than any other message
                del self._pending[next(iter(self._pending))]
            # [stamp_ns, wheel_speed, wheel_valid, vehicle_speed, vehicle_valid,
            #  other_wheel_speed, other_valid, imu]
            slot = self._pending[sample] = [0, None, True, None, True, math.nan, False, None]
        return slot

    def wheel(self, sample: int, stamp_ns: int, speed: float, valid: bool,
              other_speed: float = math.nan, other_valid: bool = False):
        """The sample's input when this completes it, a :class:`Repeat` when it is the
        last answered sample again with the same wheel speeds, else None."""
        if sample == self.last_answered and self._latest.get("wheel") == sample:
            answered = self._answered_wheel
            if answered is not None and answered[0] == stamp_ns and answered[2] == valid \
                    and answered[4] == other_valid and _same(answered[1], speed) and \
                    _same(answered[3], other_speed):
                self.repeats += 1
                return Repeat(sample)
        slot = self._slot(sample, "wheel")
        if slot is not None:
            slot[0], slot[1], slot[2] = stamp_ns, speed, valid
            slot[5], slot[6] = other_speed, other_valid
            return self._complete(sample, slot)
        return None

    def imu(self, sample: int, reading: tuple):
        """The IMU of ``sample``: ``(ax, az, pitch_rate, valid)``."""
        slot = self._slot(sample, "imu")
        if slot is not None:
            slot[7] = reading
            return self._complete(sample, slot)
        return None

    def vehicle(self, sample: int, speed: float, valid: bool):
        slot = self._slot(sample, "vehicle")
        if slot is not None:
            slot[3], slot[4] = speed, valid
            return self._complete(sample, slot)
        return None

    def setpoint(self, sample: int, slip: float, last_sample: int | None = None):
        """A set-point for samples ``sample .. last_sample`` (just ``sample`` if not later);
        ``sample`` 0 with ``last_sample`` 0 or None: no span, from now on."""
        valid = setpoint_valid(slip)
        if not valid:
            self.rejected += 1
        if sample > MAX_SAMPLE:
            self.rejected += 1
            return None
        self.latest_setpoint, self.latest_setpoint_valid = slip, valid
        if not self.sync_setpoint:
            return None
        self._arrivals += 1
        if sample == 0 and not last_sample:
            self._standing = (self._arrivals, slip, valid)
            return self._complete_newest(0, None)
        last = self._span_end("setpoint", sample, last_sample, slip)
        if last is None:
            return None  # covers only samples already answered
        if len(self._spans) >= self.MAX_SPANS:
            del self._spans[0]
        self._spans.append((sample, last, slip, self._arrivals, valid))
        return self._complete_newest(sample, last)

    def _span_end(self, topic: str, sample: int, last_sample: int | None,
                  value: float) -> int | None:
        """The last sample of a span ``sample .. last_sample`` of ``value`` on ``topic``
        (a set-point's or a rider demand's), None when it covers only samples already
        answered or is a copy of one held; a span from sample 0 may start a new run."""
        last = sample if last_sample is None or last_sample < sample else \
            min(last_sample, MAX_SAMPLE)
        if sample == 0 or last <= self.last_answered:
            # a span from sample 0 is the simulator's first of a run, whatever its last one
            # was, unless it is a copy of one held (module docstring); the first span of
            # this run to arrive is a late one, and still holds for the samples after the
            # answered
            opens_run = sample == 0 and topic in self._latest
            if opens_run and self._copy_held(topic, last, value):
                return None
            if not self._restart_if_new_run(sample, topic, opens_run=opens_run) and \
                    last <= self.last_answered:
                return None
        else:
            self._stepped_back(topic, sample)
        return last

    def rider(self, sample: int, torque: float, last_sample: int | None = None):
        """The scenario's rider demand ``torque`` [N m] (NaN: none) for samples ``sample ..
        last_sample`` (just ``sample`` if not later)."""
        if sample > MAX_SAMPLE:
            self.rejected += 1
            return None
        self.latest_rider = torque
        if not self.sync_rider:
            return None
        last = self._span_end("rider", sample, last_sample, torque)
        if last is None:
            return None
        if len(self._rider_spans) >= self.MAX_SPANS:
            del self._rider_spans[0]
        self._rider_spans.append((sample, last, torque))
        return self._complete_newest(sample, last)

    def _rider_for(self, sample: int) -> float | None:
        """The newest scenario demand received that covers ``sample`` (None: none yet)."""
        for first, last, torque in reversed(self._rider_spans):
            if first <= sample <= last:
                return torque
        return None

    def _complete_newest(self, first: int, last: int | None):
        """The newest waiting sample in ``first .. last`` (None: no end) that is complete
        now (answers go in order: older ones drop)."""
        for k in sorted((k for k in self._pending
                         if first <= k and (last is None or k <= last)), reverse=True):
            ready = self._complete(k, self._pending[k])
            if ready is not None:
                return ready
        return None

    def _setpoint_for(self, sample: int) -> tuple[float, bool] | None:
        """(slip, valid) of the newest set-point received that covers ``sample``."""
        standing = self._standing
        for first, last, slip, arrival, valid in reversed(self._spans):
            if first <= sample <= last:
                if standing is not None and standing[0] > arrival:
                    return standing[1], standing[2]
                return slip, valid
        return (standing[1], standing[2]) if standing is not None else None

    def _complete(self, sample: int, slot: list):
        if slot[1] is None or (slot[3] is None and self.needs_vehicle) or \
                (slot[7] is None and self.needs_imu):
            return None
        rider = self.latest_rider if not self.sync_rider else self._rider_for(sample)
        if rider is None:
            return None
        if self.sync_setpoint:
            span = self._setpoint_for(sample)
            if span is None:
                return None
            setpoint, setpoint_ok = span
            if self._spans and self._spans[0][1] < sample:
                self._spans = [s for s in self._spans if s[1] >= sample]
        else:
            setpoint, setpoint_ok = self.latest_setpoint, self.latest_setpoint_valid
        if self.sync_rider and self._rider_spans and self._rider_spans[0][1] < sample:
            self._rider_spans = [s for s in self._rider_spans if s[1] >= sample]
        if sample == self.last_answered + 1:
            # no slot at or below the last answered sample is ever made, so this one is the
            # only slot to go: O(1) per sample while a backlog of thousands is worked off
            del self._pending[sample]
        else:
            for k in [k for k in self._pending if k <= sample]:
                del self._pending[k]
        self.last_answered = sample
        self._answered_wheel = (slot[0], slot[1], slot[2], slot[5], slot[6])
        self._copies.clear()
        if slot[3] is None:   # not waited for (speed_source estimated)
            vehicle, vehicle_valid = math.nan, False
            valid = slot[2]
        else:
            vehicle, vehicle_valid = slot[3], slot[4]
            valid = slot[2] and slot[4]
        return ControllerInput(sample, slot[0], slot[1], vehicle, setpoint,
                               valid and setpoint_ok, slot[2], slot[5], slot[6], slot[7],
                               vehicle_valid, rider)

    def reset(self) -> None:
        """A new run: pending samples and spans go; a person's set-point stays."""
        self.last_answered = -1
        self._pending.clear()
        self._spans.clear()
        self._rider_spans.clear()
        self._latest.clear()
        self._answered_wheel = None
        self._copies = []
