"""The simulator's run as a state machine, no ROS: when it starts, ends and may exit.

A run is ``waiting`` (for a start request, then for the graph), ``running``, then
``finished`` (the scenario's stop speed or ``t_max``) or ``failed`` (a controller missed too
many samples in a row, or the model refused a state); ``reset`` makes it ``waiting`` again.
The states are the codes of ``SimulatorStatus.state`` (:data:`moto_brake_ros.wire.
SIMULATOR_STATES`).

- Start: requested by ``autostart`` or the ``~/start`` service, taken once the graph is
  ready (every expected controller and observer matched). ``~/start`` is idempotent while
  the run is on, so a client whose first answer was lost may ask again
  (:mod:`moto_brake_ros.services`); a finished or failed run must be reset first.
- The graph is ready (:class:`GraphNeeds`) when the expected controllers subscribe the
  sample's topics (and the IMU when they estimate the speed) and publish their commands,
  the set-points have a reader per expected wheel, and ``extra_subscribers`` observers
  (a recorder, a test probe) are matched on the ground truth, the status and /clock; and
  every reader the graph shows on the simulator's per-sample topics is matched on the
  simulator's side too (DDS matches the two directions on their own).
- A requested start that still waits says what for every :data:`WAIT_NOTE_PERIOD` seconds
  (the first note one period after the first look at the graph).
- ``exit_on_finish``: leaving takes the writers' undelivered messages along, so the process
  exits only when every observer that reports its progress has the final sample (or was
  dropped), and not before :data:`EXIT_GRACE` seconds after the end, for observers that do
  not report (a test probe). Exit status 0, or 1 for a failed run.

The node (:mod:`moto_brake_sim.nodes.simulator`) feeds the events (start and reset
requests, what the graph still lacks, the end of the run, the observers' progress) with
the wall time, and acts on the answers (start the run, log a note, exit).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from moto_brake_ros.wire import SIMULATOR_STATES, WHEELS

WAITING, RUNNING, FINISHED, FAILED = (SIMULATOR_STATES.index(name) for name in
                                      ("waiting", "running", "finished", "failed"))
WAIT_NOTE_PERIOD = 5.0  # s between the notes of a requested start that still waits
EXIT_GRACE = 0.5  # s an exit_on_finish run stays after its end, for observers that do not report


class Reply(NamedTuple):
    """A service's answer (std_srvs/Trigger)."""

    success: bool
    message: str


class Step(NamedTuple):
    """What a waiting run does at a look at the graph: ``start`` now, or log ``note``."""

    start: bool = False
    note: str = ""


@dataclass(frozen=True)
class Ending:
    """An ended ``exit_on_finish`` run: exit with ``code`` once the observers have
    ``final_sample`` and ``grace`` seconds have passed since ``since``."""

    final_sample: int
    code: int
    since: float
    grace: float = EXIT_GRACE

    def may_leave(self, caught_up: bool, now: float) -> bool:
        """``caught_up``: every reporting observer has the final sample (or was dropped)."""
        return caught_up and now - self.since >= self.grace


@dataclass(frozen=True)
class GraphCounts:
    """The matched endpoints of the simulator's topics, as the node counts them."""

    wheel_speeds: int           # subscribers of wheel_speeds
    vehicle_speed: int          # subscribers of vehicle_speed
    imu: int                    # subscribers of imu
    observers: tuple[int, ...]  # subscribers of vehicle_state, status (and /clock if published)
    commands: tuple[int, int]   # publishers of brake_torque/front|rear
    setpoints: tuple[int, int]  # subscribers of slip_setpoint/front|rear
    # (topic, readers the graph shows that the simulator's writer has not matched yet)
    unmatched: tuple[tuple[str, int], ...] = ()


