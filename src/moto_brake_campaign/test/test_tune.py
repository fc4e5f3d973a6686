"""`moto-brake tune`: an optuna search on the campaign engine writes a loadable controller
file and a report whose figures are the trial campaigns' own."""
from __future__ import annotations

import json

import pytest

from moto_brake_campaign.results import read_results
from moto_brake_campaign.tune import (Term, load_tune_spec, own_values, score,
                                      score_campaigns, statistic, tune)
from moto_brake_control.config import load_controller_config
from moto_brake_sim.errors import ConfigError

CAMPAIGN = """
name: tiny
base: emergency_wet_asphalt
scenario: {t_max: 6.0, speed_source: measured}
sampling: {method: grid}
factors:
  controller: [pi]
  road: [wet_asphalt, wet_cobblestone]   # the PI lifts the rear on dry asphalt (infeasible)
  v0_kmh: [40]
  setpoint: [peak]
"""


def _spec(tmp_path, trials=2, params="  pi.kp: [0.5, 4.0]\n  pi.ki: {range: [20.0, 120.0], log: true}\n"):
    (tmp_path / "tiny.yaml").write_text(CAMPAIGN)
    p = tmp_path / "tune.yaml"
    p.write_text(f"name: t\ncampaign: tiny.yaml\ncontroller: pi\ntrials: {trials}\nseed: 3\n"
                 f"parameters:\n{params}objective: {{distance_ratio: 1.0, J_s: 0.5}}\n")
    return p


def test_tune_writes_best_config_and_report(tmp_path):
    spec = load_tune_spec(_spec(tmp_path))
    report = tune(spec, tmp_path / "out", serial=True)
    assert len(report["trials"]) == 2
    best = report["best"]
    assert best is not None
    cfg = load_controller_config(tmp_path / "out" / "best.yaml")
    assert cfg.controller == "pi"
    assert cfg.baseline.kp == pytest.approx(best["parameters"]["pi.kp"])
    # the score is the trial campaign's own figures
    rows = read_results(tmp_path / "out" / "trials" / f"{best['trial']:03d}").to_pylist()
    assert len(rows) == 2
    assert score_campaigns({"campaign": rows}, spec.terms)[0] == pytest.approx(best["objective"])
    assert score(rows, {"distance_ratio": 1.0, "J_s": 0.5})[0] == pytest.approx(best["objective"])
    on_disk = json.loads((tmp_path / "out" / "report.json").read_text())
    assert on_disk["best"]["trial"] == best["trial"]


def test_a_run_with_the_rear_lifted_is_a_constraint():
    row = {"status": "ok", "valid_stop": True, "distance_ratio": 1.0, "rmse_front": 0.01,
           "lock_events": 0, "pitch_over": False, "rear_lift_time_s": 0.0}
    lifted = dict(row, rear_lift_time_s=0.06)
    brief = dict(row, rear_lift_time_s=0.04)      # <= LIFT_RUN_MIN_S: not counted
    assert score([row, brief], {"distance_ratio": 1.0, "J_s": 0.0})[1]["lift_runs"] == 0
    assert score([row, lifted], {"distance_ratio": 1.0, "J_s": 0.0})[1]["lift_runs"] == 1


def test_bad_tune_spec_names_the_field(tmp_path):
    with pytest.raises(ConfigError, match="pi.kq"):
        load_tune_spec(_spec(tmp_path, params="  pi.kq: [0.5, 4.0]\n"))
    with pytest.raises(ConfigError, match="lo < hi"):
        load_tune_spec(_spec(tmp_path, params="  pi.kp: [4.0, 0.5]\n"))


def _row(ratio, js=0.01, **kw):
    return {"status": "ok", "valid_stop": True, "distance_ratio": ratio, "rmse_front": js,
            "lock_events": 0, "pitch_over": False, "rear_lift_time_s": 0.0, **kw}


def test_objective_terms_over_several_campaigns():
    suite = [_row(1.0, 0.02), _row(1.2, 0.04), _row(1.1, 0.03),
             _row(9.0, status="timeout")]            # not a valid run: not in the figures
    rob = [_row(1.0 + 0.01 * i) for i in range(100)]   # 1.00 ... 1.99
    assert statistic(suite, "distance_ratio", "max") == pytest.approx(1.2)
    assert statistic(suite, "distance_ratio", "mean") == pytest.approx(1.1)
    assert statistic(suite, "J_s", "median") == pytest.approx(0.03)
    # empirical quantile without interpolation: the 95th of 100 sorted values
    assert statistic(rob, "distance_ratio", "p95") == pytest.approx(1.94)
    terms = (Term("suite", "distance_ratio", "max", 1.0),
             Term("robustness", "distance_ratio", "p95", 2.0),
             Term("suite", "J_s", "median", 0.0))
    value, figures = score_campaigns({"suite": suite, "robustness": rob}, terms)
    assert value == pytest.approx(1.2 + 2.0 * 1.94)
    assert figures["suite.J_s_median"] == pytest.approx(0.03)   # reported, weight 0
    # a weighted figure without a valid run makes the trial's objective infinite
    assert score_campaigns({"suite": [], "robustness": rob}, terms)[0] == float("inf")


