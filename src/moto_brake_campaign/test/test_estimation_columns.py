"""The estimators' figures of a campaign: per case against ground truth, per controller
in the report, and a report of results stored before those columns existed."""
from __future__ import annotations

import math

import pyarrow.parquet as pq
import pytest
from moto_brake_campaign.case import build
from moto_brake_campaign.cases import generate
from moto_brake_campaign.report import (
    estimation_summary,
    format_summary,
    summarise,
    summary_table,
)
from moto_brake_campaign.results import read_results
from moto_brake_campaign.runner import run_campaign
from moto_brake_campaign.spec import load_spec
from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.estimation_metrics import (
    GROUND_TRUTH_TYPES,
    jump_delays,
    jump_false_alarms,
    recorded_jump_delays,
    speed_error_rms,
)

# an emergency stop on one road (abs) and a dry-to-wet asphalt jump at 25 m/s (abs,
# fs_sosm) from 130 km/h, estimated speed as in the suite; 1.6 s is past the jump and
# both wheels' detections
JUMPS = """
    name: jumps
    base: emergency_dry_asphalt
    scenario: {t_max: 1.6, v0: 36.1111}
    sampling: {method: grid}
    blocks:
      - name: road
        factors: {controller: [abs], road: [dry_asphalt]}
      - name: jump
        factors:
          controller: [abs, fs_sosm]
          road: [{jump: [dry_asphalt, wet_asphalt], at_v: 25.0}]
"""


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("jumps")
    (tmp / "spec.yaml").write_text(JUMPS)
    spec = load_spec(tmp / "spec.yaml")
    out = tmp / "out"
    assert run_campaign(spec, out, serial=True, progress=False).statuses == {"ok": 3}
    return spec, out


def _direct(case):
    """The case run again offline, its figures computed directly (same seed, same floats)."""
    scenario, cfg, vehicle = build(case.spec, case.values, case.block_spec, case.sensor_seed)
    rec = run_offline(scenario, cfg, vehicle=vehicle)
    return (rec, vehicle, jump_delays(rec, rec.road_profile, vehicle), speed_error_rms(rec),
            jump_false_alarms(rec, rec.road_profile, vehicle))


def test_case_rows_hold_the_figures_of_the_run_against_ground_truth(campaign):
    spec, out = campaign
    rows = read_results(out).to_pylist()
    detected: list = []
    for case, row in zip(generate(spec), rows):
        rec, vehicle, delays, rms, alarms = _direct(case)
        # every controller runs on the estimated speed in these campaigns
        assert rms is not None and 0.0 < rms < 0.02
        assert row["speed_error_rms"] == rms
        for wheel in ("front", "rear"):
            assert row[f"jump_false_alarms_{wheel}"] == alarms[wheel]
            got = row[f"jump_delay_{wheel}_s"]
            offset = vehicle.l_f if wheel == "front" else -vehicle.l_r
            if not any(rec.road_profile.index_at(x + offset) for x in rec.x):
                assert math.isnan(got)                  # no road change: no delay
            elif delays[wheel] is None:
                assert got == math.inf                  # changed, never declared
            else:
                assert got == delays[wheel]
        if case.block == "jump":
            # the simulator placed the speed-triggered jump; the record's mu_peak column
            # puts the front's road change at the same sample
            assert len(rec.road_profile.segments) == 2 and not math.isnan(got)
            assert recorded_jump_delays(rec, vehicle.wheelbase)["front"] == delays["front"]
            detected += [d for d in delays.values() if d is not None]
    assert detected and all(0.0 <= d < 0.1 for d in detected)


