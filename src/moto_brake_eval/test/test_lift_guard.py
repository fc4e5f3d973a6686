"""Rear-lift guard: the feed-forward start of its cap, the cap's anti-windup rise, and the
tipping limit of a bike rotating about its front contact."""
import math

import pytest

from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_control.lift_guard import LiftGuard, tip_scale
from moto_brake_sim.params import load_vehicle


def _guard(**kw) -> LiftGuard:
    return LiftGuard(EstimationConfig(lift_guard=True, **kw), load_vehicle(), 1e-3, 2500.0)


def test_static_torque_decelerates_the_nominal_bike_at_the_reference():
    veh = load_vehicle()
    g = _guard(lift_start=1.0)
    a_ref = 0.97 * veh.g * veh.l_f / veh.h
    # wheel equation (20) with the front carrying m a_ref and dw/dt = -a_ref / r_f
    assert g.T_static == pytest.approx(veh.r_f * veh.mass * a_ref + veh.J_f * a_ref / veh.r_f)
    assert g.cap == pytest.approx(g.T_static)
    assert _guard(lift_start=0.8).cap == pytest.approx(0.8 * g.T_static)
    assert _guard().cap == 2500.0            # lift_start 0: no feed-forward cap


def test_cap_does_not_wind_up_while_it_does_not_bind():
    g = _guard(lift_start=0.8, lift_rise=600.0)
    cap0 = g.cap
    # first application: deceleration far below the reference, front torque below the cap
    for _ in range(200):
        cap = g.step(-2.0, 0.0, 0.5 * cap0)
    assert cap == cap0
    # binding: the cap rises at lift_rise (0.6 N m per 1 ms sample), no faster
    for _ in range(100):
        cap = g.step(-2.0, 0.0, g.cap)
    assert cap == pytest.approx(cap0 + 100 * 0.6)


def test_cap_falls_above_the_reference_and_the_former_law_without_lift_rise():
    g = _guard(lift_start=0.8, lift_rise=600.0)
    cap = g.step(-1.05 * g.a_lim, 0.0, g.cap)
    assert cap < 0.8 * g.T_static
    # lift_rise 0: the former law, rising at the fall law's rate whether it binds or not
    f = _guard(lift_start=0.8)
    assert f.step(-2.0, 0.0, 0.0) > 0.8 * f.T_static


@pytest.mark.parametrize("rotation", [0.0, 0.05, 0.2, 0.5, 0.8])
def test_tip_scale_is_the_moment_balance_of_the_rotated_body(rotation):
    """The CoG at (l_f, h) from the front contact, the body rotated forward by
    ``rotation``: the deceleration whose moment about the contact balances the weight's,
    relative to the level bike's g l_f / h."""
    veh = load_vehicle()
    x = veh.l_f * math.cos(rotation) - veh.h * math.sin(rotation)   # ahead of the contact
    z = veh.h * math.cos(rotation) + veh.l_f * math.sin(rotation)   # above it
    a_tip = veh.g * x / z if x > 0.0 else 0.0
    tip = math.atan2(veh.l_f, veh.h)
    assert tip_scale(tip, rotation) == pytest.approx(a_tip / (veh.g * veh.l_f / veh.h))
    assert tip_scale(tip, -0.1) == 1.0 and tip_scale(tip, tip + 0.1) == 0.0


def test_lifted_reference_falls_as_the_bike_rotates():
    """Lifted at the same deceleration, a bike rotated further onto its front wheel is
    held to a lower reference, so the cap falls faster."""
    def cap_after(pitch):
        g = _guard(lift_start=1.0)
        g.step(-0.9 * g.a_lim, 0.15, g.cap)          # the lift: the reference is learned
        return g.step(-0.85 * g.a_lim, pitch, g.cap)
    assert cap_after(0.35) < cap_after(0.2) < cap_after(0.15)
