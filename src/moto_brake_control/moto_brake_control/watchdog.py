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

from dataclasses import dataclass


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


@dataclass
class LateAnswers:
    """Realtime: have this controller's answers come too late for the actuator to apply?

    The actuator applies a command only while it answers a sample at most ``timeout`` of
    plant time old (:mod:`moto_brake_ros.actuator`); otherwise it releases. A controller
    that was descheduled or stopped works through its queued samples afterwards, and the
    slip of those samples is the released wheel's: the law's torque integrator winds up on
    commands that were never applied, and the first command that is in time again carries
    it (on ice, 1450-1800 N m after a 250 ms stall at the start of a run on a busy core,
    and the wheel locked).

    ``cut(sample, now_ns, torque)`` before each answer (steady clock; ``torque``: the
    integrator's now): sample k is published at ``p0 + k dt`` plus the simulator's own
    slips, so ``D = now - k dt`` is the answer's lateness up to a constant, and it only
    falls when samples are answered faster than they are produced, i.e. when a backlog is
    worked off (a slip of the simulator raises it). A fall of more than ``timeout`` below
    its highest value since the last cut proves the answer at that highest value was at
    least ``timeout`` late: the actuator had released it and what followed. The result is
    then the integrator's torque at that answer, where the backlog began (the caller cuts
    the integrator to it: anti-windup by holding at the law's last operating torque, not
    a cut to 0, which would make every short stall a new first application), else None.
    A lower bound on the
    lateness, so it never fires on answers that were applied; during a long backlog it
    fires every ``timeout`` of it, always back to the torque before the backlog, so what
    winds up between two cuts is at most ``timeout`` of the law's torque rate. Lockstep
    has no such timeout: never call it there (the offline loop's numbers would change)."""

    timeout: float  # [s] the actuator's command timeout
    dt: float       # control period [s]
    _highest: float | None = None  # the highest D [s] since the last cut
    _torque: float = 0.0           # the integrator's torque at that answer [N m]

    def cut(self, sample: int, now_ns: int, torque: float) -> float | None:
        late = now_ns * 1e-9 - sample * self.dt
        if self._highest is None or late > self._highest:
            self._highest, self._torque = late, torque
            return None
        if self._highest - late > self.timeout:
            self._highest = late
            return self._torque
        return None

    def reset(self) -> None:
        """A new run (its sample 0 is published at another time)."""
        self._highest, self._torque = None, 0.0
