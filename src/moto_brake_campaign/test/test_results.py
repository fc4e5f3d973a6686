"""Parquet results: round trip, resume after a kill, failed and timed-out cases."""
from __future__ import annotations

import math

import pyarrow.parquet as pq
import pytest
from campaign_specs import SHORT
from moto_brake_campaign.case import base_row, run_case
from moto_brake_campaign.cases import generate
from moto_brake_campaign.report import summarise
from moto_brake_campaign.results import (
    ResultStore,
    comparable_rows,
    read_results,
    schema,
    to_table,
)
from moto_brake_campaign.runner import run_campaign
from moto_brake_campaign.spec import load_spec
from moto_brake_sim.errors import ConfigError


def _rows(table):
    return comparable_rows(table)


def test_parquet_round_trip_through_pyarrow(write_spec, tmp_path):
    spec = load_spec(write_spec(SHORT))
    cases = generate(spec)
    rows = [run_case(c) for c in cases[:3]]
    rows[1]["distance_ratio"] = math.inf           # a run that went over
    rows[2] = {**rows[2], "status": "failed", "message": "ModelError: boom"}
    store = ResultStore(tmp_path / "out", spec, len(cases), batch=2)
    for r in rows:
        store.add(r)
    store.close()
    parts = sorted((tmp_path / "out" / "parts").glob("part-*.parquet"))
    assert len(parts) == 2                         # batch of 2, then the rest at close
    table = read_results(tmp_path / "out")
    assert table.schema.equals(schema(spec))
    assert pq.read_table(parts[0]).schema.equals(schema(spec))
    back = table.to_pylist()
    assert [r["case_id"] for r in back] == [0, 1, 2]
    assert back[1]["distance_ratio"] == math.inf
    assert back[2]["message"] == "ModelError: boom"
    for got, want in zip(back, rows):
        for key, value in want.items():
            if isinstance(value, float) and math.isnan(value):
                assert math.isnan(got[key]), key
            else:
                assert got[key] == value, key
    assert back[0]["road"] == "dry_asphalt" and back[2]["road"] == "dry_asphalt>wet_asphalt@27.5m/s"


class Killed(BaseException):
    """Stands for SIGKILL / Ctrl-C in the middle of a campaign."""


def test_resume_skips_stored_cases_and_loses_only_those_in_flight(write_spec, tmp_path):
    spec = load_spec(write_spec(SHORT))
    calls = []

    def dies_after_five(case):
        if len(calls) == 5:
            raise Killed
        calls.append(case.case_id)
        return run_case(case)

    with pytest.raises(Killed):
        run_campaign(spec, tmp_path / "out", serial=True, progress=False, batch=100,
                     run=dies_after_five)
    # nothing was folded into a part yet: the five rows are in the journal
    assert read_results(tmp_path / "out").column("case_id").to_pylist() == [0, 1, 2, 3, 4]
    ran = []
    res = run_campaign(spec, tmp_path / "out", serial=True, progress=False,
                       run=lambda c: ran.append(c.case_id) or run_case(c))
    assert ran == list(range(5, 12)) and res.skipped == 5 and res.ran == 7
    again = run_campaign(spec, tmp_path / "out", serial=True, progress=False)
    assert again.ran == 0
    resumed = read_results(tmp_path / "out")
    run_campaign(spec, tmp_path / "fresh", serial=True, progress=False)
    assert _rows(resumed) == _rows(read_results(tmp_path / "fresh"))


@pytest.mark.parametrize("in_part", [False, True], ids=["journal", "part"])
def test_resume_retries_the_failed_and_timed_out_cases_only(write_spec, tmp_path, in_part):
    spec = load_spec(write_spec(SHORT))
    cases = generate(spec)
    truth = [run_case(c) for c in cases]
    stale = list(truth)
    stale[3] = {**base_row(cases[3]), "message": "ModelError: boom"}
    stale[5] = {**base_row(cases[5]), "status": "timed-out", "message": "over timeout_s"}
    store = ResultStore(tmp_path / "out", spec, len(cases), batch=100)
    for row in stale:
        store.add(row)
    if in_part:
        store.close()                     # the earlier run ended: rows folded into a part
    else:
        store._journal.close()            # killed: the rows are in the journal only
    before = summarise(read_results(tmp_path / "out"))["controllers"]
    assert sum(c["failed"] for c in before.values()) == 2
    ran = []
    res = run_campaign(spec, tmp_path / "out", serial=True, progress=False,
                       run=lambda c: ran.append(c.case_id) or run_case(c))
    assert ran == [3, 5]
    assert (res.skipped, res.ran, res.retried, res.statuses) == (10, 2, 2, {"ok": 2})
    table = read_results(tmp_path / "out")
    assert table.column("case_id").to_pylist() == list(range(12))   # each case once
    assert _rows(table) == _rows(to_table(truth, schema(spec)))
    summary = summarise(table)
    assert summary["status"] == {"ok": 12} and summary["failed_cases"] == []
    assert all(c["failed"] == 0 and c["timed_out"] == 0 for c in summary["controllers"].values())
    assert run_campaign(spec, tmp_path / "out", serial=True, progress=False).ran == 0


def test_torn_journal_line_is_the_case_in_flight(write_spec, tmp_path):
    spec = load_spec(write_spec(SHORT))
    store = ResultStore(tmp_path / "out", spec, 12)
    store.add(run_case(generate(spec)[0]))
    store._journal.write('{"case_id": 1, "status": "o')   # killed mid-write
    store._journal.flush()
    assert read_results(tmp_path / "out").column("case_id").to_pylist() == [0]


def test_other_spec_into_the_same_directory_is_refused(write_spec, tmp_path):
    ResultStore(tmp_path / "out", load_spec(write_spec(SHORT)), 12).close()
    other = load_spec(write_spec(SHORT.replace("0.1]", "0.2]"), "other.yaml"))
    with pytest.raises(ConfigError, match="another spec"):
        run_campaign(other, tmp_path / "out", serial=True, progress=False)


FAILING = """
    name: failing
    base: emergency_dry_asphalt
    scenario: {t_max: 0.2}
    sampling: {method: grid}
    factors:
      controller: [gs_sosm]
      scenario.dt: [0.001, 0.0005]
      scenario.physics_dt: [0.0001, 0.0002]
"""


def test_a_case_that_raises_is_a_failed_row_and_the_campaign_goes_on(write_spec, tmp_path):
    # each value works alone (the spec is accepted); 0.5 ms / 0.2 ms does not
    spec = load_spec(write_spec(FAILING))
    res = run_campaign(spec, tmp_path / "out", serial=True, progress=False)
    assert res.statuses == {"ok": 3, "failed": 1}
    rows = read_results(tmp_path / "out").to_pylist()
    bad = [r for r in rows if r["status"] == "failed"]
    assert [(r["scenario.dt"], r["scenario.physics_dt"]) for r in bad] == [(0.0005, 0.0002)]
    assert bad[0]["message"].startswith("ConfigError:") and "physics_dt" in bad[0]["message"]
    assert bad[0]["distance_ratio"] is None and "\n" not in bad[0]["message"]


def test_a_case_over_its_wall_time_is_timed_out(write_spec):
    spec = load_spec(write_spec("""
        name: slow
        base: emergency_ice
        scenario: {t_max: 60.0}
        timeout_s: 0.05
        factors:
          controller: [gs_sosm]
    """))
    row = run_case(generate(spec)[0])
    assert row["status"] == "timed-out" and "timeout_s" in row["message"]
    assert row["wall_time_s"] < 30.0   # interrupted, not run to the end (~1 min simulated)
