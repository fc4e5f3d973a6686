"""Rules for what a controller takes from the wire, as pure functions (the node calls them),
and the fault bits its state reports for them.

A slip set-point lambda* (29) is a slip: in [0, 1) (``SlipSetpoint.slip``). A 5.0 or a NaN
published by somebody would drive the law towards a locked wheel, so it is refused: not
handed to the assembler, counted, and flagged in the controller's state
(``SlipControllerState.FAULT_SETPOINT``) until an acceptable set-point arrives; the
controller keeps the set-point it had.
"""
from __future__ import annotations

import math

from .kernel import FAULT_INVALID

SETPOINT_MIN, SETPOINT_MAX = 0.0, 1.0   # [SETPOINT_MIN, SETPOINT_MAX): a slip
# SlipControllerState.fault_flags bits beside the law's (kernel.FAULT_*): a refused
# set-point, messages refused since the previous state, answers too late for the actuator
FAULT_SETPOINT, FAULT_REJECTED, FAULT_LATE = 16, 32, 64


def setpoint_refusal(slip: float) -> str:
    """Why ``slip`` is not a set-point ('' if it is one)."""
    if not (isinstance(slip, (int, float)) and math.isfinite(slip)):
        return f"slip set-point {slip!r} must be a finite number"
    if not SETPOINT_MIN <= slip < SETPOINT_MAX:
        return f"slip set-point {slip!r} must be in [{SETPOINT_MIN:g}, {SETPOINT_MAX:g})"
    return ""


class SetpointGate:
    """Counts the refused set-points; ``flagged`` while the last one received was refused."""

    def __init__(self) -> None:
        self.refused = 0
        self.flagged = False
        self.last_reason = ""

    def accept(self, slip: float) -> bool:
        reason = setpoint_refusal(slip)
        self.flagged = bool(reason)
        if reason:
            self.refused += 1
            self.last_reason = reason
        return not reason


def rider_demand(torque: float) -> float:
    """The rider's brake demand [N m] a message carries: NaN (no rider: the controller may
    use up to T_max) for a negative or non-finite one."""
    x = float(torque)
    return x if math.isfinite(x) and x >= 0.0 else math.nan


def rider_for(external: float, scenario: float) -> float:
    """The demand the law gets for a sample: an external rider's (``rider_demand/<wheel>``,
    the latest, already through `rider_demand`) while it carries one, else the scenario's
    for that sample (``rider_profile/<wheel>``; NaN: none). The person on the lever wins
    over a simulated one, as a person's set-point beats the scenario's; an external
    negative or non-finite demand hands back to the scenario's."""
    return scenario if math.isnan(external) else external


def state_flags(law_flags: int, watchdog_flags: int, setpoint_refused: bool,
                rejected_new: bool) -> int:
    """The fault bits of a published state: the law's; ``watchdog_flags`` (FAULT_STALE of
    the node's watchdog) in place of the law's FAULT_INVALID, whose fail-safe the watchdog
    drives; FAULT_SETPOINT while the last set-point received was refused; FAULT_REJECTED
    when messages were refused since the previous state."""
    flags = (law_flags & ~FAULT_INVALID) | watchdog_flags if watchdog_flags else law_flags
    if setpoint_refused:
        flags |= FAULT_SETPOINT
    if rejected_new:
        flags |= FAULT_REJECTED
    return flags
