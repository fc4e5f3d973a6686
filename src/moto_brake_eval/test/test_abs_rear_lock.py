"""`abs` keeps the rear wheel turning at low speed with the rear nearly unloaded: two
emergency stops of the robustness campaign (config/campaigns/robustness.yaml, a heavier
bike with a lower CoG, sensor noise) that locked the rear for 60-120 ms at 4-8 m/s.

* dry asphalt: the front brake unloads the rear below the friction fit's load floor, its
  search never ends, and the first application's pre-fill (9 N m per sample whenever the
  slip was below lambda*) pumped a limit cycle of 0-400 N m into a tyre that carries
  ~100 N m (`estimation.wheel_step`: no pre-fill below the load floor);
* dry cobblestone (peak at 0.40 slip, a flat curve): the rear tracks lambda* ~0.42 with
  the slowest band's V (590 N m/s); past the peak at 5 m/s it took the slip to 1 before
  the torque came down, and the deep-slip dump stopped at 2 x the cut-out speed (it now
  acts down to the cut-out, cutting to 0.8 x the applied torque there).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import yaml

from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.metrics import LOCK_EVENT_MIN_S, evaluate
from moto_brake_sim.params import load_vehicle
from moto_brake_sim.scenario import scenario_from_mapping, scenario_path

# road, relative vehicle changes (mass, h, J, sigma), actuator bandwidth [Hz] and delay [s],
# wheel / vehicle speed noise (1 sigma), sensor seed: robustness cases 384 and 49 (to four
# digits: the lock before the fix needs that close a copy of the case)
CASES = {
    "asphalt_prefill_unloaded_rear": (
        "dry_asphalt", (0.1655, -0.1654, 0.0441, -0.1939), 11.194, 0.00154,
        {"w_f": 0.2352, "w_r": 0.3375, "v": 0.1164}, 669614831),
    "cobblestone_past_a_flat_peak": (
        "dry_cobblestone", (0.1622, -0.1101, -0.0169, -0.0905), 10.337, 0.00024,
        {"w_f": 0.0551, "w_r": 0.4512, "v": 0.1273}, 1722258169),
}


def _case(name: str):
    road, (mass, h, J, sigma), bandwidth, delay, noise, seed = CASES[name]
    data = yaml.safe_load(scenario_path("emergency_dry_asphalt").read_text())
    data.update(road=road, sensors={"noise": noise, "seed": seed})
    scenario = scenario_from_mapping(data, source=f"{name} (test)")
    veh = load_vehicle()
    vehicle = dataclasses.replace(
        veh, mass=veh.mass * (1 + mass), h=veh.h * (1 + h), J_f=veh.J_f * (1 + J),
        J_r=veh.J_r * (1 + J), sigma_f=veh.sigma_f * (1 + sigma),
        sigma_r=veh.sigma_r * (1 + sigma), actuator_bandwidth_hz=bandwidth,
        actuator_delay_s=delay)
    return scenario, vehicle


def _longest_lock_s(rec, wheel: str) -> float:
    """The longest run of locked samples of ``wheel`` above the cut-out speed [s]."""
    locked = np.asarray(getattr(rec, f"locked_{wheel}"), bool) & (rec.v > rec.cutout_speed)
    edges = np.flatnonzero(np.diff(np.r_[0, locked.astype(np.int8), 0]))
    return float(np.max(edges[1::2] - edges[::2], initial=0) * rec.dt)


@pytest.mark.parametrize("name", sorted(CASES))
def test_abs_rear_does_not_lock_near_lift_at_low_speed(name):
    scenario, vehicle = _case(name)
    rec = run_offline(scenario, "abs", vehicle=vehicle)
    m = evaluate(rec)
    assert rec.stopped and not m["pitch_over"]
    # the rear carries little: the mean deceleration is two thirds of this bike's lift
    # limit or more (the lift limit is reached near the peak of the stop)
    assert m["mean_decel"] > 0.65 * m["rear_lift_limit_decel"]
    for wheel in "fr":
        assert _longest_lock_s(rec, wheel) <= LOCK_EVENT_MIN_S, wheel
    assert m["lock_events"] == 0
    assert m["distance_ratio"] < 1.12
