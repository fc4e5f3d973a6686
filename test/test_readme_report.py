"""The README's generated blocks: `scripts/readme_report.py` rewrites exactly them, and the
suite block's notes are what the report derives from the block's own table."""
import importlib.util
import json
import math
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("readme_report", ROOT / "scripts" / "readme_report.py")
readme_report = importlib.util.module_from_spec(spec)
spec.loader.exec_module(readme_report)

KEYS = ("runs", "failed", "distance_ratio_median", "distance_ratio_p95", "distance_ratio_max",
        "lock_runs", "lift_runs", "pitch_over_runs", "rmse_median")


def block(text, name):
    begin = f"<!-- generated: {name} -->\n"
    return text[text.index(begin) + len(begin):text.index(readme_report.END, text.index(begin))]


def test_the_demo_block_is_rewritten_and_nothing_else(tmp_path):
    pytest.importorskip("moto_brake_eval")
    from moto_brake_control.config import load_controller_config
    from moto_brake_eval.closed_loop import run_offline
    from moto_brake_eval.metrics import evaluate

    readme = tmp_path / "README.md"
    original = (ROOT / "README.md").read_text()
    readme.write_text(original)
    row = {**evaluate(run_offline("paper_steps", load_controller_config("fs_sosm"), t_max=0.05)),
           "run": "fs_sosm"}
    report = tmp_path / "report.json"     # as `moto-brake demo` writes it
    report.write_text(json.dumps({"runs": [row]}, default=float))
    assert readme_report.main(["--demo", str(report), "--readme", str(readme)]) == 0
    text = readme.read_text()
    assert "fs_sosm" in block(text, "demo") and "gs_sosm" not in block(text, "demo")
    before, after = original.split("<!-- generated: demo -->")
    assert text.startswith(before) and text.endswith(after[after.index(readme_report.END):])


def test_a_missing_block_is_one_line(tmp_path):
    with pytest.raises(SystemExit, match="has no block '<!-- generated: demo -->'"):
        readme_report.replace_block("no blocks here", "demo", "x")


def _estimation_cells(rms: str, delay: str, missed: str, alarms: str | None = None) -> dict:
    """The summary's estimator figures back from their cells: "0.51", "F 239, R 584",
    "F 0/12, R 1/12", and where the table has it "F 0, R 2" ("-": none)."""
    out = {"speed_error_rms_max": None if rms == "-" else float(rms) / 100.0}
    if alarms is not None:
        counts = [None, None] if alarms == "-" else [int(a.split()[1]) for a in alarms.split(", ")]
        for wheel, n in zip(("front", "rear"), counts):
            out[f"jump_false_alarms_{wheel}"] = n
    if missed != "-":
        for wheel, d, m in zip(("front", "rear"), delay.split(", "), missed.split(", ")):
            ms = d.split()[1]
            out[f"jump_delay_{wheel}_max_s"] = None if ms == "-" else float(ms) / 1e3
            gone, changes = m.split()[1].split("/")
            out[f"jumps_missed_{wheel}"], out[f"jump_changes_{wheel}"] = int(gone), int(changes)
    return out


def test_the_suite_notes_follow_from_the_suite_table():
    pytest.importorskip("moto_brake_campaign")
    from moto_brake_campaign.report import baseline_notes, summary_table

    body = block((ROOT / "README.md").read_text(), "campaign suite")
    rows = [line for line in body.splitlines() if line.startswith("| ")][1:]
    controllers = {}
    for line in rows:
        cells = [c.strip() for c in line.strip("|").split("|")]
        controllers[cells[0]] = {k: (math.inf if c == "inf" else float(c) if "." in c else int(c))
                                 for k, c in zip(KEYS, cells[1:])}
        controllers[cells[0]].update(_estimation_cells(*cells[len(KEYS) + 1:]))
    summary = {"controllers": controllers}
    assert "\n".join(summary_table(summary)) in body
    for note in baseline_notes(summary):
        assert note in body
