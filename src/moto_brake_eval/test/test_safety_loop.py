"""Safety functions in the offline closed loop: the cut-out hand-back brings every stop to
rest, the rider's demand passes through and is only ever reduced, the baselines run in
every loop path, and the rear-lift guard keeps a bike with a 20 % higher CoG from going
over (DESIGN.md sec. 6 metrics)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import yaml

from moto_brake_control.kernel import MODE_CUTOUT
from moto_brake_control.lift_guard import LiftGuard
from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.metrics import evaluate
from moto_brake_sim.params import load_vehicle
from moto_brake_sim.scenario import scenario_from_mapping, scenario_path


def _scenario(name: str, **changes):
    data = yaml.safe_load(scenario_path(name).read_text())
    data.update(changes)
    return scenario_from_mapping(data, source=f"{name} (test)")


@pytest.mark.parametrize("road", ["snow", "wet_asphalt"])
@pytest.mark.parametrize("controller", ["sosm", "fs_sosm"])
def test_cutout_hands_back_a_torque_that_stops_the_bike(road, controller):
    """Measured speed (the compiled loop): below 3 m/s the torque is the mean of the last
    ~100 ms, held to the stop; the run ends at rest, not rolling at t_max."""
    sc = _scenario(f"emergency_{road}", speed_source="measured", setpoint="peak",
                   v0=15.0, t_max=20.0)
    rec = run_offline(sc, controller)
    assert rec.stopped
    cut = np.flatnonzero(rec.mode_f == MODE_CUTOUT)
    assert len(cut) > 0
    k0 = cut[0]
    held = rec.torque_cmd_f[k0:]
    assert np.all(held == held[0]) and held[0] > 0.0
    recent = rec.torque_cmd_f[k0 - 100:k0]
    assert recent.min() <= held[0] <= recent.max()


@pytest.mark.parametrize("controller", ["fs_sosm", "rule_abs", "pi"])
def test_rider_demand_passes_through_without_abs_action(controller):
    sc = _scenario("emergency_wet_asphalt", speed_source="measured", setpoint="peak",
                   v0=15.0, t_max=10.0, rider={"front": 300.0, "rear": 100.0})
    rec = run_offline(sc, controller)
    assert rec.stopped
    assert np.all(rec.torque_cmd_f <= 300.0) and np.all(rec.torque_cmd_r <= 100.0)
    # a light demand on wet asphalt never locks: it passes through (after the first ramp)
    late = rec.t > 0.5
    assert np.allclose(rec.torque_cmd_f[late], 300.0)
    assert np.allclose(rec.torque_cmd_r[late], 100.0)


@pytest.mark.parametrize("controller", ["fs_sosm", "pi"])
def test_rider_demand_is_reduced_when_it_would_lock(controller):
    sc = _scenario("emergency_wet_asphalt", speed_source="measured", setpoint="peak",
                   v0=20.0, t_max=10.0, rider={"front": 2500.0, "rear": 1200.0})
    rec = run_offline(sc, controller)
    m = evaluate(rec)
    assert rec.stopped and m["lock_events"] == 0
    assert np.all(rec.torque_cmd_f <= 2500.0)
    assert np.median(rec.torque_cmd_f) < 1500.0


@pytest.mark.parametrize("controller", ["rule_abs", "pi"])
def test_baselines_in_the_estimated_loop(controller):
    rec = run_offline("emergency_wet_asphalt", controller)
    m = evaluate(rec)
    assert rec.speed_source == "estimated" and rec.stopped
    assert m["lock_events"] == 0 and not m["pitch_over"]
    assert 1.0 <= m["distance_ratio"] < 1.3


def test_lift_guard_cap():
    veh = load_vehicle()
    g = LiftGuard(EstimationConfig(lift_guard=True), veh, 1e-3, 2500.0)
    assert g.step(-5.0, 0.0, 500.0) == 2500.0               # far from the limit: no cap
    caps = [g.step(-1.1 * g.a_lim, 0.0, 900.0) for _ in range(50)]
    assert caps[0] < 900.0 and all(b < a for a, b in zip(caps, caps[1:]))
    # a lift seen at a lower deceleration than the nominal limit: the reference learns it
    g.step(-0.8 * g.a_lim, 0.2, caps[-1])
    assert g.learned == pytest.approx(0.97 * 0.8 * g.a_lim)
    for _ in range(5000):
        cap = g.step(-0.5 * g.a_lim, 0.0, caps[-1])
    assert cap == 2500.0


def test_abs_keeps_a_higher_cog_from_going_over():
    veh = load_vehicle()
    rec = run_offline("emergency_dry_asphalt", "abs",
                      vehicle=dataclasses.replace(veh, h=1.2 * veh.h))
    m = evaluate(rec)
    assert rec.stopped and not m["pitch_over"]


def test_abs_keeps_a_light_bike_with_a_higher_cog_from_going_over():
    """20 % lighter and a 20 % higher CoG: the rear comes up well below the nominal limit
    and the bike rotates onto its front wheel; the guard's reference follows the tipping
    limit as it rotates (`lift_guard.tip_scale`), so the body comes back instead of going
    over (with the lifted reference a constant offset below the learned one it reached 1.8
    rad)."""
    veh = load_vehicle()
    light_high = dataclasses.replace(veh, mass=0.8 * veh.mass, h=1.2 * veh.h)
    rec = run_offline("emergency_dry_asphalt", "abs", vehicle=light_high)
    m = evaluate(rec)
    assert rec.stopped and not m["pitch_over"]
    assert m["pitch_max_rad"] < 0.5 * m["pitch_over_threshold_rad"]