@dataclass(frozen=True)
class GraphNeeds:
    """What the start waits for (module docstring)."""

    expected: tuple[bool, bool]   # the wheels whose controllers are expected
    extra_subscribers: int = 0    # observers of the ground truth, the status and /clock
    imu_reason: str = ""          # why the controllers' imu is waited for ('': it is not)
    setpoints: bool = True        # the simulator publishes the set-points

    def missing(self, counts: GraphCounts) -> str:
        """The first thing the graph lacks, for a log line ('' when it is ready)."""
        n = sum(self.expected)
        for count, topic in ((counts.wheel_speeds, "wheel_speeds"),
                             (counts.vehicle_speed, "vehicle_speed")):
            if count < n:
                return f"{n} subscriber(s) of {topic} (the expected controllers)"
        if self.imu_reason and counts.imu < n:
            return f"{n} subscriber(s) of imu ({self.imu_reason})"
        # matched, not only discovered: a volatile reader matched after the start would
        # miss the run's first messages
        if any(count < self.extra_subscribers for count in counts.observers):
            return f"{self.extra_subscribers} observer(s) (extra_subscribers)"
        # DDS matches the two directions of a pair on their own: a reader in the graph that
        # this side has not matched yet gets nothing sent meanwhile (intra.readers_to_match)
        for topic, unmatched in counts.unmatched:
            if unmatched:
                return f"{unmatched} reader(s) of {topic} the graph shows to be matched"
        for i, expected in enumerate(self.expected):
            if expected and counts.commands[i] < 1:
                return f"a brake_torque/{WHEELS[i]} publisher"
            if expected and self.setpoints and counts.setpoints[i] < 1:
                return f"a slip_setpoint/{WHEELS[i]} subscriber"
        return ""


class RunState:
    """One run of the simulator (module docstring): the state, its message, the start."""

    def __init__(self, autostart: bool, exit_on_finish: bool,
                 note_period: float = WAIT_NOTE_PERIOD):
        self.autostart = autostart
        self.exit_on_finish = exit_on_finish
        self.note_period = note_period
        self.reset()

    def reset(self) -> Reply:
        """A new run, waiting (for a start request unless ``autostart``)."""
        self.state = WAITING
        self.message = ""  # why the run ended
        self.start_requested = self.autostart
        self._next_note = 0.0  # 0: the graph has not been looked at since the request
        return Reply(True, "reset: waiting for ~/start or autostart")

    @property
    def name(self) -> str:
        return SIMULATOR_STATES[self.state]

    @property
    def running(self) -> bool:
        return self.state == RUNNING

    @property
    def wants_start(self) -> bool:
        """Waiting, and the start is requested: the graph decides (:meth:`look`)."""
        return self.state == WAITING and self.start_requested

    def request_start(self) -> Reply:
        """``~/start``."""
        if self.state == RUNNING:
            return Reply(True, "the run is already running")
        if self.state != WAITING:
            return Reply(False, f"cannot start: the run is {self.name}")
        self.start_requested = True
        return Reply(True, "starting as soon as the expected controllers are matched")

    def look(self, waiting_for: str, now: float) -> Step:
        """A requested start at wall time ``now``; ``waiting_for``: what the graph still lacks
        ('' when it is ready)."""
        if not self.wants_start:
            return Step()
        if not waiting_for:
            return Step(start=True)
        if now < self._next_note:
            return Step()
        first = self._next_note == 0.0
        self._next_note = now + self.note_period
        return Step() if first else Step(note=f"start requested, waiting for {waiting_for}")

    def begin(self) -> None:
        """The run starts (the graph is ready, or a caller says so)."""
        if self.state != WAITING:
            raise RuntimeError(f"cannot start: the run is {self.name}")
        self.state = RUNNING

    def end(self, failed: bool, message: str) -> None:
        """The run ended (``message``: why)."""
        self.state = FAILED if failed else FINISHED
        self.message = message

    def ending(self, final_sample: int, now: float) -> Ending | None:
        """With ``exit_on_finish``, for a run that ended at ``final_sample`` (its final
        status out at ``now``): the :class:`Ending` that says when the process may exit."""
        if not self.exit_on_finish or self.state not in (FINISHED, FAILED):
            return None
        return Ending(final_sample, 1 if self.state == FAILED else 0, now)
