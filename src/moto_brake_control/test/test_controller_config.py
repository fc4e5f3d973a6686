"""Controller configuration: shipped files, flat ROS names, refusals naming field and rule."""
import pytest
import yaml

from moto_brake_control.config import (PARAMETERS, config_from_parameters, load_controller_config,
                                       parameters_from_yaml, resolve_config_path, to_parameters,
                                       validate_controller_config)
from moto_brake_control.errors import ControllerConfigError
from moto_brake_control.names import CONTROLLERS


@pytest.mark.parametrize("name", CONTROLLERS)
def test_shipped_configs_load_and_validate(name):
    cfg = load_controller_config(name)
    assert cfg.controller == name
    assert validate_controller_config(cfg) == []
    assert cfg.front.V != cfg.rear.V            # front/rear tuned for their loads (Sec. V)


@pytest.mark.parametrize("name", CONTROLLERS)
def test_flat_ros_parameters_round_trip(name):
    cfg = load_controller_config(name)
    flat = to_parameters(cfg)
    for k, v in flat.items():   # ROS: scalars or homogeneous non-empty arrays
        assert isinstance(v, (str, float, bool)) or (isinstance(v, list) and v and
                                                       all(isinstance(x, float) for x in v)), k
    assert set(flat) == {p.name for p in PARAMETERS}
    assert config_from_parameters(flat) == cfg
    raw = parameters_from_yaml(resolve_config_path(name).read_text())
    assert "front.V" in raw and "differentiator.L" in raw and "speed_bands" in raw


def test_the_parameters_file_has_a_section_per_wheel_node_and_refuses_the_old_layout():
    text = resolve_config_path("gs_sosm").read_text()
    tree = yaml.safe_load(text)
    assert set(tree) == {"/**", "/moto/slip_controller_front", "/moto/slip_controller_rear"}
    assert "V" in tree["/moto/slip_controller_rear"]["ros__parameters"]
    assert not any(k in tree["/**"]["ros__parameters"] for k in ("front", "rear"))
    old = {"/**": {"ros__parameters": {"controller": "gs_sosm", "front": {"V": [1.0]}}}}
    with pytest.raises(ControllerConfigError,
                       match=r"front.V: .* V under /moto/slip_controller_front"):
        parameters_from_yaml(old)


def test_a_gain_the_theory_cannot_certify_is_accepted():
    # (4)/(17)/(19) are a certificate over the design envelope (design.certify), not a
    # refusal: the tested gains of the shipped files are far below what they ask
    cfg = load_controller_config("fs_sosm")
    low = cfg.replace_wheel("front", V=(cfg.front.V[0], 1.0) + cfg.front.V[2:])
    assert validate_controller_config(low) == []


def test_alpha_outside_the_law_refused():
    cfg = load_controller_config("sosm")
    bad = cfg.replace_wheel("rear", alpha_star=(1.5,))
    assert validate_controller_config(bad) == ["rear.alpha_star[0] = 1.5 must be in (0, 1]"]


def test_an_envelope_that_bounds_nothing_is_refused_one_line_per_rule():
    import dataclasses
    cfg = load_controller_config("fs_sosm")
    env = dataclasses.replace(cfg.design_envelope, slip_min=0.3, slip_rate=(1.0, 2.0), roads=" ,")
    assert validate_controller_config(cfg.replace(design_envelope=env)) == [
        "design_envelope.slip_min = 0.3 must be below design_envelope.slip_max = 0.25",
        "design_envelope.slip_rate has 2 values, needs 1 or 4 (one per region)",
        "design_envelope.roads = ' ,' must name at least one road"]
    bad = dataclasses.replace(cfg.design_envelope, slip_rate=(0.0,))
    assert validate_controller_config(cfg.replace(design_envelope=bad)) == [
        "design_envelope.slip_rate[0] = 0.0 must be in (0, 1e+06]"]


def test_gs_requires_common_alpha():
    cfg = load_controller_config("gs_sosm")
    bad = cfg.replace_wheel("front", alpha_star=(0.3, 0.2, 0.3, 0.3))
    assert any("GS-SOSM switches V only" in r for r in validate_controller_config(bad))


def test_structural_refusals():
    cfg = load_controller_config("fs_sosm")
    r = validate_controller_config(cfg.replace(speed_bands=(18.0, 10.0, 25.0)))
    assert any("strictly increasing" in x for x in r)
    r = validate_controller_config(cfg.replace_wheel("rear", V=(1.0, 2.0)))
    assert any("needs 4" in x for x in r)
    with pytest.raises(ControllerConfigError, match="unknown parameter"):
        config_from_parameters({"front.Vx": [1.0]})
    assert config_from_parameters({"wheel": "front"}, ignore_unknown=True)


def test_override_at_load_is_checked():
    with pytest.raises(ControllerConfigError, match=r"rear.V\[0\] = -1.0 must be in"):
        load_controller_config("gs_sosm", overrides={"rear.V": [-1.0, 1.0, 1.0, 1.0]})


def test_a_node_refuses_the_old_names_with_the_new_one():
    from moto_brake_control.config import old_name_refusal
    assert old_name_refusal("front", ["V", "speed_bands", "wheel"]) == ""
    assert old_name_refusal("front", ["front.V"]) == (
        "parameter front.V: a controller node has its own wheel's parameters only, by their "
        "short names: V on this node")
    assert old_name_refusal("front", ["rear.outer.G11"]).endswith(
        "outer.G11 on the rear wheel's node (slip_controller_rear)")
