"""The false-alarm figure of the jump test against a known road profile: synthetic
records (positions and declared jumps chosen by hand), no simulation."""
import math
from types import SimpleNamespace

import numpy as np
from moto_brake_eval.estimation_metrics import (GROUND_TRUTH_TYPES, ground_truth_figures,
                                                jump_false_alarms)
from moto_brake_sim.params import RoadProfile, load_roads

ROADS = load_roads()
VEH = SimpleNamespace(l_f=0.7, l_r=0.7)
DT = 1e-3


def _record(n: int, v: float, jumps_f=(), jumps_r=()):
    """``n`` samples at constant speed ``v`` from x = 0, jumps declared at those samples."""
    flags_f, flags_r = np.zeros(n, bool), np.zeros(n, bool)
    flags_f[list(jumps_f)] = True
    flags_r[list(jumps_r)] = True
    x = v * DT * np.arange(n)
    return SimpleNamespace(x=x, jump_f=flags_f, jump_r=flags_r, dt=DT,
                           v=np.full(n, v), v_hat=np.full(n, v), cutout_speed=3.0)


def _jump_at(x: float) -> RoadProfile:
    return RoadProfile(((0.0, ROADS["dry_asphalt"]), (x, ROADS["wet_asphalt"])))


def test_a_declaration_on_a_steady_road_is_one_false_alarm():
    rec = _record(1000, 10.0, jumps_r=[400])
    uniform = RoadProfile.uniform(ROADS["snow"])
    assert jump_false_alarms(rec, uniform, VEH) == {"front": 0, "rear": 1}
    fig = ground_truth_figures(rec, uniform, VEH)
    assert fig["jump_false_alarms_front"] == 0 and fig["jump_false_alarms_rear"] == 1
    assert math.isnan(fig["jump_delay_rear_s"])       # no road change: no delay either


def test_the_first_declaration_after_the_change_answers_it_the_others_do_not():
    # 10 m/s, 1 cm per sample: the front (x + 0.7) meets the new road at x = 2.3
    # (sample 230), the rear (x - 0.7) at x = 3.7 (sample 370)
    profile = _jump_at(3.0)
    rec = _record(1000, 10.0, jumps_f=[100, 230, 260], jumps_r=[300, 380])
    assert jump_false_alarms(rec, profile, VEH) == {"front": 2, "rear": 1}
    fig = ground_truth_figures(rec, profile, VEH)
    # a declaration at the change's own sample answers it (delay 0)
    assert fig["jump_delay_front_s"] == 0.0
    assert math.isclose(fig["jump_delay_rear_s"], 10 * DT)
    assert (fig["jump_false_alarms_front"], fig["jump_false_alarms_rear"]) == (2, 1)


def test_a_declaration_before_the_wheel_reaches_the_new_road_is_false_and_the_change_missed():
    profile = _jump_at(3.0)
    rec = _record(1000, 10.0, jumps_f=[240], jumps_r=[300])   # rear: 70 samples early
    fig = ground_truth_figures(rec, profile, VEH)
    assert fig["jump_delay_rear_s"] == math.inf and fig["jump_false_alarms_rear"] == 1
    assert fig["jump_false_alarms_front"] == 0


def test_the_figure_is_a_campaign_column():
    assert GROUND_TRUTH_TYPES["jump_false_alarms_front"] is int
    assert GROUND_TRUTH_TYPES["jump_false_alarms_rear"] is int
