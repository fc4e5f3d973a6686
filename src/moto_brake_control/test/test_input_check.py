"""A published set-point outside [0, 1) is refused: counted, flagged, not applied."""
import math

import pytest

from moto_brake_control.input_check import SetpointGate, setpoint_refusal


@pytest.mark.parametrize("slip", [0.0, 0.1, 0.999])
def test_slips_in_0_1_are_set_points(slip):
    assert setpoint_refusal(slip) == ""


@pytest.mark.parametrize("slip", [5.0, 1.0, -0.01, math.nan, math.inf])
def test_anything_else_is_refused_with_the_rule(slip):
    assert "must be" in setpoint_refusal(slip)


def test_the_gate_counts_and_flags_until_a_good_set_point():
    gate = SetpointGate()
    assert not gate.accept(5.0) and gate.flagged and gate.refused == 1
    assert "[0, 1)" in gate.last_reason
    assert not gate.accept(math.nan) and gate.refused == 2
    assert gate.accept(0.1) and not gate.flagged and gate.refused == 2


def test_the_rider_demand_is_a_torque_or_none():
    import math

    from moto_brake_control.input_check import rider_demand
    assert rider_demand(250) == 250.0 and rider_demand(0.0) == 0.0
    for bad in (-1.0, math.nan, math.inf):
        assert math.isnan(rider_demand(bad))


def test_state_flags_as_the_message_declares_them():
    from moto_brake_control.input_check import (FAULT_LATE, FAULT_REJECTED, FAULT_SETPOINT,
                                                state_flags)
    from moto_brake_control.kernel import FAULT_INVALID, FAULT_NAN, FAULT_STALE
    from moto_brake_msgs.msg import SlipControllerState as S
    assert (FAULT_SETPOINT, FAULT_REJECTED, FAULT_LATE) == \
        (S.FAULT_SETPOINT, S.FAULT_REJECTED, S.FAULT_LATE)
    assert state_flags(FAULT_NAN, 0, False, False) == FAULT_NAN
    # the watchdog's stale fail-safe replaces the law's "invalid" (its own fail-safe input)
    assert state_flags(FAULT_INVALID | FAULT_NAN, FAULT_STALE, False, False) == \
        FAULT_STALE | FAULT_NAN
    assert state_flags(0, 0, True, True) == FAULT_SETPOINT | FAULT_REJECTED