def test_summary_has_the_estimators_figures_per_controller(campaign):
    spec, out = campaign
    summary = summarise(read_results(out), "jumps")
    direct = {c.case_id: _direct(c) for c in generate(spec)}
    for ctl, ids in (("abs", (0, 1)), ("fs_sosm", (2,))):
        c = summary["controllers"][ctl]
        assert c["speed_error_rms_max"] == max(direct[i][3] for i in ids)
        assert c["figures_missing_runs"] == 0
        for wheel in ("front", "rear"):
            delays = [direct[i][2][wheel] for i in ids if i != 0]
            assert c[f"jump_changes_{wheel}"] == 1
            assert c[f"jumps_missed_{wheel}"] == sum(d is None for d in delays)
            found = [d for d in delays if d is not None]
            want = max(found) if found else None
            assert (math.isnan(c[f"jump_delay_{wheel}_max_s"]) if want is None
                    else c[f"jump_delay_{wheel}_max_s"] == want)
            assert c[f"jump_false_alarms_{wheel}"] == sum(direct[i][4][wheel] for i in ids)
    head, _, *lines = summary_table(summary)
    assert "v_hat RMS max [%]" in head and "jump delay max [ms]" in head
    assert "jumps missed" in head and head.endswith("| false alarms |")
    abs_cells = [x.strip() for x in lines[0].split("|")[1:-1]]
    assert abs_cells[0] == "abs"
    c = summary["controllers"]["abs"]
    assert abs_cells[-4] == f"{100 * c['speed_error_rms_max']:.2f}"
    if c["jumps_missed_front"] == 0:
        assert abs_cells[-3].startswith(f"F {1e3 * c['jump_delay_front_max_s']:.0f}, R ")
    assert abs_cells[-2] == f"F {c['jumps_missed_front']}/1, R {c['jumps_missed_rear']}/1"
    assert abs_cells[-1] == (f"F {c['jump_false_alarms_front']}, "
                             f"R {c['jump_false_alarms_rear']}")


def test_missed_jumps_are_counted_and_no_change_is_not_a_jump():
    rows = [{"speed_error_rms": 0.004, "jump_delay_front_s": math.nan,
             "jump_delay_rear_s": math.nan, "jump_false_alarms_front": 0,
             "jump_false_alarms_rear": 1},
            {"speed_error_rms": 0.006, "jump_delay_front_s": 0.03,
             "jump_delay_rear_s": math.inf, "jump_false_alarms_front": 0,
             "jump_false_alarms_rear": 1},
            {"speed_error_rms": 0.005, "jump_delay_front_s": 0.05,
             "jump_delay_rear_s": 0.02, "jump_false_alarms_front": 0,
             "jump_false_alarms_rear": 0}]
    s = estimation_summary(rows)
    assert s == {"speed_error_rms_max": 0.006, "figures_missing_runs": 0,
                 "jump_changes_front": 2, "jumps_missed_front": 0,
                 "jump_delay_front_max_s": 0.05, "jump_false_alarms_front": 0,
                 "jump_changes_rear": 2, "jumps_missed_rear": 1,
                 "jump_delay_rear_max_s": 0.02, "jump_false_alarms_rear": 2}
    # rows stored before the false-alarm figure: the other figures as they are, that
    # one unknown (and its table column left out)
    old = [{k: v for k, v in r.items() if not k.startswith("jump_false")} for r in rows]
    s_old = estimation_summary(old)
    assert s_old["jump_false_alarms_front"] is None and s_old["figures_missing_runs"] == 0
    assert s_old["jumps_missed_rear"] == 1
    head = summary_table({"controllers": {"abs": {**s_old, **dict.fromkeys(
        ("runs", "failed", "distance_ratio_median", "distance_ratio_p95",
         "distance_ratio_max", "lock_runs", "lift_runs", "pitch_over_runs",
         "rmse_median"), 0)}}})[0]
    assert head.endswith("| jumps missed |")


def test_results_stored_before_the_columns_are_reported_as_missing(campaign, tmp_path):
    import shutil
    _, out = campaign
    old = tmp_path / "old"
    shutil.copytree(out, old)
    for part in (old / "parts").glob("part-*.parquet"):
        table = pq.read_table(part)
        pq.write_table(table.drop_columns(list(GROUND_TRUTH_TYPES)), part)
    summary = summarise(read_results(old), "jumps")
    assert summary["controllers"]["abs"]["figures_missing_runs"] == 2
    assert math.isnan(summary["controllers"]["abs"]["speed_error_rms_max"])
    text = format_summary(summary)
    assert "3 ok runs were stored without the speed-estimate and jump-delay figures" in text
    assert "| abs | 2 | 0 |" in text
