"""When the simulator advances its model: the two pacing protocols, no ROS.

- :class:`LockstepPacing`: sample k is answered when every expected controller has
  answered it; a controller that stays silent for ``answer_timeout`` wall seconds is
  counted as a miss and its last command held for that period.
- :class:`RealtimePacing`: sample k+1 is due at ``origin + (k+1) dt`` of the wall clock;
  the model then advances one control period with the latest command of each wheel.

The start of a lockstep run is a handshake (:class:`StartHandshake`): sample 0 is never
passed over. Once a reader or writer of the sample's topics has matched since sample 0
went out (on the simulator's side: a match re-made after sample 0 was sent has lost it),
or an ``answer_timeout`` went by without every answer (a miss is counted), sample 0 goes
out again, and every :data:`START_RESEND_PERIOD` after, until every expected controller
has answered it. A start without either sends it once: a sensor topic carries one
message per sample. DDS matches the two directions of a pair on their own: the simulator's
writer can have matched a controller's reader (the start waits for that) while the reader
has not matched the writer yet, and a VOLATILE reader never gets what was sent before its
match; an answer is likewise lost until the controller's writer and the simulator's reader
have matched each other. An answer to sample 0 shows every direction of the per-sample
topics matched, and the model has not moved: the run then goes on from sample 0, as the
offline loop does (a controller answers the repeat of its last answered sample with the
same command, without stepping: :mod:`moto_brake_control.sample_sync`). A controller that
never answers still fails the run after ``max_misses`` misses.

A realtime tick that comes more than a period late (the simulator's own process did not
run: descheduled, stalled) advances the model by **one** period and moves the schedule
on by the periods it lost (``slipped``). The plant must not run ahead through samples
nobody saw: advancing it by the lost periods with the commands of an old sample is a
sensor and actuator outage the braking system does not have (the controllers were on
time; the simulator was not), and on a near-lifted rear wheel a few hundred milliseconds
of it are enough to lock the wheel afterwards. The wall-clock lag it leaves shows in the
run's real-time factor and in ``slipped`` (published as ``missed_ticks``). A command that
misses its own deadline is still held for that period, as a real actuator would hold it.

:class:`CommandTimeout` is the actuator's own watchdog, as an ABS unit's hydraulic
modulator has one: in realtime, a wheel's latest command that answers a sample more than
``timeout`` seconds of plant time older than the current one is not applied; the
actuator falls back to the brake the rider applies without the controller. The rider's
demand reaches the plant only through the controllers (which only ever reduce it), so the
fallback is **release** (0 N m, ``FALLBACK``):
a released brake costs stopping distance, a held one from a stopped or dead controller
locks the wheel (a held torque of a few hundred N m, or a few tens on ice). The age counts
plant samples, not wall time, so a simulator that is itself late (a slipped schedule)
does not trip it; a fresh command ends the fallback at once. Lockstep waits for the
answers instead (a silent controller costs misses, then fails the run: ``max_misses``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

# the actuator's fallback torque (release), shared with the controllers
from moto_brake_ros.actuator import FALLBACK


@dataclass
class RealtimePacing:
    """The wall-clock schedule of a realtime run with control period ``dt`` [s]."""

    dt: float
    origin: float | None = None
    slipped: int = 0

    def start(self, now: float) -> None:
        """Sample 0 is on the wire at ``now``: the schedule starts there."""
        self.origin = now
        self.slipped = 0

    def due(self, k: int) -> float:
        """The wall time sample ``k`` is due."""
        if self.origin is None:
            raise RuntimeError("the realtime schedule has not started")
        return self.origin + k * self.dt

    def tick(self, now: float, k: int) -> float | None:
        """At ``now``, with sample ``k`` out: None while sample k+1 is not due, else its
        lateness [s]; then the model advances one period. A lateness of n >= 1 whole
        periods moves the schedule on by n periods (``slipped``)."""
        late = now - self.due(k + 1)
        if late < 0.0:
            return None
        lost = int(late / self.dt)
        if lost:
            self.origin = self.due(lost)
            self.slipped += lost
        return late


# wall seconds between the sends of sample 0 once it goes out again (lockstep): short
# against answer_timeout
START_RESEND_PERIOD = 0.1


@dataclass
class StartHandshake:
    """Lockstep: when sample 0 goes out again (module docstring). ``matches``: the
    matches ever made by the simulator's writers of the sample's topics and its readers of
    the commands, as the node counts them."""

    period: float = START_RESEND_PERIOD
    matches: int = 0
    armed: bool = False  # sample 0 goes out again every period
    sent_at: float = 0.0
    resends: int = 0  # times sample 0 went out again in this run

    def sent(self, now: float, matches: int) -> None:
        """Sample 0 went out at wall time ``now``, with ``matches`` made so far."""
        self.sent_at, self.matches, self.armed = now, matches, False

    def due(self, now: float, matches: int) -> bool:
        """True when sample 0, still unanswered at ``now``, is to go out again (then
        counted as sent again): at once when ``matches`` grew, then every period."""
        if matches != self.matches:
            self.matches = matches
        elif not self.armed or now - self.sent_at < self.period:
            return False
        self.again(now)
        return True

    def again(self, now: float) -> None:
        """Sample 0 goes out again at ``now`` (and every period after)."""
        self.armed = True
        self.sent_at = now
        self.resends += 1


@dataclass
class CommandTimeout:
    """Which wheels' commands are too old to apply (module docstring), and how often."""

    dt: float       # control period [s]
    timeout: float  # [s] of plant time
    last_sample: list[int] = field(default_factory=lambda: [-1, -1])
    fallback_periods: list[int] = field(default_factory=lambda: [0, 0])
    on_fallback: list[bool] = field(default_factory=lambda: [False, False])

    def command(self, wheel: int, sample: int) -> None:
        """A command of ``wheel`` answering ``sample`` arrived."""
        if sample > self.last_sample[wheel]:
            self.last_sample[wheel] = sample

    def torque(self, wheel: int, k: int, command: float) -> float:
        """The torque the actuator applies over the period after sample ``k``: the
        command, or :data:`FALLBACK` when it answers a sample older than ``timeout``."""
        stale = (k - self.last_sample[wheel]) * self.dt > self.timeout
        self.on_fallback[wheel] = stale
        if not stale:
            return command
        self.fallback_periods[wheel] += 1
        return FALLBACK


