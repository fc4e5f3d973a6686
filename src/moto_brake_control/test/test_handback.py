"""The cut-out hand-back (`kernel.handback_torque`): margin below the recent mean, the
decay while the wheel slips deep, and a hold that only the cut-out itself changes."""
import math

import pytest

from moto_brake_control.config import load_controller_config
from moto_brake_control.controller import MODE_ACTIVE, MODE_CUTOUT, SlipController
from moto_brake_control.kernel import HANDBACK_FLOOR

R = 0.3


def w_for(v, slip):
    return v * (1 - slip) / R


def _active(cfg):
    c = SlipController(cfg, "front", 1e-3, R)
    mean, k = 0.0, 1.0 - math.exp(-1e-3 / cfg.handback_time)
    for _ in range(300):
        o = c.step(w_for(20.0, 0.05), 20.0, 0.1)
        mean += k * (o.torque - mean)
    assert o.mode == MODE_ACTIVE and o.torque > 0.0
    return c, mean


def test_hand_back_is_the_mean_less_the_margin_and_falls_only_while_the_slip_is_deep():
    cfg = load_controller_config("fs_sosm").replace(handback_margin=0.2, handback_slip=0.5)
    c, mean = _active(cfg)
    held = c.step(w_for(2.9, 0.05), 2.9, 0.1)
    assert held.mode == MODE_CUTOUT and held.torque == pytest.approx(0.8 * mean, rel=1e-9)
    # the estimators' caps of the active law (mu-drop cut) do not reach the hold
    c.T = -500.0
    assert c.step(w_for(2.8, 0.05), 2.8, 0.1).torque == held.torque
    # the wheel heads for a lock: the torque falls with time constant handback_time
    # towards half the torque handed back ...
    floor = HANDBACK_FLOOR * held.torque
    outs = [c.step(w_for(2.7, 0.8), 2.7, 0.1) for _ in range(100)]
    assert outs[-1].torque == pytest.approx(floor + (held.torque - floor) * math.exp(-1.0),
                                            rel=0.01)
    assert all(b.torque < a.torque for a, b in zip(outs, outs[1:]))
    # ... and stays where the wheel recovered
    after = [c.step(w_for(2.5, 0.02), 2.5, 0.1).torque for _ in range(50)]
    assert after == [outs[-1].torque] * 50
    # a wheel that never recovers (speed noise at walking pace, the last metres' lock)
    # leaves the floor: the bike still stops
    last = [c.step(0.0, 1.0, 0.1).torque for _ in range(3000)][-1]
    assert last == pytest.approx(floor, rel=1e-6) and last > 0.0


def test_defaults_hold_the_plain_mean():
    cfg = load_controller_config("fs_sosm")
    assert cfg.handback_margin == 0.0 and cfg.handback_slip == 1.0
    c, mean = _active(cfg)
    held = c.step(w_for(2.9, 0.05), 2.9, 0.1)
    assert held.torque == pytest.approx(mean, rel=1e-9)
    assert c.step(0.0, 2.5, 0.1).torque == held.torque    # a locked wheel: slip 1, not > 1
