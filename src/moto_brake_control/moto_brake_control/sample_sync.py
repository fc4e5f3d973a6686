"""Assemble one controller input from messages that arrive on separate topics.

A controller answers sensor sample ``k`` only when it holds the wheel speed *and* the
vehicle speed of that same sample (and, with ``sync_setpoint``, the set-point the
simulator published for it). DDS does not order messages across topics, so pairing by
sample index, not by arrival, is what makes a lockstep run reproduce the offline loop.
Older incomplete samples are dropped once a newer one completes: a controller never
answers a sample out of order. A message of sample 0 after later samples starts a new run
(the simulator was reset): the assembler starts afresh and calls ``on_restart``.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(slots=True)
class ControllerInput:
    sample: int
    stamp_ns: int
    wheel_speed: float
    vehicle_speed: float
    slip_setpoint: float
    valid: bool


class SampleAssembler:
    """Pairs wheel speed, vehicle speed and set-point of one sample index."""

    MAX_PENDING = 64  # samples kept while waiting for their partners (~64 ms at 1 kHz)

    def __init__(self, sync_setpoint: bool, default_setpoint: float = 0.0,
                 on_restart=None):
        self.sync_setpoint = sync_setpoint
        self.on_restart = on_restart
        self.latest_setpoint = float(default_setpoint)
        self.last_answered = -1
        self._pending: dict[int, list] = {}

    def _slot(self, sample: int) -> list | None:
        if sample <= self.last_answered:
            if sample != 0:
                return None  # late message of a sample already answered or skipped
            self.reset()  # sample 0 again: a new run
            if self.on_restart is not None:
                self.on_restart()
        slot = self._pending.get(sample)
        if slot is None:
            if len(self._pending) >= self.MAX_PENDING:
                del self._pending[min(self._pending)]
            # [stamp_ns, wheel_speed, wheel_valid, vehicle_speed, vehicle_valid, setpoint]
            slot = self._pending[sample] = [0, None, True, None, True, None]
        return slot

    def wheel(self, sample: int, stamp_ns: int, speed: float, valid: bool):
        slot = self._slot(sample)
        if slot is not None:
            slot[0], slot[1], slot[2] = stamp_ns, speed, valid
            return self._complete(sample, slot)
        return None

    def vehicle(self, sample: int, speed: float, valid: bool):
        slot = self._slot(sample)
        if slot is not None:
            slot[3], slot[4] = speed, valid
            return self._complete(sample, slot)
        return None

    def setpoint(self, sample: int, slip: float):
        self.latest_setpoint = slip
        if not self.sync_setpoint:
            return None
        slot = self._slot(sample)
        if slot is not None:
            slot[5] = slip
            return self._complete(sample, slot)
        return None

    def _complete(self, sample: int, slot: list):
        if slot[1] is None or slot[3] is None:
            return None
        if self.sync_setpoint:
            if slot[5] is None:
                return None
            setpoint = slot[5]
        else:
            setpoint = self.latest_setpoint
        for k in [k for k in self._pending if k <= sample]:
            del self._pending[k]
        self.last_answered = sample
        return ControllerInput(sample, slot[0], slot[1], slot[3], setpoint, slot[2] and slot[4])

    def reset(self) -> None:
        self.last_answered = -1
        self._pending.clear()