MULTI = """name: m
campaigns:
  a: tiny.yaml
  b: {{spec: tiny.yaml, allow: {{lock_runs: 1}}}}
controller: pi
trials: 1
parameters:
  pi.kp: [0.5, 4.0]
objective:
{objective}
"""


def _multi(tmp_path, objective="  - {campaign: a, metric: distance_ratio, stat: max}\n", **kw):
    (tmp_path / "tiny.yaml").write_text(CAMPAIGN)
    p = tmp_path / "multi.yaml"
    p.write_text(MULTI.format(objective=objective.rstrip("\n")))
    return p


def test_multi_campaign_spec_parses(tmp_path):
    spec = load_tune_spec(_multi(tmp_path))
    assert [c.name for c in spec.campaigns] == ["a", "b"]
    assert spec.campaigns[1].allow == {"lock_runs": 1}
    assert spec.terms == (Term("a", "distance_ratio", "max", 1.0),)


@pytest.mark.parametrize("objective, field", [
    ("  - {campaign: c, metric: distance_ratio, stat: max}", "objective[0].campaign"),
    ("  - {campaign: a, metric: speed, stat: max}", "objective[0].metric"),
    ("  - {campaign: a, metric: J_s, stat: p99}", "objective[0].stat"),
    ("  - {campaign: a, metric: J_s, stat: max, weight: -1}", "objective[0].weight"),
    ("  {distance_ratio: 1.0}", "objective"),
])
def test_bad_objective_names_the_field(tmp_path, objective, field):
    with pytest.raises(ConfigError, match=field.replace("[", r"\[").replace("]", r"\]")):
        load_tune_spec(_multi(tmp_path, objective))


def test_indexed_parameters_address_one_region(tmp_path):
    """``front.V[1]`` sets one entry of the per-region list of the controller's file; an
    index beyond the list or a scalar parameter is refused naming the parameter."""
    from moto_brake_campaign.tune import controller_file
    from moto_brake_control.config import load_controller_config
    (tmp_path / "tiny.yaml").write_text(CAMPAIGN)

    def spec_with(params):
        p = tmp_path / "fs.yaml"
        p.write_text(f"campaign: tiny.yaml\ncontroller: fs_sosm\nparameters:\n{params}")
        return load_tune_spec(p)
    spec = spec_with("  front.V[1]: [500.0, 5000.0]\n")
    own = load_controller_config("fs_sosm")
    (tmp_path / "t.yaml").write_text(controller_file(spec, {"front.V[1]": 4321.0}))
    cfg = load_controller_config(tmp_path / "t.yaml")
    assert cfg.front.V[1] == 4321.0
    assert list(cfg.front.V[:1]) + list(cfg.front.V[2:]) == \
        list(own.front.V[:1]) + list(own.front.V[2:])
    assert own_values(spec) == {"front.V[1]": own.front.V[1]}
    # a parameter the file leaves out scores at its default (fs_sosm.yaml has no
    # handback_time)
    spec = spec_with("  front.V[1]: [500.0, 5000.0]\n  handback_time: [0.01, 1.0]\n")
    assert own_values(spec) == {"front.V[1]": own.front.V[1],
                                "handback_time": own.handback_time}
    with pytest.raises(ConfigError, match=r"front.V\[9\]"):
        spec_with("  front.V[9]: [500.0, 5000.0]\n")
    with pytest.raises(ConfigError, match=r"dt\[0\]"):
        spec_with("  dt[0]: [0.001, 0.002]\n")
    # a value a field's rule refuses (V > 0) is a refused trial file, not a silent one
    # (gains the design inequalities do not certify run: docs/control.md)
    with pytest.raises(ConfigError, match="parameters"):
        controller_file(spec, {"front.V[1]": -1.0})


def test_campaign_and_campaigns_are_exclusive(tmp_path):
    p = _multi(tmp_path)
    p.write_text("campaign: tiny.yaml\n" + p.read_text())
    with pytest.raises(ConfigError, match="campaigns"):
        load_tune_spec(p)


def test_a_tune_over_two_campaigns_scores_each_and_starts_from_the_file(tmp_path):
    """One serial trial over two campaigns: each campaign's results in its own directory,
    the objective is the terms of those results, trial 0 carries the file's own kp."""
    from moto_brake_control.config import load_controller_config as load
    spec = load_tune_spec(_multi(tmp_path, "  - {campaign: a, metric: distance_ratio, "
                                 "stat: max}\n  - {campaign: b, metric: J_s, stat: median, "
                                 "weight: 0.5}\n"))
    report = tune(spec, tmp_path / "out", serial=True)
    (t,) = report["trials"]
    assert t["parameters"] == own_values(spec) == {"pi.kp": load("pi").baseline.kp}
    rows = {c: read_results(tmp_path / "out" / "trials" / "000" / c).to_pylist()
            for c in ("a", "b")}
    assert score_campaigns(rows, spec.terms)[0] == pytest.approx(t["objective"])
    assert t["figures"]["a.distance_ratio_max"] == pytest.approx(
        max(r["distance_ratio"] for r in rows["a"]))
    assert set(t["counts"]) == {"a", "b"}
