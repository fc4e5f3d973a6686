"""The suite's mu jumps at 10 m/s (the lowest speed band edge) with `abs`: each wheel's
jump declared within 100 ms of that wheel reaching the new road (issue 15's must-show),
against the road profile the run ended on, and no declaration before it.

At 10 m/s the wheel's slip dynamics outrun the tyre's relaxation, so the residual of a
jump is lower and longer than at 25 m/s; the CUSUM jump test (docs/control.md, "Mu jump")
is what declares these. One rear wheel cannot see its road change within 100 ms and is
pinned as such (strict xfail: a fix shows up as a pass): the rear of dry -> wet asphalt is
braked at a slip below 0.01 for 0.2 s after the change (dry and wet asphalt carry the same
mu there). The rear of wet -> dry asphalt: as the front meets the new road the bike's
deceleration steps and the rear's slip swings through zero and back; the swing must not
be declared before the rear gets there (it was, ~40 ms early, while it could pull the
speed estimate up: docs/control.md, "Limits").

At 25 m/s the rear of wet cobblestone -> dry asphalt is pinned too: there the front's
force step made the rear's load estimate read light for ~10 ms (the pitch term's
low-pass lags the transfer term), which was declared on the rear before it reached the
dry road; the jump test's bound allows for the estimate's lag (`jump_bound`)."""
from __future__ import annotations

import math
from pathlib import Path

import pytest
from moto_brake_campaign.case import record_case
from moto_brake_campaign.cases import generate
from moto_brake_campaign.spec import load_spec
from moto_brake_eval.estimation_metrics import ground_truth_figures

SUITE = Path(__file__).resolve().parents[1] / "config" / "campaigns" / "suite.yaml"
LIMIT = 0.1


def _case(jump: list[str], at_v: float):
    spec = load_spec(SUITE)
    for case in generate(spec):
        road = case.values.get("road")
        if (case.values.get("controller") == "abs" and isinstance(road, dict)
                and road.get("jump") == jump and road.get("at_v") == at_v):
            return case
    raise AssertionError(f"the suite has no abs case with the jump {jump} at {at_v} m/s")


_FIGURES: dict = {}


def _figures(jump: tuple[str, str], at_v: float = 10.0) -> dict:
    if (jump, at_v) not in _FIGURES:
        rec, _, (_, _, vehicle) = record_case(_case(list(jump), at_v))
        _FIGURES[jump, at_v] = ground_truth_figures(rec, rec.road_profile, vehicle)
    return _FIGURES[jump, at_v]


WHEELS = [(("dry_asphalt", "wet_asphalt"), "front"),
          (("wet_asphalt", "dry_asphalt"), "front"),
          (("wet_asphalt", "dry_asphalt"), "rear"),
          (("dry_asphalt", "wet_cobblestone"), "front"),
          pytest.param(("dry_asphalt", "wet_asphalt"), "rear",
                       marks=pytest.mark.xfail(strict=True, reason="rear barely braked: "
                                               "the change is not observable for 0.2 s")),
          (("dry_asphalt", "wet_cobblestone"), "rear")]


@pytest.mark.parametrize(("jump", "wheel"), WHEELS)
def test_a_10_mps_jump_is_declared_within_100_ms(jump, wheel):
    fig = _figures(jump)
    delay = fig[f"jump_delay_{wheel}_s"]
    assert not math.isnan(delay)              # the road changed under this wheel
    assert 0.0 <= delay <= LIMIT, f"{jump} {wheel}: declared {1e3 * delay:.0f} ms after"
    assert fig[f"jump_false_alarms_{wheel}"] == 0


def test_the_front_s_force_step_is_not_declared_on_the_rear():
    """Wet cobblestone -> dry asphalt at 25 m/s: the rear's jump declared within 100 ms
    of the rear reaching the dry road and none before (the front's force step reads as a
    transient of the rear's load estimate, not as the rear's road)."""
    fig = _figures(("wet_cobblestone", "dry_asphalt"), 25.0)
    assert 0.0 <= fig["jump_delay_rear_s"] <= LIMIT
    assert fig["jump_false_alarms_rear"] == 0
    assert 0.0 <= fig["jump_delay_front_s"] <= LIMIT
    assert fig["jump_false_alarms_front"] == 0
