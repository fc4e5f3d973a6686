"""The rear wheel's mu jumps in closed loop with `abs`, and the jump test on a light wheel.

Braked behind a front on dry asphalt the rear carries 10-25 % of its static load; its
wet-to-dry jump must still be declared within 100 ms of the rear reaching the dry road,
and a light wheel's falling residual (a load-transfer transient, not a road change) must
not declare one.
"""

import numpy as np
import pytest
from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_control.friction_estimator import (FP_FZ0, LOAD_GATE, friction_params,
                                                   jump_beyond)
from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.estimation_metrics import jump_delays
from moto_brake_sim.params import load_vehicle
from moto_brake_sim.scenario import load_scenario

VEH = load_vehicle()


@pytest.mark.parametrize("compiled", [True, False])
def test_rear_low_to_high_jump_detected_within_100ms(compiled):
    sc = load_scenario("jump_wet_to_dry")
    rec = run_offline(sc, "abs", compiled=compiled)
    delays = jump_delays(rec, sc.road_profile, VEH)
    assert delays["rear"] is not None and 0.0 <= delays["rear"] <= 0.1
    assert delays["front"] is not None and delays["front"] <= 0.1
    # the case this pins: the rear is light when it meets the dry road (its load
    # share after the load transfer (25), 1 + h a / (g l_f), below LOAD_GATE)
    k0 = int(np.argmax(np.asarray(rec.x) - VEH.l_r >= sc.road_profile.starts[1]))
    assert 1.0 + VEH.h * rec.a[k0] / (VEH.g * VEH.l_f) < LOAD_GATE
    # one declared jump per wheel: none before the rear reaches the new road
    assert int(np.count_nonzero(rec.jump_r)) == 1
    assert int(np.count_nonzero(rec.jump_r[:k0])) == 0


def test_light_wheel_counts_a_rise_against_a_load_scaled_bound_and_no_drop():
    fp = friction_params(EstimationConfig(), "rear", VEH, 1e-3)
    c = EstimationConfig()
    mu_p = 1.0
    bound = max(c.jump_min, c.jump_threshold * mu_p)
    full = fp[FP_FZ0]
    # a loaded wheel: either sign beyond the bound
    assert jump_beyond(fp, 1.01 * bound, mu_p, full)
    assert jump_beyond(fp, -1.01 * bound, mu_p, full)
    assert not jump_beyond(fp, 0.99 * bound, mu_p, full)
    # at a sixth of its static load: the bound x LOAD_GATE / (1/6), rises only
    light = full / 6.0
    scaled = bound * LOAD_GATE * 6.0
    assert jump_beyond(fp, 1.01 * scaled, mu_p, light)
    assert not jump_beyond(fp, 0.99 * scaled, mu_p, light)
    assert not jump_beyond(fp, -10.0 * scaled, mu_p, light)
