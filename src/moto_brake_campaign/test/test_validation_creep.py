"""Every run comes to a stop (issue 16's hand-back): the out-of-sample validation run of
`abs` that did not. Case 103 of ``robustness_validation.yaml`` (wet asphalt, front wheel
speed noise 0.5 rad/s, tyre relaxation length -6 %): as the front brake released at 5.5
m/s the wheel overshot the vehicle speed by up to 29 % (the tyre's deflection
unwinding), and the speed estimator, its variance still the prior's 1 (m/s)^2 after the
whole stop's dead reckoning, took that in at once and rose 1.5 m/s above the vehicle;
both controllers then saw a slip far above their set-points and released their brakes,
the wheels rolled at the vehicle's speed without correcting the estimate (the apparent
slip was beyond ``free_slip``), and the bike rolled on at 1.5 m/s to t_max
(`speed_estimator`: the first wheel speed sets the variance too)."""
from __future__ import annotations

from pathlib import Path

from moto_brake_campaign.case import record_case
from moto_brake_campaign.cases import case_by_id
from moto_brake_campaign.spec import load_spec

VALIDATION = Path(__file__).resolve().parents[1] / "config" / "campaigns" / \
    "robustness_validation.yaml"


def test_the_validation_run_that_crept_comes_to_a_stop():
    case = case_by_id(load_spec(VALIDATION), 103)
    assert case.values["controller"] == "abs" and case.values["road"] == "wet_asphalt"
    rec, fig, _ = record_case(case)
    assert fig["stopped"]
    assert fig["stop_time_s"] < 10.0     # an emergency stop from 100 km/h on wet asphalt
    assert fig["lock_events"] == 0
