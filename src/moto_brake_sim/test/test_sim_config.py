"""Parameters and scenarios: defaults load, bad files give one clear ConfigError."""
import math
import textwrap

import pytest

from moto_brake_sim.errors import ConfigError
from moto_brake_sim.params import RoadProfile, VehicleParams, load_roads, load_vehicle
from moto_brake_sim.paths import config_dir
from moto_brake_sim.scenario import list_scenarios, load_scenario


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_default_vehicle_is_cossalter_table_7_2(vehicle):
    assert (vehicle.mass, vehicle.wheelbase, vehicle.l_r, vehicle.l_f, vehicle.h) == \
        (270.0, 1.448, 0.688, 0.760, 0.640)
    assert (vehicle.J_f, vehicle.J_r, vehicle.r_f, vehicle.r_r) == (0.6, 0.8, 0.294, 0.299)
    assert vehicle.actuator_bandwidth_hz == 10.0
    assert vehicle.W_f + vehicle.W_r == pytest.approx(vehicle.mass * vehicle.g, rel=1e-12)
    # the front brake can lock the front wheel even with the rear lifted
    assert vehicle.T_max_f > vehicle.r_f * vehicle.mass * vehicle.g * 1.17


def test_vehicle_is_immutable(vehicle):
    with pytest.raises(AttributeError):  # dataclasses.FrozenInstanceError
        vehicle.mass = 1.0


@pytest.mark.parametrize("name,slip,mu", [
    ("dry_asphalt", 0.170, 1.170), ("wet_asphalt", 0.131, 0.801),
    ("dry_cobblestone", 0.400, 1.000), ("wet_cobblestone", 0.140, 0.380),
    ("snow", 0.060, 0.190)])
def test_road_peaks_match_design_table(roads, name, slip, mu):
    r = roads[name]
    assert r.peak_slip == pytest.approx(slip, abs=6e-4)
    assert r.peak_mu == pytest.approx(mu, abs=6e-4)
    assert r.dmu(r.peak_slip) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("name", ["dry_asphalt", "dry_cobblestone", "snow"])
def test_share_band_brackets_the_peak_where_mu_is_that_share(roads, name):
    r = roads[name]
    rising, falling = r.share_band(0.97)
    assert rising < r.peak_slip < falling
    for edge in (rising, falling):
        assert r.mu(edge) == pytest.approx(0.97 * r.peak_mu, abs=1e-12)
    assert r.share_band(1.0) == pytest.approx((r.peak_slip, r.peak_slip), abs=1e-6)


def test_ice_has_no_peak_and_mu_is_odd(roads):
    ice = roads["ice"]
    assert ice.peak_slip == 1.0 and ice.peak_mu == pytest.approx(0.05, abs=1e-6)
    dry = roads["dry_asphalt"]
    for s in (0.01, 0.1, 0.5):
        assert dry.mu(-s) == -dry.mu(s)
        num = (dry.mu(s + 1e-7) - dry.mu(s - 1e-7)) / 2e-7
        assert dry.dmu(s) == pytest.approx(num, rel=1e-6)


def test_config_dir_env_override(tmp_path, monkeypatch):
    assert (config_dir() / "vehicle.yaml").is_file()
    monkeypatch.setenv("MOTO_BRAKE_CONFIG_DIR", str(tmp_path))
    with pytest.raises(ConfigError, match="MOTO_BRAKE_CONFIG_DIR"):
        config_dir()
    (tmp_path / "vehicle.yaml").write_text("chassis: {mass: 200.0}\n")
    assert config_dir() == tmp_path
    assert load_vehicle().mass == 200.0


@pytest.mark.parametrize("text,field,rule", [
    ("chassis: {mass: -270.0}\n", "chassis.mass", "positive"),
    ("chassis: {l_f: 0.8}\n", "chassis.wheelbase", "l_f + l_r"),
    ("chassis: {mas: 270.0}\n", "chassis.mas", "unknown key"),
    ("wheels: {J_f: heavy}\n", "wheels.J_f", "must be a number"),
    ("brakes: {actuator_bandwidth_hz: .nan}\n", "brakes.actuator_bandwidth_hz", "finite"),
    ("tyres: {sigma_f: 5.0}\n", "tyres.sigma_f", "within"),
    ("chassis: {mass: true}\n", "chassis.mass", "must be a number"),
    ("engine: {power: 100}\n", "engine", "unknown key"),
])
def test_bad_vehicle_values_are_refused_naming_field(tmp_path, text, field, rule):
    p = write(tmp_path, "vehicle.yaml", text)
    with pytest.raises(ConfigError) as err:
        load_vehicle(p)
    msg = str(err.value)
    assert str(p) in msg and field in msg and rule in msg
    assert err.value.field == field
    assert isinstance(err.value, ValueError)


def test_malformed_yaml_is_one_clear_error(tmp_path):
    p = write(tmp_path, "vehicle.yaml", "chassis: {mass: 270\n  wheels: [\n")
    with pytest.raises(ConfigError, match="malformed YAML at line"):
        load_vehicle(p)
    p = write(tmp_path, "dup.yaml", "chassis:\n  mass: 270\n  mass: 280\n")
    with pytest.raises(ConfigError, match="duplicate key 'mass'"):
        load_vehicle(p)
    with pytest.raises(ConfigError, match="cannot read"):
        load_vehicle(tmp_path / "missing.yaml")