def command_refusal(wheel: int, torque: float, code: int, sample: int, published: int) -> str:
    """Why a brake command on ``wheel``'s topic (0 front, 1 rear) is dropped ('' if it is
    not): a torque that is not finite and >= 0, another wheel's ``code``, or an answer to a
    sample not yet ``published``."""
    if math.isfinite(torque) and torque >= 0.0 and sample <= published and code == wheel:
        return ""
    return f"torque {torque!r}, wheel code {code}, sample {sample} (published: {published})"


def unanswered(expected: tuple[bool, bool] | list[bool], last_sample: list[int],
               k: int) -> list[int]:
    """Realtime: the expected wheels whose latest command (``last_sample``) answers a sample
    older than ``k``."""
    return [i for i in range(2) if expected[i] and last_sample[i] < k]


def applied_torques(expected: tuple[bool, bool], commands: list[float],
                    open_loop: tuple[float, float], actuator: CommandTimeout | None,
                    k: int) -> tuple[float, float]:
    """The torques the model gets over the period after sample ``k``: a wheel's latest
    command where a controller is expected, else the scenario's open-loop torque; with
    ``actuator`` (realtime), a command too old to apply is replaced by the fallback."""
    torques = [commands[i] if expected[i] else open_loop[i] for i in range(2)]
    if actuator is not None:
        for i in range(2):
            if expected[i]:
                torques[i] = actuator.torque(i, k, torques[i])
    return torques[0], torques[1]


