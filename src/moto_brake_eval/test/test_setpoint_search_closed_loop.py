"""The `auto` set-point's search on a flat curve with a slow, delayed actuator.

Dry cobblestone (peak slip 0.40, mu within 3 % of its peak from ~0.31): with an
actuator at 7 Hz and 4 ms of delay (the estimator's model: 10 Hz, none) the young fit's
target sits far below the peak and the first application's overshoot passes it, so a
search ended by the fit alone after 30 samples ends within ~50 ms at a slip of ~0.06 and
lambda* then creeps up at the tracking rate. Two things keep the front's search going
to near the peak, and each makes the stop shorter (docs/control.md, "The auto
set-point"): the minimum of fit data before its search may end (`search_min_front`,
0.2 s in `abs`, past the first application's transient), and the evidence test
(`search_window`: the search ends only once the measured mu, averaged over windows, has
stopped rising with the slip).
"""

import numpy as np
import pytest

from moto_brake_control.config import load_controller_config
from moto_brake_control.setpoint_policy import TRACK
from moto_brake_sim.params import load_roads
from slow_actuator_utils import clean_stop, slow_actuator_stop

COBBLE = load_roads()["dry_cobblestone"]


@pytest.mark.parametrize("seed", [1, 2])
def test_search_on_a_flat_curve_with_a_slow_actuator_ends_near_the_peak(seed):
    scenario, vehicle = slow_actuator_stop("emergency_dry_cobblestone", seed, 0.2, 7.0, 0.004)
    shipped = load_controller_config("abs")   # the minimum on, the evidence test off
    est = shipped.estimation
    fit_alone = shipped.replace(estimation=est.replace(search_min_front=0.0))
    evidence = shipped.replace(estimation=est.replace(search_min_front=0.0, search_window=0.05))
    edge, _ = COBBLE.share_band(0.97)
    ratio = {}
    for name, c in (("fit alone", fit_alone), ("minimum", shipped), ("evidence", evidence)):
        rec, fig = clean_stop(scenario, c, vehicle)
        ratio[name] = fig["distance_ratio"]
        phase = np.asarray(rec.policy_f)
        end = int(np.argmax(phase == TRACK))
        assert phase[end] == TRACK
        sp_end = float(np.asarray(rec.setpoint_f)[end])
        if name == "fit alone":
            # the premise: the fit alone ends the search far below the peak
            assert sp_end < 0.5 * edge, (sp_end, edge)
        else:
            assert sp_end >= edge, (name, sp_end, edge)
    for name in ("minimum", "evidence"):
        assert ratio[name] < ratio["fit alone"] - 0.03, ratio
