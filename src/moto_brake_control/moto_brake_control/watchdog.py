"""The controller's watchdog on its sample stream: liveness on the steady clock, fitted to
the simulator's pacing mode. No ROS.

- Liveness is measured on the steady clock (``time.monotonic``), never on the node's ROS
  clock: under ``use_sim_time`` that clock is driven by the simulator's ``/clock``, and it
  stands still exactly when the simulator is gone, so a sim-time watchdog never trips.
- **realtime** (or the mode not known yet): no complete sample for ``stale_timeout`` means
  the plant runs on without this controller's attention; the law runs its fail-safe once
  per control period that went by without data (hold, then ramp down: ``controller.py``).
- **lockstep**: the simulator advances only on the answers, so silence is the simulator
  waiting (for the other wheel, a slow process, a SIGSTOP) and no plant time passes: the
  watchdog only reports it. A controller's output then depends on the samples alone, which
  is what makes a lockstep ROS run reproduce the offline loop whatever its neighbours do.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field


@dataclass
class SampleWatchdog:
    """``look(now_ns, samples)`` at every watchdog look (steady time, count of answered
    samples) says how many periods of fail-safe to run now."""

    stale_timeout: float  # [s]
    dt: float             # control period [s]
    lockstep: bool = False
    _samples_seen: int = -1
    _last_good: int | None = None
    _failsafe_until: int | None = None
    silent: bool = False  # the stream is older than stale_timeout now

    def look(self, now_ns: int, samples: int) -> int:
        if samples != self._samples_seen or self._last_good is None:
            self._samples_seen = samples
            self._last_good = now_ns
        age = (now_ns - self._last_good) * 1e-9
        if age <= self.stale_timeout:
            self.silent = False
            self._failsafe_until = None
            return 0
        self.silent = True
        if self.lockstep:
            return 0
        previous = self._failsafe_until if self._failsafe_until is not None else \
            self._last_good + int(self.stale_timeout * 1e9)
        periods = int((now_ns - previous) * 1e-9 / self.dt)
        if periods > 0:
            self._failsafe_until = previous + int(periods * self.dt * 1e9)
        return max(periods, 0)


# prefix maxima of the lateness kept for the proof (the oldest go first): a run's new
# maxima are its slips and stalls, a few per second at most, so this is minutes of them
LATE_RECORDS = 4096


@dataclass
class LateAnswers:
    """Realtime: have this controller's answers come too late for the actuator to apply?

    The actuator applies a command only while it answers a sample at most ``timeout`` of
    plant time old (:mod:`moto_brake_ros.actuator`); otherwise it releases. A controller
    that was descheduled, starved or stopped works through its queued samples afterwards,
    and the slip of those samples is the released wheel's: the law's torque integrator
    winds up on commands that were never applied, and the first command that is in time
    again carries it (on ice, a torque for a dry road after a slow start of a run on a
    busy core, and the wheel locked).

    ``cut(sample, now_ns, torque)`` before each answer (steady clock; ``torque``: the
    integrator's now). Sample k is published at ``p0 + k dt`` plus the simulator's slips
    so far, so ``D_k = now - k dt`` is the answer's lateness up to a constant that a slip
    only raises. Hence for any later answer k, ``D_j - D_k`` is a lower bound on the plant
    time answer j was late (a slip in between only lowers the bound; the simulator's slips
    never make an answer look late). Answer j is **proven** late once a later answer has
    ``D_k < D_j - timeout``: the actuator had released it and all that followed it, so the
    result is the integrator's torque before the first answer proven late (the caller cuts
    the integrator to it: anti-windup by going back to the law's last applied operating
    torque, not a cut to 0, which would make every short stall a new first application),
    else None.

    The first answer above a threshold is a prefix maximum of D, so a stack of the prefix
    maxima (increasing D, with the torque before each) finds it: the records above
    ``D_k + timeout`` are popped and the earliest of them is the answer. It holds however
    the lateness came: a stall (one jump of D, then the backlog worked off) or a controller
    slower than the samples for a while (D rising for hundreds of samples, all wound up,
    then falling: the proof reaches back to where the rise passed the timeout, not to its
    top). During a long backlog it fires again every ``timeout`` of it, back to the same
    torque or an earlier one, so what winds up between two cuts is at most ``timeout`` of
    the law's torque rate. Lockstep has no such timeout: never call it there (the offline
    loop's numbers would change)."""

    timeout: float  # [s] the actuator's command timeout
    dt: float       # control period [s]
    # prefix maxima since the run began: (D [s], the integrator's torque before it [N m])
    _records: deque = field(default_factory=lambda: deque(maxlen=LATE_RECORDS))

    def cut(self, sample: int, now_ns: int, torque: float) -> float | None:
        late = now_ns * 1e-9 - sample * self.dt
        records, cut = self._records, None
        while records and records[-1][0] - late > self.timeout:
            cut = records.pop()[1]
        if not records or late > records[-1][0]:
            records.append((late, torque if cut is None else cut))
        return cut

    def reset(self) -> None:
        """A new run (its sample 0 is published at another time)."""
        self._records.clear()


# answers whose torque is kept to go back to (a second at 1 kHz: the status that says the
# actuator released comes with the samples of its moment, however far behind they are read)
RELEASE_RECORDS = 1024


@dataclass
class ReleasedActuator:
    """Realtime: the actuator says it releases this wheel's commands (the simulator's
    ``status``, published as its ``fallback`` changes): hold the torque integrator.

    A controller that is starved but keeps the samples' pace, its answers a steady 25-50 ms
    late, is never proven late by :class:`LateAnswers` (its lateness does not fall), yet
    the actuator releases every answer (older than ``timeout``), and the law winds its
    integrator up on the released wheel's slip (on ice, up to the brake's limit; the first
    answer in time again locked the wheel). The actuator knows; the status says so.

    ``answer(sample, torque)`` before each answer (``torque``: the integrator's now)
    returns the torque to cut the integrator to, or None. ``report(released, sample,
    torque)`` with each status: released at plant sample S means no answer to a sample
    from ``S - timeout/dt`` on had come, so the hold is the integrator's torque before it
    answered that sample (its torque now if it has not got that far); it lasts until a
    status says the actuator applies the commands again."""

    timeout: float  # [s] the actuator's command timeout
    dt: float       # control period [s]
    hold: float | None = None  # [N m] while released
    # (sample, the integrator's torque before answering it) of the latest answers
    _answers: deque = field(default_factory=lambda: deque(maxlen=RELEASE_RECORDS))

    def answer(self, sample: int, torque: float) -> float | None:
        self._answers.append((sample, torque))
        return self.hold

    def report(self, released: bool, sample: int, torque: float) -> None:
        if not released:
            self.hold = None
            return
        if self.hold is not None:
            return
        first = sample - math.ceil(self.timeout / self.dt - 1e-9)
        self.hold = torque
        for answered, before in reversed(self._answers):
            if answered < first:
                break
            self.hold = before

    def reset(self) -> None:
        """A new run."""
        self.hold = None
        self._answers.clear()