def test_direct_construction_is_validated():
    with pytest.raises(ConfigError, match="l_f"):
        VehicleParams(l_f=1.0)
    with pytest.raises(ConfigError, match="chassis.mass"):
        VehicleParams(mass=0.0)


def test_bad_roads_are_refused(tmp_path):
    p = write(tmp_path, "roads.yaml", "roads:\n  mud: {theta1: -1.0, theta2: 5.0, theta3: 0.1}\n")
    with pytest.raises(ConfigError, match=r"roads.mud.theta1 = -1.0: must be positive"):
        load_roads(p)
    p = write(tmp_path, "roads.yaml", "roads:\n  mud: {theta1: 1.0, theta2: 5.0}\n")
    with pytest.raises(ConfigError, match="roads.mud.theta3.*required"):
        load_roads(p)
    p = write(tmp_path, "roads.yaml", "roads:\n  mud: {theta1: 1.0, theta2: 5.0, theta3: 0.1, "
                                      "theta4: 2}\n")
    with pytest.raises(ConfigError, match="roads.mud.theta4.*unknown key"):
        load_roads(p)


def test_road_profile_segments(roads):
    prof = RoadProfile(((0.0, roads["dry_asphalt"]), (40.0, roads["wet_asphalt"])))
    assert prof.road_at(39.999).name == "dry_asphalt"
    assert prof.road_at(40.0).name == "wet_asphalt"
    with pytest.raises(ConfigError, match="strictly increasing"):
        RoadProfile(((0.0, roads["dry_asphalt"]), (0.0, roads["wet_asphalt"])))


def test_all_shipped_scenarios_load():
    names = list_scenarios()
    for expected in ["paper_steps", "jump_dry_to_wet", "jump_wet_to_dry", "open_loop_test"] + [
            f"emergency_{r}" for r in ("dry_asphalt", "wet_asphalt", "dry_cobblestone",
                                       "wet_cobblestone", "snow", "ice")]:
        assert expected in names
    for n in names:
        s = load_scenario(n)
        assert s.name == n and s.v0 > 0 and math.isfinite(s.setpoint_f(0.0))


def test_paper_steps_staircase():
    s = load_scenario("paper_steps")
    assert s.v0 > 25.0 and s.road_profile.names == ("dry_asphalt",)
    levels = [s.setpoint_f(t) for t in (0.0, 0.49, 0.5, 1.1, 1.7, 2.3, 5.0)]
    assert levels == [0.0, 0.0, 0.05, 0.10, 0.15, 0.20, 0.20]
    assert s.setpoint_r(1.2) == 0.10


def test_emergency_setpoint_is_peak_slip(roads):
    s = load_scenario("emergency_wet_asphalt")
    assert s.setpoint_f(1.0) == roads["wet_asphalt"].peak_slip
    assert s.v0 == pytest.approx(100 / 3.6, rel=1e-5)


@pytest.mark.parametrize("extra,field,rule", [
    ("road: mud\n", "road", "unknown road"),
    ("road: [{from_x: 0.0, road: dry_asphalt}, {from_x: 5.0, road: lava}]\n",
     "road[1].road", "unknown road"),
    ("road: dry_asphalt\nt_maxx: 3\n", "t_maxx", "unknown key"),
    ("road: dry_asphalt\ndt: 0.00105\n", "dt", "whole multiple"),
    ("road: dry_asphalt\nsensors: {noise: {w_f: -1}}\n", "sensors.noise.w_f", "non-negative"),
    ("road: dry_asphalt\nload_transfer: dynamic\n", "load_transfer", "must be one of"),
])
def test_bad_scenarios_are_refused(tmp_path, extra, field, rule):
    p = write(tmp_path, "s.yaml", "v0: 20.0\nsetpoint: 0.1\n" + extra)
    with pytest.raises(ConfigError) as err:
        load_scenario(p)
    assert field in str(err.value) and rule in str(err.value) and str(p) in str(err.value)


def test_unknown_scenario_name_lists_known():
    with pytest.raises(ConfigError, match="paper_steps"):
        load_scenario("no_such_scenario")


def test_setpoint_slip_is_the_peak_or_the_plateau_of_a_curve_without_one():
    """Set-point ``peak``: the peak slip ln(t1 t2 / t3) / t2 where the curve has one; on ice
    (theta3 = 0: mu = t1 (1 - exp(-t2 slip)) never falls) where mu reaches 99 % of t1,
    i.e. slip = ln(100) / t2."""
    import math

    from moto_brake_sim.params import load_roads
    roads = load_roads()
    dry = roads["dry_asphalt"]
    assert dry.setpoint_slip == dry.peak_slip == math.log(dry.theta1 * dry.theta2 / dry.theta3) / dry.theta2
    ice = roads["ice"]
    assert ice.peak_slip == 1.0
    assert math.isclose(ice.setpoint_slip, math.log(100.0) / ice.theta2, rel_tol=1e-9)
