"""A wrong spec is refused before anything runs, with one line naming the field."""
from __future__ import annotations

from pathlib import Path

import pytest
from campaign_specs import SHORT
from moto_brake_campaign.spec import load_spec
from moto_brake_sim.errors import ConfigError

BASE = """
    name: t
    base: emergency_dry_asphalt
    sampling: {method: grid}
    factors:
      controller: all
"""

CASES = [  # (extra factor lines or a whole spec, field the message must name)
    ("      road: [dry_asphalt, tarmac]\n", "factors.road[1]"),
    ("      vehicle.massive: [0.1]\n", "factors.vehicle.massive"),
    ("      flux: [1]\n", "factors.flux"),
    ("      v0_kmh: {range: [50, 100]}\n", "factors.v0_kmh.range"),
    ("      scenario.setpoint: [2.5]\n", "factors.scenario.setpoint[0]"),
    ("      scenario.sensors.noize.v: [0.1]\n", "factors.scenario.sensors.noize.v[0]"),
    ("      road: [{jump: [dry_asphalt, wet_asphalt]}]\n", "factors.road[0]"),
    ("      scenario.v0: {values: [10], mode: relative}\n", "factors.scenario.v0.mode"),
    ("      vehicle.h: {values: [-1.5], mode: relative}\n", "factors.vehicle.h[0]"),
]


@pytest.mark.parametrize("extra, field", CASES)
def test_bad_factor_is_refused_naming_the_field(write_spec, extra, field):
    path = write_spec(BASE + extra)
    with pytest.raises(ConfigError) as err:
        load_spec(path)
    msg = str(err.value)
    assert field in msg and "\n" not in msg, msg
    assert err.value.field == field


@pytest.mark.parametrize("text, field", [
    (BASE.replace("controller: all", "controller: [gs_sosm, no_such_controller]"),
     "factors.controller[1]"),
    (BASE.replace("emergency_dry_asphalt", "no_such_scenario"), "base"),
    (BASE.replace("method: grid", "method: sobol"), "sampling.method"),
    (BASE.replace("method: grid", "method: lhs"), "sampling.n"),
    (BASE.replace("controller: all", "road: [ice]"), "factors"),
    (BASE + "    timeout: 3\n", ""),
    (BASE.replace("method: grid", "method: lhs, n: 4, cross: [road]"), "sampling.cross[0]"),
])
def test_bad_spec_is_refused(write_spec, text, field):
    with pytest.raises(ConfigError) as err:
        load_spec(write_spec(text))
    assert "\n" not in str(err.value)
    assert (err.value.field or "") == field or field in str(err.value)


def test_controller_file_and_names(write_spec, tmp_path):
    from moto_brake_control.config import resolve_config_path
    from moto_brake_control.names import CONTROLLER_NAMES
    mine = tmp_path / "mine.yaml"
    mine.write_text(resolve_config_path("gs_sosm").read_text())
    spec = load_spec(write_spec(BASE.replace("controller: all",
                                             f"controller: [sosm, {mine}]")))
    assert list(spec.controllers) == ["sosm", str(mine)]
    spec = load_spec(write_spec(BASE))          # `all`: every name --controller accepts
    assert list(spec.controllers) == list(CONTROLLER_NAMES)


def test_digest_follows_what_decides_the_cases(write_spec):
    a = load_spec(write_spec(SHORT, "a.yaml"))
    b = load_spec(write_spec("# a comment\n" + SHORT, "b.yaml"))
    c = load_spec(write_spec(SHORT.replace("0.1]", "0.2]"), "c.yaml"))
    assert a.digest == b.digest != c.digest


def test_shipped_specs_load_and_the_validation_samples_the_robustness_envelope():
    """Every spec in config/campaigns builds; the validation campaign is the robustness
    envelope (same base, overrides and factors but the controller) at other points."""
    root = Path(__file__).resolve().parents[1] / "config" / "campaigns"
    specs = {p.stem: load_spec(p) for p in sorted(root.glob("*.yaml"))}
    assert {"suite", "robustness", "robustness_validation"} <= set(specs)
    rob, val = specs["robustness"], specs["robustness_validation"]

    def envelope(spec):
        return {f.name: (f.values, f.range, f.mode) for f in spec.blocks[0].factors
                if f.name != "controller"}
    assert envelope(val) == envelope(rob)
    assert (val.base_name, val.base, val.method) == (rob.base_name, rob.base, rob.method)
    assert set(val.controllers) == {"abs"} and val.seed != rob.seed and val.n >= rob.n
