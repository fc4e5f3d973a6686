"""The `auto` set-point's probe on a noisy snow stop with a slow, delayed actuator.

Wheel-speed noise (0.35 rad/s, as in the robustness campaign) drives the slip loop into
a limit cycle, and an actuator at 7.5 Hz with 3 ms of delay (the estimator's model: 10 Hz,
none) makes the modelled torque lead the real one in phase with that cycle: the fitted
curve flattens and its target sits at the cycle's low end, below the slip where snow's
mu reaches 97 % of its peak (docs/control.md, Limits). The perturb-and-observe probe
judges lambda* by the friction it actually gets (a window's mean measured mu) and takes
lambda* into the band where mu is within 3 % of the peak, and the stop is shorter.
"""

import numpy as np
import pytest

from moto_brake_control.config import load_controller_config
from moto_brake_control.estimation_config import EstimationConfig
from moto_brake_sim.params import load_roads
from slow_actuator_utils import clean_stop, slow_actuator_stop

SNOW = load_roads()["snow"]


@pytest.mark.parametrize("seed", [1, 2])
def test_probe_takes_a_noisy_snow_stop_with_a_slow_actuator_to_the_peak(seed):
    scenario, vehicle = slow_actuator_stop("emergency_snow", seed, 0.35, 7.5, 0.003)
    cfg = load_controller_config("abs")
    # the search's lower end at the estimator's default: the shipped (tuned) search_start
    # is above snow's 97 % band edge and would floor lambda* there, hiding the fit's bias
    # the probe is there to correct
    cfg = cfg.replace(estimation=cfg.estimation.replace(
        search_start=EstimationConfig().search_start))
    off = cfg.replace(estimation=cfg.estimation.replace(probe_slip=0.0))
    lo, hi = SNOW.share_band(0.97)
    ratio = {}
    for name, c in (("probe", cfg), ("off", off)):
        rec, fig = clean_stop(scenario, c, vehicle)
        ratio[name] = fig["distance_ratio"]
        # the stop after the first application, above the low-speed end
        m = (np.asarray(rec.t) > 1.0) & (np.asarray(rec.v) > 5.0)
        sp = float(np.median(np.asarray(rec.setpoint_f)[m]))
        target = float(np.median(np.asarray(rec.target_f)[m]))
        # the fit's own target is biased low in both runs (the premise)
        assert target < lo
        if name == "probe":
            assert lo <= sp <= hi, (sp, lo, hi)
        else:
            assert sp < lo
    assert ratio["probe"] < ratio["off"] - 0.05, ratio
