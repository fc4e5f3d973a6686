"""Bad input on the command line: one line naming the file, the field and the rule, exit
status 2, never a traceback (issue 18 items 5 and 8). In-process through ``cli.main``, the
path ``moto-brake`` takes."""
from pathlib import Path

import pytest

from moto_brake_control.config import resolve_config_path
from moto_brake_eval.cli import main

ROOT = Path(__file__).resolve().parents[3]
REFERENCE = ROOT / "bags" / "reference" / "fs_sosm_reference_steps"


def refused(capsys, *argv) -> str:
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def controller_file(tmp_path, old: str, new: str) -> Path:
    text = resolve_config_path("fs_sosm").read_text()
    assert old in text
    path = tmp_path / "ctl.yaml"
    path.write_text(text.replace(old, new))
    return path


def test_unknown_and_unreadable_scenarios(capsys, tmp_path):
    assert "nosuch.yaml: scenario file not found" in refused(capsys, "simulate", "nosuch",
                                                             "--offline")
    assert "nosuch" in refused(capsys, "compare", "nosuch", "--offline")
    bad = tmp_path / "bad.yaml"
    text = (ROOT / "config" / "scenarios" / "paper_steps.yaml").read_text()
    assert "v0: 33.0" in text
    bad.write_text(text.replace("v0: 33.0", "v0: -3.0"))
    assert f"{bad}: v0 = -3.0: must be positive" in refused(capsys, "simulate", bad,
                                                             "--offline")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(bytes(range(256)))
    assert f"{binary}: not a text (UTF-8) file" in refused(capsys, "simulate", binary,
                                                            "--offline")


def test_bad_controller_files(capsys, tmp_path):
    assert "/etc: is not a file" in refused(capsys, "simulate", "paper_steps", "--offline",
                                            "--config", "/etc")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\x00\xff\xfe" * 50)
    assert "not a text (UTF-8) file" in refused(capsys, "simulate", "paper_steps",
                                                "--offline", "--config", binary)
    nan_bands = controller_file(tmp_path, "speed_bands: [10.0,", "speed_bands: [.nan,")
    err = refused(capsys, "simulate", "paper_steps", "--offline", "--config", nan_bands)
    assert f"{nan_bands}: speed_bands[0] = nan must be finite" in err
    hold = controller_file(tmp_path, "invalid_hold_time: 0.05", "invalid_hold_time: -5")
    assert "invalid_hold_time = -5.0 must be in [0, 10]" in refused(
        capsys, "simulate", "paper_steps", "--offline", "--config", hold)
    gains = controller_file(tmp_path, "differentiator: {L: 200.0, g0: 0.0",
                            "differentiator: {L: 200.0, g0: .inf")
    assert "differentiator.g0 = inf must be finite" in refused(
        capsys, "simulate", "paper_steps", "--offline", "--config", gains)
    f1 = controller_file(tmp_path, "F1: [5942.441,", "F1: [.nan,")
    assert "front.outer.F1[0] = nan must be finite" in refused(
        capsys, "simulate", "paper_steps", "--offline", "--config", f1)


def test_a_controller_period_other_than_the_scenarios_is_refused(capsys, tmp_path):
    slow = controller_file(tmp_path, "dt: 0.001", "dt: 0.01")
    rule = "dt = 0.01 s must equal the scenario's control period dt = 0.001 s"
    assert rule in refused(capsys, "simulate", "paper_steps", "--offline", "--config", slow)
    # launch refuses it before a process starts
    assert rule in refused(capsys, "launch", "paper_steps", "--controller", slow)
    assert "--timeout nan" in refused(capsys, "launch", "paper_steps", "--timeout", "nan")


def test_design_gains_refuses_a_bad_envelope_and_bad_vehicle_files(capsys, tmp_path):
    assert "--slip-rate[0] = nan must be finite" in refused(capsys, "design-gains", "fs_sosm",
                                                          "--slip-rate", "nan")
    binary = tmp_path / "vehicle.yaml"
    binary.write_bytes(bytes(range(256)))
    assert f"{binary}: not a text (UTF-8) file" in refused(capsys, "design-gains", "fs_sosm",
                                                            "--vehicle", binary)
    bad = tmp_path / "bad_vehicle.yaml"
    bad.write_text("mass: [1, 2\n")
    assert f"{bad}: malformed YAML" in refused(capsys, "design-gains", "fs_sosm",
                                               "--vehicle", bad)


@pytest.mark.skipif(not REFERENCE.is_dir(), reason="no reference bag")
def test_replay_check_refuses_a_gain_that_breaks_its_rule(capsys):
    err = refused(capsys, "replay-check", REFERENCE, "--wheel", "rear", "--set",
                  "rear.V=[-1.0, 1.0, 1.0, 1.0]")
    assert "rear.V[0] = -1.0 must be in (0, 1e+07]" in err and "--set rear.V" in err