@dataclass
class LockstepPacing:
    """Which expected controllers have answered the current sample, and the misses."""

    expected: tuple[bool, bool]
    answer_timeout: float
    max_misses: int = 0
    answered: list[bool] = field(default_factory=lambda: [False, False])
    misses: list[int] = field(default_factory=lambda: [0, 0])
    misses_in_row: list[int] = field(default_factory=lambda: [0, 0])

    def published(self) -> None:
        """A new sample went out: nobody has answered it yet."""
        self.answered = [not e for e in self.expected]

    def answer(self, wheel: int) -> bool:
        """``wheel`` answered the current sample; True when every expected one has."""
        self.answered[wheel] = True
        self.misses_in_row[wheel] = 0
        return all(self.answered)

    def timed_out(self, waited: float) -> bool:
        """True when the current sample has waited ``answer_timeout`` (the silent wheels
        are counted as misses by :meth:`count_misses`)."""
        return waited >= self.answer_timeout

    def count_misses(self) -> tuple[list[int], int | None]:
        """Count a miss for each silent wheel; returns (the silent wheels, the wheel that
        reached ``max_misses`` in a row or None)."""
        silent = [i for i in range(2) if not self.answered[i]]
        failed = None
        for i in silent:
            self.misses[i] += 1
            self.misses_in_row[i] += 1
            if failed is None and self.max_misses and self.misses_in_row[i] >= self.max_misses:
                failed = i
        return silent, failed

    def count_late(self, last_sample: list[int], k: int) -> None:
        """Realtime: a tick after sample ``k`` is due; an expected wheel whose latest
        command (``last_sample``) answers an older sample missed it."""
        for i in unanswered(self.expected, last_sample, k):
            self.misses[i] += 1


@dataclass
class ObserverPacing:
    """Lockstep back-pressure from the observers of a run (``ObserverProgress.msg``).

    A recorder or a probe takes every message of every sample, but nothing in the lockstep
    protocol waits for it: on a loaded machine it falls behind, and once it is more than the
    topics' history depth behind (5000 samples, :mod:`moto_brake_ros.qos`) DDS drops the
    oldest messages for it. An observer therefore reports the newest sample it has taken,
    and the simulator holds sample k until every observer it has heard from reports at least
    ``k - lead``. An observer that reports no progress for ``timeout`` wall seconds while it
    holds the run is dropped (it died, or it is stuck): the run goes on without it, and the
    observer's own completeness check reports what it lacks.
    """

    lead: int         # samples the run may be ahead of its slowest observer; 0: no waiting
    timeout: float    # wall seconds without progress after which a holding observer is dropped
    progress: dict[str, int] = field(default_factory=dict)
    changed_at: dict[str, float] = field(default_factory=dict)
    dropped: set[str] = field(default_factory=set)
    held_samples: int = 0  # samples that had to wait for an observer
    _last_held: int = -1

    def report(self, observer: str, sample: int, now: float) -> None:
        """``observer`` has taken every message up to ``sample`` (at wall time ``now``)."""
        if observer in self.dropped:
            return
        if sample > self.progress.get(observer, -1):
            self.changed_at[observer] = now
        self.progress[observer] = max(sample, self.progress.get(observer, -1))

    def _behind(self, k: int, now: float) -> tuple[bool, list[str]]:
        """Is an observer short of sample ``k``? Those short of it for ``timeout`` without
        progress are dropped first (returned)."""
        dropped = [o for o, s in self.progress.items()
                   if s < k and now - self.changed_at[o] > self.timeout]
        for o in dropped:
            self.dropped.add(o)
            del self.progress[o], self.changed_at[o]
        return any(s < k for s in self.progress.values()), dropped

    def caught_up(self, k: int, now: float) -> tuple[bool, list[str]]:
        """Has every observer taken the run up to sample ``k`` (the final one: the simulator
        may leave, its writers' undelivered messages go with it)? And those dropped."""
        behind, dropped = self._behind(k, now)
        return not behind, dropped

    def holds(self, k: int, now: float) -> tuple[bool, list[str]]:
        """Must sample ``k`` wait? And the observers dropped by this call (timed out)."""
        if self.lead <= 0 or not self.progress:
            return False, []  # the per-sample case without observers: nothing to look at
        held, dropped = self._behind(k - self.lead, now)
        if held and k != self._last_held:
            self.held_samples += 1
            self._last_held = k
        return held, dropped
