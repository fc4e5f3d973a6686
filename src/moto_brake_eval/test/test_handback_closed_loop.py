"""The cut-out hand-back of `abs` on ice with a speed estimate that reads low.

An accelerometer bias of -0.02 m/s^2 (it reads more deceleration than there is) makes
the dead-reckoned speed ~1 m/s low after the 50 s stop, so the ABS hands back at a
true speed of ~4 m/s, well above the 3 m/s cut-out; wheel-speed noise as in the
robustness campaign. Ice has no friction peak (mu saturates at 0.05): the plain mean of
the limit cycle, held, decelerates the wheel into a lock above the true cut-out; the
shipped hand-back (`handback_margin`, `handback_slip`) keeps the wheel rolling to the
stop.
"""
import dataclasses

import numpy as np
import pytest

from moto_brake_control.config import load_controller_config
from moto_brake_control.kernel import MODE_CUTOUT
from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.metrics import evaluate
from moto_brake_sim.scenario import load_scenario
from moto_brake_sim.sensors import ImuConfig


def _biased_ice(seed: int):
    base = load_scenario("emergency_ice")
    sensors = dataclasses.replace(base.sensors, seed=seed,
                                  noise={"w_f": 0.3, "w_r": 0.3, "v": 0.0},
                                  imu=ImuConfig(bias={"ax": -0.02, "az": 0.0, "q": 0.0}))
    return base.replace(sensors=sensors, t_max=90.0)


# seeds whose plain-mean hand-back locks (of seeds 1-16: 2, 3, 5-7, 12, 13, 15 and 16)
# and which hand back above 3.9 m/s; the shipped hand-back keeps all 16 lock-free (the
# seeds change with anything that moves the stop's samples: the estimators, the gains)
@pytest.mark.parametrize("seed", [5, 6])
def test_ice_stop_with_a_low_speed_estimate_does_not_lock_at_the_hand_back(seed):
    scenario = _biased_ice(seed)
    abs_cfg = load_controller_config("abs")
    rec = run_offline(scenario, abs_cfg)
    fig = evaluate(rec)
    k = int(np.argmax(np.asarray(rec.mode_f) == MODE_CUTOUT))
    assert rec.v[k] > 3.9 and rec.v_hat[k] < 3.05        # handed back early (estimate low)
    assert fig["stopped"] and fig["lock_events"] == 0   # no lock > 20 ms above the TRUE 3 m/s
    # the held torque is a defined one, > 0: what the road carries, not 0
    assert np.all(np.asarray(rec.torque_cmd_f)[k:] > 0.0)
    # the plain recent mean, held, locks the wheel in the same run
    plain = abs_cfg.replace(handback_margin=0.0, handback_slip=1.0)
    assert evaluate(run_offline(scenario, plain))["lock_events"] > 0
